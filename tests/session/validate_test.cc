#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include "pbdvr/session/inspect.h"
#include "pbdvr/session/session.h"

namespace pbdvr::session {
namespace {
namespace fs = std::filesystem;

std::string ValidateTempPath(const std::string& name) {
  return testing::SuiteTempPath("validate", name);
}

// A clean two-device session; `defect` names one flaw to seed.
std::string MakeSession(const std::string& defect) {
  const std::string path = ValidateTempPath(defect + ".db");
  WriterOptions wo;
  wo.overwrite = true;
  auto w = SessionWriter::Create(path, wo);
  const int64_t glove = w->AddDevice({0, "glove", "g", "p", 100, "{}"});
  const int64_t tracker = w->AddDevice({0, "tracker", "t", "p", 100, "{}"});
  w->AddObject({"box", "graspable", "box", "{}", Eigen::Isometry3d::Identity()});
  for (int i = 0; i < 100; ++i) {
    int64_t t = i * 10'000'000;
    if (defect == "unsorted" && i == 50) t = 5'000'000;
    if (defect == "gap" && i >= 50) t += 1'000'000'000;
    TrackerSample s;
    s.device_id = tracker;
    s.t_ns = t;
    if (defect == "nan" && i == 10) s.position_m.x() = std::nan("");
    if (defect == "quaternion" && i == 20) s.orientation = Eigen::Quaterniond(2, 0, 0, 0);
    w->AddTrackerSample(s);
    GloveSample g;
    g.device_id = glove;
    g.t_ns = i * 10'000'000 + (defect == "duplicate" && i == 30 ? -10'000'000 : 0);
    g.angles_rad = {0.1, 0.2};
    if (defect == "glove_inf" && i == 40) g.angles_rad[1] = INFINITY;
    w->AddGloveSample(g);
  }
  if (defect != "unpaired") w->AddEvent({100, "grasp", "box", "{}"});
  w->AddEvent({200, "release", defect == "unknown_object" ? "ghost" : "box", "{}"});
  w->Close();
  return path;
}

bool Mentions(const std::vector<std::string>& problems, const std::string& word) {
  for (const auto& p : problems) {
    if (p.find(word) != std::string::npos) return true;
  }
  return false;
}

TEST(Validate, CleanSessionHasNoProblems) {
  const auto problems = ValidateSession(MakeSession("clean"), {});
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST(Validate, FindsEachSeededDefect) {
  const std::pair<const char*, const char*> cases[] = {
      {"unsorted", "not increasing"},  {"duplicate", "not increasing"},
      {"gap", "gap of 1.0"},           {"nan", "non-finite"},
      {"quaternion", "not unit"},      {"glove_inf", "non-finite angles"},
      {"unpaired", "without a grasp"}, {"unknown_object", "unknown object 'ghost'"},
  };
  for (const auto& [defect, word] : cases) {
    const auto problems = ValidateSession(MakeSession(defect), {});
    EXPECT_TRUE(Mentions(problems, word)) << defect << ": expected '" << word << "', got "
                                          << (problems.empty() ? "nothing" : problems.front());
  }
}

TEST(Validate, RecordedGapExplainsAPause) {
  const std::string path = MakeSession("gap");
  {
    auto w = SessionWriter::Append(path);
    w->AddGap({2, 490'000'000, 1'500'000'000, "timeout"});
    w->Close();
  }
  const auto problems = ValidateSession(path, {});
  EXPECT_FALSE(Mentions(problems, "gap of")) << problems.front();
}

TEST(Validate, CorruptedFileIsOneProblemLine) {
  const std::string path = MakeSession("clean");
  const std::string bad = ValidateTempPath("corrupt.db");
  fs::copy_file(path, bad, fs::copy_options::overwrite_existing);
  {
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(0);
    f << "garbage garbage garbage";
  }
  const auto problems = ValidateSession(bad, {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("not a session"), std::string::npos) << problems[0];
}

TEST(Validate, SummaryShowsMeasuredRates) {
  const std::string s = SessionSummary(SessionReader(MakeSession("clean")));
  EXPECT_NE(s.find("measured 100.0 Hz"), std::string::npos) << s;
  EXPECT_NE(s.find("grasp 1"), std::string::npos) << s;
}

}  // namespace
}  // namespace pbdvr::session

#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include "pbdvr/core/error.h"
#include "pbdvr/session/session.h"

namespace pbdvr::session {
namespace {
namespace fs = std::filesystem;

std::string TempPath(const std::string& name) { return testing::SuiteTempPath("session", name); }

Eigen::Isometry3d Pose(double x, double y, double z, double angle) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

void ExpectPoseNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), 1e-12)) << a.matrix() << "\nvs\n" << b.matrix();
}

TEST(Session, RoundTripEveryTable) {
  const std::string path = TempPath("roundtrip.db");
  WriterOptions wo;
  wo.overwrite = true;
  {
    auto w = SessionWriter::Create(path, wo);
    w->SetMeta("subject", "s01");
    const int64_t glove = w->AddDevice({0, "glove", "CyberGlove 22", "/dev/ttyUSB0", 150, "{}"});
    const int64_t tracker = w->AddDevice({0, "tracker", "FASTRAK", "/dev/ttyUSB1", 120, "{}"});
    EXPECT_NE(glove, tracker);
    for (int i = 0; i < 10; ++i) {
      GloveSample g;
      g.device_id = glove;
      g.t_ns = i * 6'666'667;
      g.raw = {static_cast<uint8_t>(i + 1), 200};
      g.angles_rad = {0.1 * i, -0.2};
      w->AddGloveSample(g);
      TrackerSample t;
      t.device_id = tracker;
      t.station = 1 + i % 2;
      t.t_ns = i * 8'333'333;
      t.position_m = Eigen::Vector3d(i, 2 * i, -i) * 0.01;
      t.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
      w->AddTrackerSample(t);
    }
    w->AddFrame({"transmitter", "world", Pose(0.5, 0, 0.8, 0.3)});
    w->AddObject({"box1", "graspable", "box", R"({"x":0.05})", Pose(0.1, 0.2, 0.0, 0.0)});
    w->AddObjectPose({5, "box1", Pose(0.1, 0.2, 0.05, 0.1)});
    w->AddEvent({7, "grasp", "box1", R"({"k":1})"});
    w->AddContact({7, "box1", "thumb_distal", Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1)});
    w->AddCalibration({glove, 3, 12.5, -0.01});
    w->AddGap({tracker, 100, 200, "timeout"});
    w->Close();
  }
  const SessionReader r(path);
  EXPECT_EQ(r.schema_version(), kSchemaVersion);
  EXPECT_EQ(r.Meta().at("subject"), "s01");
  ASSERT_EQ(r.Devices().size(), 2u);
  EXPECT_EQ(r.Devices()[0].model, "CyberGlove 22");
  EXPECT_EQ(r.CountGloveSamples(), 10);
  EXPECT_EQ(r.CountTrackerSamples(std::nullopt, 2), 5);
  const auto gloves = r.GloveSamples();
  ASSERT_EQ(gloves.size(), 10u);
  EXPECT_EQ(gloves[3].raw, (std::vector<uint8_t>{4, 200}));
  EXPECT_DOUBLE_EQ(gloves[3].angles_rad[0], 0.1 * 3);
  const auto trackers = r.TrackerSamples();
  EXPECT_DOUBLE_EQ(trackers[4].position_m.y(), 0.08);
  EXPECT_NEAR(trackers[4].orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
  ExpectPoseNear(r.Frames().at(0).parent_from_name, Pose(0.5, 0, 0.8, 0.3));
  ExpectPoseNear(*r.Transform("world", "transmitter"), Pose(0.5, 0, 0.8, 0.3));
  ExpectPoseNear(*r.Transform("transmitter", "world"), Pose(0.5, 0, 0.8, 0.3).inverse());
  EXPECT_FALSE(r.Transform("world", "nowhere").has_value());
  EXPECT_EQ(r.Objects().at(0).size_json, R"({"x":0.05})");
  ExpectPoseNear(r.ObjectPoses().at(0).world_from_object, Pose(0.1, 0.2, 0.05, 0.1));
  EXPECT_EQ(r.Events().at(0).data_json, R"({"k":1})");
  EXPECT_EQ(r.Contacts().at(0).hand_part, "thumb_distal");
  EXPECT_EQ(r.Calibrations().at(0).sensor, 3);
  EXPECT_DOUBLE_EQ(r.Calibrations().at(0).gain, -0.01);
  EXPECT_EQ(r.Gaps().at(0).reason, "timeout");
  EXPECT_EQ(r.TimeSpan(), (std::pair<int64_t, int64_t>{0, 9 * 8'333'333}));
  // A closed session is one self-contained file.
  EXPECT_FALSE(fs::exists(path + "-wal"));
}

TEST(Session, TimeRangeIterationIsHalfOpenAndOrdered) {
  const std::string path = TempPath("range.db");
  WriterOptions wo;
  wo.overwrite = true;
  auto w = SessionWriter::Create(path, wo);
  const int64_t dev = w->AddDevice({0, "tracker", "t", "p", 100, "{}"});
  for (int i = 99; i >= 0; --i) {  // written out of order: the reader sorts by time
    TrackerSample t;
    t.device_id = dev;
    t.t_ns = i * 10;
    w->AddTrackerSample(t);
  }
  w->Close();
  const SessionReader r(path);
  std::vector<int64_t> times;
  r.ForEachTrackerSample([&](const TrackerSample& t) { times.push_back(t.t_ns); }, {200, 300});
  ASSERT_EQ(times.size(), 10u);
  EXPECT_EQ(times.front(), 200);
  EXPECT_EQ(times.back(), 290);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
}

TEST(Session, FailedAtomicWriteLeavesNothing) {
  const std::string path = TempPath("discarded.db");
  fs::remove(path);
  {
    auto w = SessionWriter::Create(path);
    w->SetMeta("subject", "x");
    // Destroyed without Close(): the command failed.
  }
  EXPECT_FALSE(fs::exists(path));
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".discarded.db"), std::string::npos) << e.path();
  }
}

TEST(Session, RefusesExistingPathUnlessOverwrite) {
  const std::string path = TempPath("exists.db");
  WriterOptions wo;
  wo.overwrite = true;
  SessionWriter::Create(path, wo)->Close();
  EXPECT_THROW(SessionWriter::Create(path), Error);
}

TEST(Session, NonAtomicWriterCommitsDurably) {
  const std::string path = TempPath("live.db");
  WriterOptions wo;
  wo.overwrite = true;
  wo.atomic = false;
  auto w = SessionWriter::Create(path, wo);
  const int64_t dev = w->AddDevice({0, "glove", "g", "p", 150, "{}"});
  for (int i = 0; i < 5; ++i) {
    GloveSample g;
    g.device_id = dev;
    g.t_ns = i;
    g.angles_rad = {0.0};
    w->AddGloveSample(g);
  }
  w->Commit();
  // Another reader sees the committed rows while the writer is still open.
  EXPECT_EQ(SessionReader(path).CountGloveSamples(), 5);
  w->Close();
}

TEST(Session, RefusesNewerSchemaVersion) {
  const std::string path = TempPath("newer.db");
  WriterOptions wo;
  wo.overwrite = true;
  {
    auto w = SessionWriter::Create(path, wo);
    w->SetMeta("schema_version", "99");
    w->Close();
  }
  try {
    SessionReader r(path);
    FAIL() << "a newer schema must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
}

TEST(Session, RejectsNonSessionFiles) {
  const std::string text = TempPath("text.db");
  std::ofstream(text) << "demo,t,x,y,z\n";
  EXPECT_THROW(SessionReader{text}, Error);
  const std::string empty = TempPath("empty.db");
  std::ofstream{empty};
  EXPECT_THROW(SessionReader{empty}, Error);
  EXPECT_THROW(SessionReader{TempPath("missing.db")}, Error);
  // A SQLite file that is not a session.
  const std::string other = TempPath("other.db");
  fs::remove(other);
  sqlite3* db = nullptr;
  sqlite3_open(other.c_str(), &db);
  sqlite3_exec(db, "CREATE TABLE t(a); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_THROW(SessionReader{other}, Error);
}

TEST(Session, TruncatedFileIsAnErrorNotACrash) {
  const std::string path = TempPath("full.db");
  WriterOptions wo;
  wo.overwrite = true;
  {
    auto w = SessionWriter::Create(path, wo);
    const int64_t dev = w->AddDevice({0, "tracker", "t", "p", 100, "{}"});
    for (int i = 0; i < 5000; ++i) {
      TrackerSample t;
      t.device_id = dev;
      t.t_ns = i;
      w->AddTrackerSample(t);
    }
    w->Close();
  }
  const std::string cut = TempPath("cut.db");
  fs::copy_file(path, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(path) / 3);
  EXPECT_THROW(
      {
        SessionReader r(cut);
        r.CountTrackerSamples();
        r.TrackerSamples();
      },
      Error);
}

TEST(Session, CopySessionMakesAnIndependentFile) {
  const std::string a = TempPath("copy_a.db"), b = TempPath("copy_b.db");
  WriterOptions wo;
  wo.overwrite = true;
  {
    auto w = SessionWriter::Create(a, wo);
    w->AddEvent({1, "marker", "", "{}"});
    w->Close();
  }
  fs::remove(b);
  CopySession(a, b, false);
  EXPECT_EQ(SessionReader(b).Events().size(), 1u);
  auto w = SessionWriter::Append(b);
  w->AddEvent({2, "marker", "", "{}"});
  w->Close();
  EXPECT_EQ(SessionReader(b).Events().size(), 2u);
  EXPECT_EQ(SessionReader(a).Events().size(), 1u);
}

}  // namespace
}  // namespace pbdvr::session

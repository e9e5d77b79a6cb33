#include "pbdvr/session/demos.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"
#include "pbdvr/session/plain_text.h"

namespace pbdvr::session {
namespace {
namespace fs = std::filesystem;

std::string DemosTempPath(const std::string& name) { return testing::SuiteTempPath("demos", name); }

std::string Write(const std::string& name, const std::string& text) {
  const std::string p = DemosTempPath(name);
  std::ofstream(p) << text;
  return p;
}

TEST(Demos, CsvRoundTripThroughASession) {
  const std::string csv = Write("in.csv",
                                "demo,t,x,y,z\n3,0.5,0,0,0\n3,0.6,0.1,0,0\n3,0.75,0.2,0.1,0\n"
                                "7,0,1,1,1\n7,0.01,1.1,1.05,1\n");
  const auto demos = ReadDemonstrationsCsv(csv);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[0].index, 3);
  const std::string db = DemosTempPath("rt.db");
  WriteDemonstrationsSession(db, demos, true);
  const auto back = ExtractDemonstrations(SessionReader(db));
  ASSERT_EQ(back.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back[k].index, demos[k].index);
    ASSERT_EQ(back[k].position_m.size(), demos[k].position_m.size());
    for (size_t i = 0; i < demos[k].t_s.size(); ++i) {
      EXPECT_NEAR(back[k].t_s[i], demos[k].t_s[i], 1e-9);
      EXPECT_EQ(back[k].position_m[i], demos[k].position_m[i]);
    }
  }
  const std::string out = DemosTempPath("out.csv");
  ExportCsv(db, PlainTextKind::kDemos, out);
  const auto again = ReadDemonstrationsCsv(out);
  EXPECT_EQ(again.size(), 2u);
  EXPECT_EQ(again[1].position_m.back(), demos[1].position_m.back());
}

TEST(Demos, NoTimeColumnMeansEquallySpacedAndExtraColumnsAreIgnored) {
  const std::string csv = Write("not.csv", "demo,x,y,z,vx\n0,0,0,0,9\n0,1,0,0,9\n0,2,0,0,9\n");
  DemoCsvOptions o;
  o.rate_hz = 50;
  const auto demos = ReadDemonstrationsCsv(csv, o);
  ASSERT_EQ(demos[0].t_s.size(), 3u);
  EXPECT_DOUBLE_EQ(demos[0].t_s[2], 2.0 / 50);
}

TEST(Demos, PlanarCsvReadsWithZeroZOnlyWhenAsked) {
  const std::string csv = Write("planar.csv", "demo,x,y,vx\n0,1,2,9\n0,3,4,9\n1,5,6,9\n");
  DemoCsvOptions o;
  o.planar = true;
  const auto demos = ReadDemonstrationsCsv(csv, o);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[0].position_m[1], Eigen::Vector3d(3, 4, 0));
  EXPECT_EQ(demos[1].position_m[0], Eigen::Vector3d(5, 6, 0));
  try {
    ReadDemonstrationsCsv(csv);
    ADD_FAILURE() << "planar data read as 3D";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--planar"), std::string::npos) << e.what();
  }
  // A z column with --planar is a contradiction, not silently dropped data.
  EXPECT_THROW(ReadDemonstrationsCsv(Write("xyz.csv", "demo,x,y,z\n0,1,2,3\n"), o), Error);
}

TEST(Demos, BadCsvInputsNameTheProblem) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"", "empty file"},
      {"demo,t,x,y,z\n", "no samples"},
      {"demo,t,x,y\n0,0,0,0\n", "missing column 'z'"},
      {"demo,t,x,y,z\n0,0,0,0,nan\n", "not a finite number"},
      {"demo,t,x,y,z\n0,0,0,0,inf\n", "not a finite number"},
      {"demo,t,x,y,z\n0,0,0,0,abc\n", "not a number"},
      {"demo,t,x,y,z\n0,0,0,0\n", "4 fields"},
      {"demo,t,x,y,z\n0,1,0,0,0\n0,0.5,0,0,0\n", "does not increase"},
      {"demo,t,x,y,z\n0,1,0,0,0\n0,1,0,0,0\n", "does not increase"},
      {"demo,t,x,y,z\nx,1,0,0,0\n", "not an integer"},
  };
  for (const auto& c : cases) {
    const std::string p = Write("bad.csv", c.text);
    try {
      ReadDemonstrationsCsv(p);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos)
          << "input: " << c.text << "\nmessage: " << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
    }
  }
}

// Random files in the layouts a demonstrations CSV takes (blanks around fields, quoted numbers,
// CRLF, comments and blank lines, exponents, interleaved demo ids, extra columns, mapped
// column names): the reader gives back exactly the numbers written, demos in order of first
// appearance, and names a mapped column by its pbdvr name in an error.
TEST(Demos, CsvReaderGivesBackTheWrittenNumbers) {
  Rng rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const bool mapped = rng.Bernoulli(0.3);
    std::string text = mapped ? "id, time ,px,y,z,extra\n" : "demo, t ,x,y,z,extra\n";
    std::vector<int> order;  // demo ids by first appearance
    std::map<int, std::vector<std::array<double, 4>>> want;
    const int rows = static_cast<int>(rng.UniformInt(1, 300));
    for (int r = 0; r < rows; ++r) {
      const int id = static_cast<int>(rng.UniformInt(0, 4)) * 7;
      if (!want.count(id)) order.push_back(id);
      auto& samples = want[id];
      const double t =
          samples.empty() ? rng.Uniform(-1, 1) : samples.back()[0] + rng.Uniform(0.001, 0.02);
      std::array<double, 4> v = {t, rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)};
      if (rng.Bernoulli(0.1)) v[1] = 0.0;
      samples.push_back(v);
      std::string line = fmt::format("{}", id);
      for (double x : v) {
        const std::string num =
            rng.Bernoulli(0.2) ? fmt::format("{:.17e}", x) : fmt::format("{:.17g}", x);
        const int style = static_cast<int>(rng.UniformInt(0, 3));
        line += style == 0 ? "," + num : style == 1 ? ", " + num + "\t" : ",\"" + num + "\"";
      }
      line += rng.Bernoulli(0.5) ? ",\"a, b\"" : ",";
      text += line + (rng.Bernoulli(0.2) ? "\r\n" : "\n");
      if (rng.Bernoulli(0.05)) text += rng.Bernoulli(0.5) ? "# note\n" : "  \n";
    }
    DemoCsvOptions o;
    o.input.plausibility_check = false;
    if (mapped) o.input.columns = "demo=id,t=time,x=px";
    const auto demos = ReadDemonstrationsCsv(Write("random.csv", text), o);
    ASSERT_EQ(demos.size(), order.size()) << trial;
    for (size_t k = 0; k < order.size(); ++k) {
      EXPECT_EQ(demos[k].index, order[k]);
      const auto& w = want[order[k]];
      ASSERT_EQ(demos[k].t_s.size(), w.size());
      for (size_t i = 0; i < w.size(); ++i) {
        EXPECT_EQ(demos[k].t_s[i], w[i][0]);
        EXPECT_EQ(demos[k].position_m[i], Eigen::Vector3d(w[i][1], w[i][2], w[i][3]));
      }
    }
  }
  DemoCsvOptions o;
  o.input.columns = "x=px";
  try {
    ReadDemonstrationsCsv(Write("mapped_bad.csv", "demo,t,px,y,z\n0,0,1,0,0\n0,1,q,0,0\n"), o);
    ADD_FAILURE() << "accepted a non-number";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 (DemosTempPath("mapped_bad.csv") + ":3: field 'x': 'q' is not a number").c_str());
  }
}

// The reader parses large files on every core and falls back to the serial reader at any
// problem. Reference: the same file with a quote in a last comment line, which the parallel
// path refuses, so the serial reader reads it. Random files (demo ids interleaved and split
// across the parts, with or without a t column, mapped and scaled columns, CRLF, comments) with
// up to two errors anywhere give the same demonstrations bit for bit, or the same message.
TEST(Demos, ParallelReadIsTheSerialReadOnRandomFilesWithErrors) {
  Rng rng(11);
  const std::string p = DemosTempPath("parts.csv"), serial = DemosTempPath("parts_serial.csv");
  int failed = 0, read = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const bool timed = rng.Bernoulli(0.7), mapped = rng.Bernoulli(0.2);
    std::string text = std::string(mapped ? "id," : "demo,") + (timed ? "t," : "") + "x,y,z\n";
    const int rows = static_cast<int>(rng.UniformInt(1, 400));
    std::map<int, double> last_t;
    std::vector<int> bad;  // rows given an error
    for (int e = static_cast<int>(rng.UniformInt(0, 2)); e > 0; --e) {
      bad.push_back(static_cast<int>(rng.UniformInt(0, rows - 1)));
    }
    int id = 0;
    for (int r = 0; r < rows; ++r) {
      const bool is_bad = std::count(bad.begin(), bad.end(), r) > 0;
      // A bad row often starts a run of an earlier demo with a time that goes back: the join
      // of two runs, which may lie in different parts.
      const bool back_at_join = is_bad && timed && rng.Bernoulli(0.5);
      if (back_at_join || rng.Bernoulli(0.05)) id = static_cast<int>(rng.UniformInt(0, 9));
      if (rng.Bernoulli(0.02)) ++id;
      double& t = last_t.try_emplace(id, rng.Uniform(-1, 1)).first->second;
      t += rng.Uniform(0.001, 0.02);
      std::vector<std::string> f = {std::to_string(id)};
      if (timed) f.push_back(fmt::format("{:.17g}", t));
      for (int c = 0; c < 3; ++c) f.push_back(fmt::format("{:.17g}", rng.Uniform(-1, 1)));
      if (back_at_join) {
        f[1] = fmt::format("{:.17g}", t - rng.Uniform(0.02, 0.05));
      } else if (is_bad) {
        const size_t at =
            static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(f.size()) - 1));
        switch (rng.UniformInt(0, 5)) {
          case 0:
            f[at] = "abc";
            break;
          case 1:
            f[at] = "nan";
            break;
          case 2:
            f[at] = "";
            break;
          case 3:
            f.pop_back();
            break;  // a ragged row
          case 4:
            f[0] = rng.Bernoulli(0.5) ? "-1" : "2000000000";
            break;
          default:
            if (timed) f[1] = "-5";
            break;  // time goes back
        }
      }
      std::string line;
      for (size_t c = 0; c < f.size(); ++c) line += (c ? "," : "") + f[c];
      text += line + (rng.Bernoulli(0.1) ? "\r\n" : "\n");
      if (rng.Bernoulli(0.02)) text += rng.Bernoulli(0.5) ? "# note\n" : " \n";
    }
    DemoCsvOptions o;
    o.input.plausibility_check = rng.Bernoulli(0.3);
    if (rng.Bernoulli(0.2)) o.input.units = LengthUnit::kCentimetre;
    if (mapped) o.input.columns = "demo=id";
    // Written once each (file writes are the slow part here); the messages name the plain
    // file's path.
    std::ofstream(p, std::ios::binary) << text;
    std::ofstream(serial, std::ios::binary) << text << "# \"quoted\": read serially\n";
    auto read_file = [&](const std::string& path, std::string& error) {
      try {
        return ReadDemonstrationsCsv(path, o);
      } catch (const Error& e) {
        error = e.what();
        if (const size_t at = error.find(serial); at != std::string::npos) {
          error.replace(at, serial.size(), p);
        }
        return std::vector<Demonstration>{};
      }
    };
    std::string want_error;
    auto want = read_file(serial, want_error);
    for (auto& d : want) d.source = p;
    for (const int threads : {2, 3}) {
      SetDefaultThreads(threads);
      std::string error;
      const auto got = read_file(p, error);
      SetDefaultThreads(0);
      ASSERT_EQ(error, want_error) << trial;
      ASSERT_EQ(got.size(), want.size()) << trial;
      for (size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].index, want[k].index);
        EXPECT_EQ(got[k].source, want[k].source);
        EXPECT_EQ(got[k].t_s, want[k].t_s) << trial << " demo " << k;
        EXPECT_EQ(got[k].position_m, want[k].position_m) << trial << " demo " << k;
      }
    }
    (want_error.empty() ? read : failed) += 1;
  }
  EXPECT_GT(read, 15);
  EXPECT_GT(failed, 15);
}

TEST(Demos, FromTrackerWithReceiverFromObjectFixedAtGrasp) {
  // The object sits 0.1 m in front of the receiver when grasped; afterwards the hand translates
  // and turns: the object must follow rigidly (eq. 2.3), through world_from_transmitter.
  const std::string db = DemosTempPath("tracker.db");
  WriterOptions wo;
  wo.overwrite = true;
  Eigen::Isometry3d world_from_transmitter = Eigen::Isometry3d::Identity();
  world_from_transmitter.translation() = Eigen::Vector3d(1, 0, 0);
  world_from_transmitter.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  {
    auto w = SessionWriter::Create(db, wo);
    const int64_t dev = w->AddDevice({0, "tracker", "FASTRAK", "synth", 100, "{}"});
    w->AddFrame({"transmitter", "world", world_from_transmitter});
    ObjectInfo box{"box", "graspable", "box", "{}", Eigen::Isometry3d::Identity()};
    box.initial_pose.translation() = world_from_transmitter * Eigen::Vector3d(0.1, 0, 0);
    w->AddObject(box);
    for (int i = 0; i <= 10; ++i) {
      TrackerSample s;
      s.device_id = dev;
      s.t_ns = i * 10'000'000;
      s.position_m = Eigen::Vector3d(0, 0, 0.01 * i);
      s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
      w->AddTrackerSample(s);
    }
    w->AddEvent({0, "grasp", "box", "{}"});
    w->AddEvent({100'000'000, "release", "box", "{}"});
    w->Close();
  }
  const auto demos = ExtractDemonstrations(SessionReader(db));
  ASSERT_EQ(demos.size(), 1u);
  ASSERT_EQ(demos[0].position_m.size(), 11u);
  for (int i = 0; i <= 10; ++i) {
    const Eigen::Vector3d in_transmitter =
        Eigen::Vector3d(0, 0, 0.01 * i) +
        Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0.1, 0, 0);
    EXPECT_TRUE(demos[0].position_m[i].isApprox(world_from_transmitter * in_transmitter, 1e-12))
        << i << ": " << demos[0].position_m[i].transpose();
  }
}

TEST(Demos, SessionWithoutGraspsOrWithUnknownObjectIsAnError) {
  const std::string db = DemosTempPath("nograsp.db");
  WriterOptions wo;
  wo.overwrite = true;
  {
    auto w = SessionWriter::Create(db, wo);
    w->AddEvent({0, "marker", "", "{}"});
    w->Close();
  }
  EXPECT_THROW(ExtractDemonstrations(SessionReader(db)), Error);
  {
    auto w = SessionWriter::Create(db, wo);
    w->AddEvent({0, "grasp", "ghost", "{}"});
    w->AddEvent({1, "release", "ghost", "{}"});
    w->Close();
  }
  EXPECT_THROW(ExtractDemonstrations(SessionReader(db)), Error);
}

}  // namespace
}  // namespace pbdvr::session

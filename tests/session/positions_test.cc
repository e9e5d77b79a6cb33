// Units, column names and the plausibility check of positions in CSV input.

#include "pbdvr/session/positions.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "testing/library_error.h"
#include "testing/temp_dir.h"

#include "pbdvr/core/error.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/plain_text.h"
#include "pbdvr/session/session.h"

namespace pbdvr::session {
namespace {

std::string WriteCsv(const std::string& name, const std::string& text) {
  const std::string p = testing::SuiteTempPath("positions", name);
  std::ofstream(p) << text;
  return p;
}

// Three demonstrations of a 0.6 m reach at 100 Hz (about 0.5 m/s at its peak), positions
// multiplied by `per_metre` and written with %.17g, so that every unit holds the same numbers.
std::string Reaches(double per_metre, const std::string& header = "demo,t,x,y,z") {
  std::string s = header + "\n";
  for (int d = 0; d < 3; ++d) {
    for (int k = 0; k <= 150; ++k) {
      const double u = k / 150.0, blend = u * u * (3 - 2 * u);
      const double x = 0.1 + 0.6 * blend, y = -0.2 + 0.05 * d + 0.1 * std::sin(M_PI * u);
      const double z = 0.3 + 0.02 * d * std::sin(2 * M_PI * u);
      s += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g}\n", d, 0.01 * k, x * per_metre,
                       y * per_metre, z * per_metre);
    }
  }
  return s;
}

std::string ErrorOf(const std::string& path, const DemoCsvOptions& o) {
  try {
    ReadDemonstrationsCsv(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

DemoCsvOptions In(const std::string& units, const std::string& columns = "") {
  DemoCsvOptions o;
  // An unknown name becomes a value outside the enum, which Check() refuses.
  o.input.units = FromName(units, kLengthUnitNames).value_or(static_cast<LengthUnit>(99));
  o.input.columns = columns;
  return o;
}

TEST(Positions, MetresCentimetresMillimetresAndInchesReadTheSame) {
  const auto m = ReadDemonstrationsCsv(WriteCsv("m.csv", Reaches(1)));
  const struct {
    const char* units;
    double per_metre;
  } cases[] = {{"cm", 100}, {"mm", 1000}, {"in", 1 / 0.0254}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.units);
    const auto other = ReadDemonstrationsCsv(
        WriteCsv(std::string(c.units) + ".csv", Reaches(c.per_metre)), In(c.units));
    ASSERT_EQ(other.size(), m.size());
    for (size_t d = 0; d < m.size(); ++d) {
      ASSERT_EQ(other[d].position_m.size(), m[d].position_m.size());
      for (size_t i = 0; i < m[d].position_m.size(); ++i) {
        EXPECT_LE((other[d].position_m[i] - m[d].position_m[i]).norm(), 1e-9);
        EXPECT_EQ(other[d].t_s[i], m[d].t_s[i]);  // times are seconds in every unit
      }
    }
  }
}

TEST(Positions, ColumnsMapTheUsersNames) {
  const auto m = ReadDemonstrationsCsv(WriteCsv("canon.csv", Reaches(1)));
  const auto mapped =
      ReadDemonstrationsCsv(WriteCsv("theirs.csv", Reaches(1, "trial,time,px,py,pz")),
                            In("m", "demo=trial,t=time,x=px,y=py,z=pz"));
  ASSERT_EQ(mapped.size(), 3u);
  EXPECT_EQ(mapped[2].position_m, m[2].position_m);
  EXPECT_EQ(mapped[2].t_s, m[2].t_s);
  // A swap is a rename of both at once.
  const auto swapped = ReadDemonstrationsCsv(WriteCsv("canon.csv", Reaches(1)), In("m", "x=y,y=x"));
  EXPECT_EQ(swapped[1].position_m[7].x(), m[1].position_m[7].y());
  // No time column: the rate gives the times.
  DemoCsvOptions no_t = In("m", "demo=trial,x=px,y=py,z=pz");
  no_t.rate_hz = 50;
  const std::string without_time = WriteCsv("nt.csv", "trial,px,py,pz\n0,0,0,0\n0,0.01,0,0\n");
  EXPECT_DOUBLE_EQ(ReadDemonstrationsCsv(without_time, no_t)[0].t_s[1], 0.02);

  const std::string theirs = WriteCsv("theirs.csv", Reaches(1, "trial,time,px,py,pz"));
  EXPECT_NE(ErrorOf(theirs, In("m", "demo=trial,x=qx")).find("no column 'qx'"), std::string::npos);
  const std::string both = WriteCsv("both.csv", "demo,t,x,px,y,z\n0,0,0,0,0,0\n");
  EXPECT_NE(ErrorOf(both, In("m", "x=px")).find("also has a column 'x'"), std::string::npos);
  for (const char* bad : {"x", "w=px", "x=", "x=a,x=b"}) {
    SCOPED_TRACE(bad);
    EXPECT_FALSE(pbdvr::testing::LibraryErrorOf([&] { ParseColumnMap(bad); }).empty());
    EXPECT_FALSE(In("m", bad).input.Check().empty());
  }
  EXPECT_FALSE(In("km").input.Check().empty());
}

TEST(Positions, MillimetresAsMetresAreRefusedWithTheFix) {
  const std::string mm = WriteCsv("mm.csv", Reaches(1000));
  const std::string e = ErrorOf(mm, {});
  EXPECT_EQ(e.rfind(mm + ": positions span ", 0), 0u) << e;
  EXPECT_NE(e.find("are they millimetres? use --units mm"), std::string::npos) << e;
  EXPECT_NE(e.find("--no-plausibility-check"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  const std::string cm = ErrorOf(WriteCsv("cm.csv", Reaches(100)), {});
  EXPECT_NE(cm.find("use --units cm"), std::string::npos) << cm;
  DemoCsvOptions anyway;
  anyway.input.plausibility_check = false;
  EXPECT_EQ(ReadDemonstrationsCsv(mm, anyway).size(), 3u);
  // Right span, but 100 times too fast because the rate is wrong: the rate is suggested.
  std::string fast = "demo,x,y,z\n";
  for (int k = 0; k < 100; ++k) fast += fmt::format("0,{},0,0\n", 0.02 * (k % 50));
  DemoCsvOptions slow_rate;
  slow_rate.rate_hz = 1000;
  const std::string r = ErrorOf(WriteCsv("fast.csv", fast), slow_rate);
  EXPECT_NE(r.find("--rate-hz"), std::string::npos) << r;
}

TEST(Positions, MeasuredAgainstAnAnalyticLine) {
  // 1 m along x at 0.5 m/s, 100 Hz: span 1 m, every step 5 mm, every speed 0.5 m/s.
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(0.01 * k);
    p.emplace_back(0.005 * k, 0, 0);
  }
  const PlausibilityStats s = MeasurePositions({{"demo 0", &t, &p}});
  EXPECT_NEAR(s.span_m, 1.0, 1e-12);
  EXPECT_NEAR(s.median_step_m, 0.005, 1e-12);
  EXPECT_NEAR(s.p95_speed_m_s, 0.5, 1e-9);
  EXPECT_EQ(s.steps, 200u);
  // One glitch of 1 m between two samples (100 m/s) does not move the 95th percentile.
  p[100].x() += 1.0;
  EXPECT_NEAR(MeasurePositions({{"demo 0", &t, &p}}).p95_speed_m_s, 0.5, 1e-9);
  PositionInputOptions o;
  CheckPlausiblePositions({{"demo 0", &t, &p}}, "line", o, false);  // does not throw
  // Below kMinStepsForSpeed steps only the span is judged (a percentile of 3 steps is the
  // largest, one glitch): 3 samples 1 m apart at 100 Hz pass, 30 m apart do not.
  std::vector<double> t3 = {0, 0.01, 0.02};
  std::vector<Eigen::Vector3d> p3 = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  CheckPlausiblePositions({{"demo 0", &t3, &p3}}, "short", o, true);
  for (auto& q : p3) q *= 30;
  EXPECT_THROW(CheckPlausiblePositions({{"demo 0", &t3, &p3}}, "short", o, true), Error);
}

TEST(Positions, BundledRealDemonstrationsPass) {
  // Real human data, about 100 Hz, some with single jumps of up to 18 cm between samples.
  const std::string dir = std::string(PBDVR_SOURCE_DIR) + "/datasets/kinesthetic-3d/";
  for (const char* f :
       {"3D-cube-pick.csv", "3D-pick-box.csv", "3D_sink.csv", "3D_Cshape_top.csv"}) {
    SCOPED_TRACE(f);
    DemoCsvOptions o;
    o.rate_hz = 97;
    EXPECT_NO_THROW(ReadDemonstrationsCsv(dir + f, o));
    o.rate_hz = 100;
    EXPECT_NO_THROW(ReadDemonstrationsCsv(dir + f, o));
    // The same data in millimetres is refused.
    const auto demos = ReadDemonstrationsCsv(dir + f, o);
    std::vector<Demonstration> mm = demos;
    for (auto& d : mm) {
      for (auto& p : d.position_m) p *= 1000;
    }
    EXPECT_THROW(CheckPlausibleDemonstrations(mm, f, o.input, true, false), Error);
  }
  DemoCsvOptions planar;
  planar.planar = true;
  EXPECT_NO_THROW(ReadDemonstrationsCsv(dir + "2D_multi-behavior.csv", planar));
  const std::string example = std::string(PBDVR_SOURCE_DIR) + "/datasets/examples/pick-box-mm.csv";
  EXPECT_NO_THROW(ReadDemonstrationsCsv(example, In("mm", "demo=trial,t=time,x=px,y=py,z=pz")));
}

TEST(Positions, TrackerCsvImportReadsUnitsAndIsChecked) {
  std::string m = "device_id,station,t,x,y,z,qw,qx,qy,qz\n", mm = m;
  for (int k = 0; k < 60; ++k) {
    const double x = 0.2 + 0.004 * k;
    m += fmt::format("1,1,{},{:.17g},0.1,0.3,1,0,0,0\n", 0.01 * k, x);
    mm += fmt::format("1,1,{},{:.17g},100,300,1,0,0,0\n", 0.01 * k, x * 1000);
  }
  const std::string mm_path = WriteCsv("tracker_mm.csv", mm);
  ImportOptions o;
  o.overwrite = true;
  const std::string db = testing::SuiteTempPath("positions", "tracker.db");
  try {
    ImportCsv({mm_path}, db, o);
    ADD_FAILURE() << "millimetre tracker positions accepted as metres";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--units mm"), std::string::npos) << e.what();
  }
  o.input.units = LengthUnit::kMillimetre;
  ImportCsv({mm_path}, db, o);
  const auto samples = SessionReader(db).TrackerSamples();
  ASSERT_EQ(samples.size(), 60u);
  EXPECT_NEAR(samples[59].position_m.x(), 0.2 + 0.004 * 59, 1e-12);
  EXPECT_NEAR(samples[59].position_m.z(), 0.3, 1e-12);
}

}  // namespace
}  // namespace pbdvr::session

// Drivers against the emulators over real pseudo-terminals: identification, both protocol
// variants, streaming and polling, faults.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <fmt/format.h>

#include "pbdvr/devices/cyberglove_driver.h"
#include "pbdvr/devices/emulator.h"
#include "pbdvr/devices/fastrak_driver.h"
#include "testing/temp_dir.h"

namespace pbdvr::devices {
namespace {

std::string LinkPath(const std::string& name) {
  return pbdvr::testing::SuiteTempPath("devices", name);
}

template <class Driver, class Rec>
std::vector<Rec> ReadFor(Driver& driver, double seconds) {
  std::vector<Rec> out;
  const int64_t end = MonotonicNs() + static_cast<int64_t>(seconds * 1e9);
  while (MonotonicNs() < end) driver.Read(20, &out);
  return out;
}

// Reads until the emulator has sent all its records (EmulatorFaults::record_limit) and at
// least `intact` of them came, or `timeout_s` passed (a generous bound: the tests compare
// counts, they time nothing), then a little longer: a record too many must show up too.
template <class Driver, class Rec>
std::vector<Rec> ReadAll(Driver& driver, const Emulator& emu, int64_t limit,
                         double timeout_s = 30) {
  std::vector<Rec> out;
  const int64_t end = MonotonicNs() + static_cast<int64_t>(timeout_s * 1e9);
  const auto done = [&] {
    if (emu.stats().records_sent < limit) return false;
    int64_t intact = 0;
    for (const auto& s : emu.sent()) intact += s.damaged ? 0 : 1;
    return static_cast<int64_t>(out.size()) >= intact;
  };
  while (!done() && MonotonicNs() < end) driver.Read(20, &out);
  const int64_t extra = MonotonicNs() + 100'000'000;
  while (MonotonicNs() < extra) driver.Read(20, &out);
  return out;
}

std::vector<SentRecord> Intact(const std::vector<SentRecord>& sent) {
  std::vector<SentRecord> out;
  for (const auto& s : sent) {
    if (!s.damaged) out.push_back(s);
  }
  return out;
}

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GloveDriver, IdentifiesAndStreamsBothSensorCounts) {
  for (int sensors : {18, 22}) {
    CyberGloveEmulatorOptions eo;
    eo.sensors = sensors;
    CyberGloveEmulator emu(LinkPath("glove"), eo);
    emu.Start();
    CyberGloveOptions o;
    o.sensors = sensors;
    CyberGloveDriver driver(emu.port(), o);
    driver.Open();
    EXPECT_EQ(driver.identity().sensors, sensors);
    EXPECT_EQ(driver.identity().glove_status, 3);
    EXPECT_EQ(driver.identity().mask, cyberglove::StandardMask(sensors));
    EXPECT_NEAR(emu.period_s(), 1.0 / 150, 1e-4);  // "t 768 1"
    const auto recs = ReadFor<CyberGloveDriver, cyberglove::Record>(driver, 0.3);
    ASSERT_GT(recs.size(), 10u);
    for (const auto& r : recs) EXPECT_EQ(static_cast<int>(r.raw.size()), sensors);
    for (size_t i = 1; i < recs.size(); ++i) EXPECT_GE(recs[i].t_ns, recs[i - 1].t_ns);
    driver.Close();
  }
}

TEST(GloveDriver, AcceptsThreeByteAcksAndCaretStop) {
  CyberGloveEmulatorOptions eo;
  eo.ack_three_bytes = true;
  eo.caret_stop = true;
  CyberGloveEmulator emu(LinkPath("glove3"), eo);
  emu.Start();
  CyberGloveDriver driver(emu.port(), {});
  driver.Open();
  EXPECT_EQ(driver.identity().ack_bytes, 3);
  ASSERT_GT((ReadFor<CyberGloveDriver, cyberglove::Record>(driver, 0.2).size()), 5u);
  driver.Close();
  // Left streaming by the Ctrl-C that the caret unit ignores? Reopen must stop it with ^c.
  CyberGloveDriver again(emu.port(), {});
  again.Open();
  EXPECT_EQ(again.identity().stop_form, "caret");
  EXPECT_GT((ReadFor<CyberGloveDriver, cyberglove::Record>(again, 0.2).size()), 5u);
}

TEST(GloveDriver, PollingWithTimestampAndStatusBytes) {
  CyberGloveEmulator emu(LinkPath("gpoll"), {});
  emu.Start();
  CyberGloveOptions o;
  o.stream = false;
  o.rate_hz = 50;
  o.timestamp = true;
  o.status_byte = true;
  CyberGloveDriver driver(emu.port(), o);
  driver.Open();
  const auto recs = ReadFor<CyberGloveDriver, cyberglove::Record>(driver, 0.3);
  ASSERT_GT(recs.size(), 5u);
  for (const auto& r : recs) {
    EXPECT_EQ(r.header, 'G');
    ASSERT_TRUE(r.device_time && r.status);
    EXPECT_EQ(*r.status & 0x81, 0x81);
  }
  for (size_t i = 1; i < recs.size(); ++i)
    EXPECT_GT(*recs[i].device_time, *recs[i - 1].device_time);
  EXPECT_FALSE(emu.streaming());
}

TEST(GloveDriver, CyberTouchActuatorsAndReboot) {
  CyberGloveEmulatorOptions eo;
  eo.reboot_delay_s = 0.05;
  eo.caret_reboot = true;
  CyberGloveEmulator emu(LinkPath("gtouch"), eo);
  emu.Start();
  CyberGloveDriver driver(emu.port(), {});
  driver.Open();
  driver.SetActuator(2, 200);
  driver.SetActuators({1, 2, 3, 4, 5, 6});
  driver.SetActuator(5, 99);
  ReadFor<CyberGloveDriver, cyberglove::Record>(driver, 0.2);
  EXPECT_EQ(emu.actuators(), (std::vector<uint8_t>{1, 2, 3, 4, 5, 99}));
  EXPECT_GE(driver.counters().acks, 3);
  EXPECT_EQ(driver.counters().dropped_records, 0);
  driver.Reboot(2.0);  // "^R" CR LF 0x00 variant
}

TEST(GloveDriver, RefusesWithAReason) {
  {
    CyberGloveEmulatorOptions eo;
    eo.glove_connected = false;
    CyberGloveEmulator emu(LinkPath("gnc"), eo);
    emu.Start();
    CyberGloveDriver driver(emu.port(), {});
    EXPECT_NE(ErrorOf([&] { driver.Open(); }).find("not connected"), std::string::npos);
  }
  {
    CyberGloveEmulator emu(LinkPath("g18"), {});
    emu.Start();
    CyberGloveOptions o;
    o.sensors = 18;
    CyberGloveDriver driver(emu.port(), o);
    EXPECT_NE(ErrorOf([&] { driver.Open(); }).find("reports 22 sensors, but 18"),
              std::string::npos);
  }
  {
    CyberGloveEmulator emu(LinkPath("gsil"), {});
    emu.Start();
    emu.SetSilent(true);
    CyberGloveOptions o;
    o.reply_timeout_s = 0.2;
    CyberGloveDriver driver(emu.port(), o);
    const std::string e = ErrorOf([&] { driver.Open(); });
    EXPECT_NE(e.find("glove on " + emu.port()), std::string::npos) << e;
    EXPECT_NE(e.find("no answer to ?S"), std::string::npos) << e;
  }
  {
    // The fastest rate the line cannot sustain is refused by the unit ("es").
    CyberGloveEmulator emu(LinkPath("gfast"), {});
    emu.Start();
    CyberGloveOptions o;
    o.rate_hz = 1000;
    CyberGloveDriver driver(emu.port(), o);
    EXPECT_NE(ErrorOf([&] { driver.Open(); }).find("sample rate cannot be sustained"),
              std::string::npos);
  }
  CyberGloveDriver nowhere("/nonexistent/tty", {});
  EXPECT_NE(ErrorOf([&] { nowhere.Open(); }).find("cannot open"), std::string::npos);
}

TEST(GloveDriver, SurvivesGarbageAndDamagedRecords) {
  EmulatorFaults f;
  f.garbage_rate = 0.2;
  f.drop_rate = 0.1;
  f.random_seed = 5;
  CyberGloveEmulator emu(LinkPath("gjunk"), {}, f);
  emu.Start();
  CyberGloveDriver driver(emu.port(), {});
  driver.Open();
  const auto recs = ReadFor<CyberGloveDriver, cyberglove::Record>(driver, 0.5);
  const auto stats = emu.stats();
  EXPECT_GT(stats.garbage_bursts, 0);
  EXPECT_GT(stats.records_damaged, 0);
  EXPECT_GT(driver.counters().dropped_records, 0);
  EXPECT_GT(driver.counters().garbage_bytes, 0);
  // Every record the decoder kept holds plausible bytes of the right length.
  for (const auto& r : recs) EXPECT_EQ(r.raw.size(), 22u);
  EXPECT_GE(static_cast<int64_t>(recs.size()),
            stats.records_sent - 2 * stats.records_damaged - stats.garbage_bursts - 5);
}

// Stored against sent, record by record: garbage bursts cost no record and each damaged
// record is one dropped record; with both faults at once, a damaged record right behind a
// burst may instead be misread as a record (cyberglove_protocol.h: no checksum), and then only
// there.
TEST(GloveDriver, BurstsAndDamageCountedExactly) {
  for (const auto& [garbage, drop] : {std::pair{0.6, 0.0}, {0.0, 0.2}, {0.6, 0.1}}) {
    SCOPED_TRACE(::testing::Message() << "garbage " << garbage << " drop " << drop);
    EmulatorFaults f;
    f.garbage_rate = garbage;
    f.drop_rate = drop;
    f.random_seed = 17;
    f.record_limit = 300;
    f.log_records = true;
    CyberGloveEmulator emu(LinkPath(fmt::format("gburst{}{}", garbage, drop)), {}, f);
    emu.Start();
    CyberGloveOptions o;
    o.rate_hz = 400;  // the test's duration, not its outcome, depends on the rate
    CyberGloveDriver driver(emu.port(), o);
    driver.Open();
    const auto recs = ReadAll<CyberGloveDriver, cyberglove::Record>(driver, emu, 300);
    const auto stats = emu.stats();
    ASSERT_EQ(stats.records_sent, 300);
    const auto sent = emu.sent();
    // Walk both in order: every intact record is stored as sent; anything else stored stands
    // in for a damaged record that followed a burst.
    size_t j = 0;
    int64_t misread = 0;
    for (size_t i = 0; i < sent.size(); ++i) {
      if (!sent[i].damaged) {
        ASSERT_LT(j, recs.size());
        ASSERT_EQ(recs[j++].raw, sent[i].raw) << "record " << i;
        continue;
      }
      size_t next = i + 1;
      while (next < sent.size() && sent[next].damaged) ++next;
      if (j < recs.size() && (next == sent.size() || recs[j].raw != sent[next].raw)) {
        ASSERT_TRUE(sent[i].garbage) << "record " << i << " misread without a burst before it";
        ++j;
        ++misread;
      }
    }
    EXPECT_EQ(j, recs.size());
    EXPECT_EQ(driver.counters().dropped_records + misread, stats.records_damaged);
    if (drop == 0 || garbage == 0) {
      EXPECT_EQ(misread, 0);
    }
    if (garbage > 0) {
      EXPECT_GT(stats.garbage_bursts, 100);
    }
    if (drop > 0) {
      EXPECT_GT(stats.records_damaged, 20);
    }
    for (size_t i = 1; i < recs.size(); ++i) EXPECT_GT(recs[i].t_ns, recs[i - 1].t_ns);
  }
}

TEST(GloveDriver, UnpluggedDeviceThrowsDeviceLost) {
  CyberGloveEmulator emu(LinkPath("gunplug"), {});
  emu.Start();
  CyberGloveDriver driver(emu.port(), {});
  driver.Open();
  emu.Unplug();
  std::vector<cyberglove::Record> out;
  bool lost = false;
  for (int i = 0; i < 100 && !lost; ++i) {
    try {
      driver.Read(20, &out);
    } catch (const DeviceLost&) {
      lost = true;
    }
  }
  EXPECT_TRUE(lost);
  // The device node goes with the device: a reopen finds nothing rather than whichever pty
  // the kernel hands out next under the freed number (a capture test once talked to another
  // test's glove that way).
  struct stat st {};
  EXPECT_NE(::lstat(emu.port().c_str(), &st), 0) << emu.port();
  EXPECT_THROW(driver.Open(), Error);
}

class TrackerTest : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(TrackerTest, IdentifiesAndStreamsPoses) {
  const auto [format, angles] = GetParam();
  FastrakEmulatorOptions eo;
  eo.stations = 2;
  FastrakEmulator emu(LinkPath("trk" + format + angles), eo);
  emu.Start();
  FastrakOptions o;
  o.stations = 2;
  o.format = FromName(format, fastrak::kFormatNames).value();
  o.angles = FromName(angles, kTrackerAnglesNames).value();
  FastrakDriver driver(emu.port(), o);
  driver.Open();
  EXPECT_EQ(driver.identity().active, "1100");
  const auto poses = ReadFor<FastrakDriver, TrackerPose>(driver, 0.4);
  EXPECT_TRUE(emu.centimetres());
  EXPECT_TRUE(emu.continuous());
  ASSERT_GT(poses.size(), 20u);
  int per_station[3] = {0, 0, 0};
  for (const auto& p : poses) {
    ASSERT_TRUE(p.station == 1 || p.station == 2);
    per_station[p.station]++;
    // Metres, in the emulator's working volume, unit quaternion.
    EXPECT_LT(p.position_m.norm(), 1.0);
    EXPECT_GT(p.position_m.norm(), 0.1);
    EXPECT_NEAR(p.orientation.norm(), 1.0, 1e-9);
  }
  EXPECT_NEAR(per_station[1], per_station[2], 2);
  EXPECT_EQ(emu.stats().forbidden, "");  // never W or Ctrl-K
  driver.Close();
}

INSTANTIATE_TEST_SUITE_P(Formats, TrackerTest,
                         ::testing::Combine(::testing::Values("ascii", "binary"),
                                            ::testing::Values("quaternion", "euler")));

TEST(TrackerDriver, PosesMatchTheSourceInMetres) {
  // A fixed pose: the decoded value must equal it within the ASCII resolution.
  Eigen::Isometry3d fixed = Eigen::Isometry3d::Identity();
  fixed.translation() = Eigen::Vector3d(0.3012, -0.1507, 0.25);
  fixed.linear() = fastrak::EulerToQuaternion({40, -10, 25}).toRotationMatrix();
  for (const char* angles : {"quaternion", "euler"}) {
    FastrakEmulator emu(LinkPath(std::string("tfix") + angles), {}, {},
                        [&](int, int64_t) { return fixed; });
    emu.Start();
    FastrakOptions o;
    o.angles = FromName(angles, kTrackerAnglesNames).value();
    FastrakDriver driver(emu.port(), o);
    driver.Open();
    const auto poses = ReadFor<FastrakDriver, TrackerPose>(driver, 0.2);
    ASSERT_FALSE(poses.empty());
    for (const auto& p : poses) {
      EXPECT_LE((p.position_m - fixed.translation()).cwiseAbs().maxCoeff(), 0.00005 + 1e-12);
      EXPECT_LE(p.orientation.angularDistance(Eigen::Quaterniond(fixed.linear())), 3e-4);
    }
  }
}

TEST(TrackerDriver, RefusesInactiveStationsAndSilence) {
  {
    FastrakEmulator emu(LinkPath("t1"), {});
    emu.Start();
    FastrakOptions o;
    o.stations = 3;
    FastrakDriver driver(emu.port(), o);
    EXPECT_NE(ErrorOf([&] { driver.Open(); }).find("station 2 is not active"), std::string::npos);
  }
  {
    FastrakEmulator emu(LinkPath("tsil"), {});
    emu.Start();
    emu.SetSilent(true);
    FastrakOptions o;
    o.reply_timeout_s = 0.2;
    FastrakDriver driver(emu.port(), o);
    const std::string e = ErrorOf([&] { driver.Open(); });
    EXPECT_NE(e.find("tracker on"), std::string::npos);
    EXPECT_NE(e.find("no valid status record"), std::string::npos) << e;
  }
}

TEST(TrackerDriver, SurvivesGarbage) {
  EmulatorFaults f;
  f.garbage_rate = 0.3;
  f.drop_rate = 0.1;
  FastrakEmulator emu(LinkPath("tjunk"), {}, f);
  emu.Start();
  FastrakDriver driver(emu.port(), {});
  driver.Open();
  const auto poses = ReadFor<FastrakDriver, TrackerPose>(driver, 0.5);
  EXPECT_GT(poses.size(), 20u);
  EXPECT_GT(driver.counters().garbage_bytes, 0);
  for (const auto& p : poses) EXPECT_LT(p.position_m.norm(), 1.0);
}

// The same for the tracker in both formats. Before the resync fix a stray '2' and a station
// digit took the next record with them (several per cent of records under heavy bursts) and
// the driver never counted them.
TEST(TrackerDriver, BurstsAndDamageCountedExactly) {
  for (const char* format : {"ascii", "binary"}) {
    for (double drop : {0.0, 0.1}) {
      SCOPED_TRACE(std::string(format) + (drop > 0 ? " with damage" : " bursts only"));
      EmulatorFaults f;
      f.garbage_rate = 0.6;
      f.drop_rate = drop;
      f.random_seed = 19;
      f.record_limit = 400;
      f.log_records = true;
      FastrakEmulatorOptions eo;
      eo.stations = 2;
      eo.rate_hz = 600;  // shortens the test; the outcome does not depend on it
      FastrakEmulator emu(LinkPath(std::string("tburst") + format + (drop > 0 ? "1" : "0")), eo, f);
      emu.Start();
      FastrakOptions o;
      o.format = FromName(format, fastrak::kFormatNames).value();
      o.stations = 2;
      FastrakDriver driver(emu.port(), o);
      driver.Open();
      const auto poses = ReadAll<FastrakDriver, TrackerPose>(driver, emu, 400);
      const auto stats = emu.stats();
      ASSERT_EQ(stats.records_sent, 400);
      const auto sent = Intact(emu.sent());
      ASSERT_EQ(poses.size(), sent.size());
      const bool ascii = std::string(format) == "ascii";
      for (size_t i = 0; i < poses.size(); ++i) {
        ASSERT_EQ(poses[i].station, sent[i].station) << i;
        const Eigen::Isometry3d& want = sent[i].transmitter_from_receiver;
        // ASCII: 0.01 cm and 4-decimal quaternions; binary: float32.
        ASSERT_LE((poses[i].position_m - want.translation()).cwiseAbs().maxCoeff(),
                  ascii ? 0.00005 + 1e-12 : 1e-6)
            << i;
        ASSERT_LE(poses[i].orientation.angularDistance(Eigen::Quaterniond(want.linear())),
                  ascii ? 3e-4 : 1e-5)
            << i;
      }
      EXPECT_GT(stats.garbage_bursts, 150);
      EXPECT_EQ(driver.counters().dropped_records, stats.records_damaged);
      if (drop == 0) {
        EXPECT_EQ(driver.counters().garbage_runs, stats.garbage_bursts);
      }
    }
  }
}

}  // namespace
}  // namespace pbdvr::devices

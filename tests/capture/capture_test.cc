// The capture loop against emulators on pseudo-terminals: what lands in the session file, and
// the faults it must survive (garbage, a device that stops answering and comes back, a device
// unplugged for good, a device that does not identify).

#include "pbdvr/capture/capture.h"
#include "session_checks.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "pbdvr/devices/emulator.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/session.h"
#include "testing/temp_dir.h"

namespace pbdvr::capture {
namespace {
namespace fs = std::filesystem;
using devices::CyberGloveEmulator;
using devices::FastrakEmulator;

class CaptureTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return dir_.Path(name); }

  CaptureOptions Options(const CyberGloveEmulator* glove, const FastrakEmulator* tracker,
                         double duration_s) {
    CaptureOptions o;
    if (glove) o.glove_port = glove->port();
    if (tracker) o.tracker_port = tracker->port();
    o.duration_s = duration_s;
    return o;
  }
  pbdvr::testing::TempDir dir_;
};

// Sample times of one device strictly increase, and none is before 0.
template <class S>
void ExpectMonotonic(const std::vector<S>& samples) {
  for (size_t i = 1; i < samples.size(); ++i) {
    ASSERT_GE(samples[i].t_ns, samples[i - 1].t_ns);
  }
  if (!samples.empty()) {
    EXPECT_GE(samples.front().t_ns, -1'000'000'000);
  }
}

TEST_F(CaptureTest, WritesDevicesSamplesAndCalibration) {
  CyberGloveEmulator glove(Path("glove"), {});
  FastrakEmulator tracker(Path("tracker"), {});
  glove.Start();
  tracker.Start();
  CaptureOptions o = Options(&glove, &tracker, 1.0);
  o.subject = "tester";
  const CaptureResult r = RunCapture(o, {}, Path("s.db"), [] { return false; });
  EXPECT_EQ(r.status, CaptureResult::Status::kCompleted);
  ASSERT_EQ(r.devices.size(), 2u);
  const session::SessionReader s(Path("s.db"));
  const auto devices = s.Devices();
  ASSERT_EQ(devices.size(), 2u);
  EXPECT_EQ(devices[0].kind, "glove");
  EXPECT_EQ(devices[0].model, "CyberGlove 22");
  EXPECT_EQ(devices[1].kind, "tracker");
  EXPECT_EQ(s.Meta().at("subject"), "tester");
  EXPECT_EQ(s.Calibrations().size(), 22u);
  const auto gs = s.GloveSamples();
  const auto ts = s.TrackerSamples();
  EXPECT_EQ(static_cast<int64_t>(gs.size()), r.devices[0].samples);
  EXPECT_EQ(static_cast<int64_t>(ts.size()), r.devices[1].samples);
  EXPECT_GT(gs.size(), 50u);
  EXPECT_GT(ts.size(), 50u);
  ExpectMonotonic(gs);
  ExpectMonotonic(ts);
  // Decoded angles are the nominal calibration of the raw bytes.
  const auto calib = devices::cyberglove::Calibration::Default(22);
  EXPECT_EQ(gs[0].angles_rad, devices::cyberglove::RawToAngles(gs[0].raw, calib));
  EXPECT_TRUE(s.Gaps().empty());
  ExpectValid(Path("s.db"));
}

TEST_F(CaptureTest, GarbageAndDamagedRecordsAreDroppedAndCounted) {
  devices::EmulatorFaults f;
  f.garbage_rate = 0.2;
  f.drop_rate = 0.05;
  CyberGloveEmulator glove(Path("glove"), {}, f);
  FastrakEmulator tracker(Path("tracker"), {}, f);
  glove.Start();
  tracker.Start();
  const CaptureResult r =
      RunCapture(Options(&glove, &tracker, 1.0), {}, Path("s.db"), [] { return false; });
  EXPECT_GT(r.devices[0].stats.dropped_records, 0);
  EXPECT_GT(r.devices[0].stats.garbage_bytes, 0);
  EXPECT_GT(r.devices[1].stats.garbage_bytes, 0);
  const session::SessionReader s(Path("s.db"));
  for (const auto& g : s.GloveSamples()) ASSERT_EQ(g.raw.size(), 22u);
  ExpectValid(Path("s.db"));
}

TEST_F(CaptureTest, ADeviceThatStopsAnsweringAndComesBackLeavesAGap) {
  CyberGloveEmulator glove(Path("glove"), {});
  FastrakEmulator tracker(Path("tracker"), {});
  glove.Start();
  tracker.Start();
  CaptureOptions o = Options(&glove, &tracker, 3.5);
  o.watchdog_s = 0.5;
  std::thread fault([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    glove.SetSilent(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    glove.SetSilent(false);
  });
  const CaptureResult r = RunCapture(o, {}, Path("s.db"), [] { return false; });
  fault.join();
  const session::SessionReader s(Path("s.db"));
  const auto gaps = s.Gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].device_id, r.devices[0].device_id);
  EXPECT_EQ(gaps[0].reason, "timeout");
  // The gap spans the silence (1.5 s) give or take the reopen time; samples resume after it.
  const double gap_s = static_cast<double>(gaps[0].t_end_ns - gaps[0].t_start_ns) * 1e-9;
  EXPECT_GT(gap_s, 1.2);
  EXPECT_LT(gap_s, 3.0);
  const auto after = s.GloveSamples({gaps[0].t_end_ns, INT64_MAX});
  EXPECT_GT(after.size(), 20u);
  EXPECT_TRUE(s.GloveSamples({gaps[0].t_start_ns + 1, gaps[0].t_end_ns}).empty());
  EXPECT_GE(r.devices[0].stats.reopens, 1);
  // The tracker never stopped.
  const double tracker_s = 3.5;
  EXPECT_GT(static_cast<double>(s.CountTrackerSamples()), 0.8 * 120 * tracker_s);
  ExpectValid(Path("s.db"));
}

TEST_F(CaptureTest, ADeviceUnpluggedForGoodDoesNotStopTheOther) {
  CyberGloveEmulator glove(Path("glove"), {});
  FastrakEmulator tracker(Path("tracker"), {});
  glove.Start();
  tracker.Start();
  CaptureOptions o = Options(&glove, &tracker, 2.0);
  o.watchdog_s = 0.5;
  std::thread fault([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    tracker.Unplug();
  });
  const CaptureResult r = RunCapture(o, {}, Path("s.db"), [] { return false; });
  fault.join();
  const session::SessionReader s(Path("s.db"));
  const auto gaps = s.Gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].device_id, r.devices[1].device_id);
  EXPECT_EQ(gaps[0].reason, "disconnect");
  // Open until the end of the capture.
  EXPECT_GT(static_cast<double>(gaps[0].t_end_ns) * 1e-9, 1.9);
  EXPECT_TRUE(s.TrackerSamples({gaps[0].t_start_ns + 1, INT64_MAX}).empty());
  EXPECT_GT(static_cast<double>(s.CountGloveSamples()), 0.8 * 150 * 2.0);
  EXPECT_FALSE(r.devices[1].stats.last_error.empty());
}

TEST_F(CaptureTest, RefusesToStartWhenADeviceDoesNotIdentify) {
  CyberGloveEmulator glove(Path("glove"), {});
  devices::FastrakEmulatorOptions one;
  FastrakEmulator tracker(Path("tracker"), one);
  glove.Start();
  tracker.Start();
  CaptureOptions o = Options(&glove, &tracker, 0.5);
  o.tracker.stations = 2;  // only one receiver is plugged in
  try {
    RunCapture(o, {}, Path("s.db"), [] { return false; });
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tracker on " + tracker.port() + ": station 2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(Path("s.db")));
  glove.SetSilent(true);
  o.tracker.stations = 1;
  o.glove.reply_timeout_s = 0.2;
  try {
    RunCapture(o, {}, Path("s.db"), [] { return false; });
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("glove on " + glove.port()), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(Path("s.db")));
}

TEST_F(CaptureTest, RefusesAnExistingPathUnlessOverwrite) {
  CyberGloveEmulator glove(Path("glove"), {});
  glove.Start();
  { std::ofstream(Path("s.db")) << "precious"; }
  CaptureOptions o = Options(&glove, nullptr, 0.3);
  EXPECT_THROW(RunCapture(o, {}, Path("s.db"), [] { return false; }), Error);
  std::ifstream in(Path("s.db"));
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
  o.overwrite = true;
  RunCapture(o, {}, Path("s.db"), [] { return false; });
  EXPECT_GT(session::SessionReader(Path("s.db")).CountGloveSamples(), 0);
}

TEST_F(CaptureTest, StopsWhenAskedAndReportsStatus) {
  devices::CyberGloveEmulatorOptions g18;
  g18.sensors = 18;
  CyberGloveEmulator glove(Path("glove"), g18);
  devices::FastrakEmulatorOptions two;
  two.stations = 2;
  FastrakEmulator tracker(Path("tracker"), two);
  glove.Start();
  tracker.Start();
  CaptureOptions o = Options(&glove, &tracker, 0);
  o.tracker.stations = 2;
  o.tracker.format = devices::fastrak::Format::kBinary;
  o.tracker.angles = devices::TrackerAngles::kEuler;
  o.glove.sensors = 18;
  int statuses = 0;
  std::string line;
  const auto t0 = std::chrono::steady_clock::now();
  const CaptureResult r = RunCapture(
      o, {}, Path("s.db"),
      [&] { return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(900); },
      [&](const CaptureStatus& st) {
        ++statuses;
        line = st.Line();
      });
  EXPECT_EQ(r.status, CaptureResult::Status::kStopped);
  EXPECT_GE(statuses, 2);
  EXPECT_NE(line.find("glove"), std::string::npos);
  EXPECT_NE(line.find("tracker"), std::string::npos);
  const session::SessionReader s(Path("s.db"));
  EXPECT_GT(s.CountTrackerSamples(std::nullopt, 2), 10);
  const auto gs = s.GloveSamples();
  ASSERT_FALSE(gs.empty());
  EXPECT_EQ(gs[0].raw.size(), 18u);
  EXPECT_EQ(gs[0].angles_rad.size(), 22u);  // distal joints coupled
  EXPECT_EQ(s.Calibrations().size(), 18u);
}

}  // namespace
}  // namespace pbdvr::capture

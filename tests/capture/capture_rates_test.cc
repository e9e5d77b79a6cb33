// Rates held over 30 s of emulated streaming with both devices together (label "slow").
// Not a speed assertion: the emulators stream at the devices' nominal rates and the capture
// must neither lose nor invent records; 5% is the tolerance.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "pbdvr/capture/capture.h"
#include "pbdvr/devices/emulator.h"
#include "pbdvr/session/session.h"

namespace pbdvr::capture {
namespace {

TEST(CaptureRates, WithinFivePercentOfNominalOver30Seconds) {
  const std::string dir = "/tmp/pbdvr-rates-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  devices::CyberGloveEmulator glove(dir + "/glove", {});
  devices::FastrakEmulatorOptions two;
  two.stations = 2;
  devices::FastrakEmulator tracker(dir + "/tracker", two);
  glove.Start();
  tracker.Start();
  CaptureOptions o;
  o.glove_port = glove.port();
  o.tracker_port = tracker.port();
  o.tracker.stations = 2;
  o.duration_s = 30;
  const CaptureResult r = RunCapture(o, {}, dir + "/s.db", [] { return false; });
  const session::SessionReader s(dir + "/s.db");
  const auto rate = [](int64_t n, const std::pair<int64_t, int64_t>& span) {
    return static_cast<double>(n - 1) / (static_cast<double>(span.second - span.first) * 1e-9);
  };
  const auto gs = s.GloveSamples();
  ASSERT_GT(gs.size(), 100u);
  const double glove_hz = rate(static_cast<int64_t>(gs.size()), {gs.front().t_ns, gs.back().t_ns});
  EXPECT_NEAR(glove_hz, 150.0, 7.5) << r.summary;
  for (int st : {1, 2}) {
    const auto ts = s.TrackerSamples({}, std::nullopt, st);
    ASSERT_GT(ts.size(), 100u);
    const double hz = rate(static_cast<int64_t>(ts.size()), {ts.front().t_ns, ts.back().t_ns});
    EXPECT_NEAR(hz, 60.0, 3.0) << "station " << st << ": " << r.summary;
  }
  EXPECT_TRUE(s.Gaps().empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pbdvr::capture

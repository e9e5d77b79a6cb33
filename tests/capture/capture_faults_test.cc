// The capture against independent emulators with faults, judged by what was sent, not by the
// clock: every record the emulators sent intact is in the file, in order and with its values,
// every damaged one is counted as dropped, no sample is before t = 0, and a stall that
// `pbdvr validate` would flag is in the gaps table from the last sample before it to the first
// one after it. Nothing here depends on the machine's load (rates are benchmarks:
// tests/bench/capture_bench.cc): the emulators send a fixed number of records and the capture
// stops when the file holds them (or after a generous timeout, which then fails the counts).

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/capture/capture.h"
#include "pbdvr/devices/emulator.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/session.h"
#include "session_checks.h"
#include "testing/temp_dir.h"

namespace pbdvr::capture {
namespace {
namespace fs = std::filesystem;
using devices::CyberGloveEmulator;
using devices::EmulatorFaults;
using devices::FastrakEmulator;
using devices::SentRecord;

class CaptureFaults : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return dir_.Path(name); }
  pbdvr::testing::TempDir dir_;
};

std::vector<SentRecord> Intact(const std::vector<SentRecord>& sent) {
  std::vector<SentRecord> out;
  for (const auto& s : sent) {
    if (!s.damaged) out.push_back(s);
  }
  return out;
}

// Runs a capture until the file holds `expected[k]` samples of device k (in CaptureOptions
// order: glove, then tracker) and the emulators have nothing left to send, or 60 s.
CaptureResult CaptureUntil(const CaptureOptions& base, const std::string& path,
                           const std::function<std::vector<int64_t>()>& expected) {
  CaptureOptions o = base;
  o.duration_s = 60;
  o.status_interval_s = 0.05;
  std::atomic<bool> done{false};
  return RunCapture(
      o, {}, path, [&] { return done.load(); },
      [&](const CaptureStatus& st) {
        const std::vector<int64_t> want = expected();
        bool all = want.size() == st.devices.size();
        for (size_t k = 0; all && k < want.size(); ++k) all = st.devices[k].samples >= want[k];
        if (all) done = true;
      });
}

TEST_F(CaptureFaults, TheFileHoldsExactlyWhatTheDevicesSentIntact) {
  // The glove loses bytes of 15% of its records; the tracker also sends garbage bursts before
  // half of them. (Bursts and damage together can make a glove record unrecognisable as
  // damaged: tests/devices covers that case.)
  EmulatorFaults gf;
  gf.drop_rate = 0.15;
  gf.random_seed = 3;
  gf.record_limit = 600;
  gf.log_records = true;
  EmulatorFaults tf = gf;
  tf.garbage_rate = 0.5;
  tf.drop_rate = 0.1;
  tf.random_seed = 4;
  CyberGloveEmulator glove(Path("glove"), {}, gf);
  devices::FastrakEmulatorOptions two;
  two.stations = 2;
  two.rate_hz = 600;  // shortens the test; nothing checked depends on it
  FastrakEmulator tracker(Path("tracker"), two, tf);
  glove.Start();
  tracker.Start();
  CaptureOptions o;
  o.glove_port = glove.port();
  o.tracker_port = tracker.port();
  o.tracker.stations = 2;
  o.glove.rate_hz = 400;
  const auto expected = [&] {
    return std::vector<int64_t>{
        static_cast<int64_t>(Intact(glove.sent()).size()) + (glove.sent().size() < 600 ? 1 : 0),
        static_cast<int64_t>(Intact(tracker.sent()).size()) +
            (tracker.sent().size() < 600 ? 1 : 0)};
  };
  const CaptureResult r = CaptureUntil(o, Path("s.db"), expected);
  ASSERT_EQ(r.status, CaptureResult::Status::kStopped) << r.summary;
  const session::SessionReader s(Path("s.db"));

  const auto glove_sent = Intact(glove.sent());
  const auto gs = s.GloveSamples();
  ASSERT_EQ(glove.stats().records_sent, 600);
  ASSERT_EQ(gs.size(), glove_sent.size()) << r.summary;
  for (size_t i = 0; i < gs.size(); ++i) ASSERT_EQ(gs[i].raw, glove_sent[i].raw) << i;
  EXPECT_EQ(r.devices[0].stats.dropped_records, glove.stats().records_damaged) << r.summary;
  EXPECT_GT(glove.stats().records_damaged, 30);

  const auto tracker_sent = Intact(tracker.sent());
  const auto ts = s.TrackerSamples();  // in time order: the order they were sent
  ASSERT_EQ(tracker.stats().records_sent, 600);
  ASSERT_EQ(ts.size(), tracker_sent.size()) << r.summary;
  for (size_t i = 0; i < ts.size(); ++i) {
    ASSERT_EQ(ts[i].station, tracker_sent[i].station) << i;
    const Eigen::Isometry3d& want = tracker_sent[i].transmitter_from_receiver;
    ASSERT_LE((ts[i].position_m - want.translation()).cwiseAbs().maxCoeff(), 0.00005 + 1e-12) << i;
    ASSERT_LE(ts[i].orientation.angularDistance(Eigen::Quaterniond(want.linear())), 3e-4) << i;
  }
  EXPECT_EQ(r.devices[1].stats.dropped_records, tracker.stats().records_damaged) << r.summary;
  EXPECT_GT(r.devices[1].stats.garbage_runs, 200);
  EXPECT_NE(r.summary.find(fmt::format("{} dropped", tracker.stats().records_damaged)),
            std::string::npos)
      << r.summary;

  // t = 0 is the moment the capture starts the devices: nothing can be recorded before it.
  EXPECT_GE(gs.front().t_ns, 0);
  EXPECT_GE(ts.front().t_ns, 0);
}

struct StallCase {
  const char* device;  // "glove" or "tracker"
  double silence_s;
  double watchdog_s;
  const char* reason;
};

class CaptureStall : public CaptureFaults, public ::testing::WithParamInterface<StallCase> {};

// A device silent for 0.3 s or 1 s (under the 2 s watchdog: no reopen) or for 1 s with a
// 0.5 s watchdog (reopened): one gap, from the last sample before the silence to the first one
// after it, and the file passes `pbdvr validate`.
TEST_P(CaptureStall, TheOutageIsAGapFromTheLastSampleBeforeIt) {
  const StallCase c = GetParam();
  const bool glove_stalls = std::string(c.device) == "glove";
  constexpr int64_t kBefore = 40, kTotal = 100;
  // A reopened device loses what it sent while its port was closed: wait for some samples
  // after the gap instead of all of them.
  const bool reopens = c.silence_s > c.watchdog_s;
  const int64_t stalled_want = reopens ? kBefore + 10 : kTotal;
  EmulatorFaults stall;
  stall.silence_after_records = kBefore;
  stall.silence_for_s = c.silence_s;
  // A reopened device also sends while its port is closed, which would use up a limit.
  stall.record_limit = reopens ? 0 : kTotal;
  EmulatorFaults steady;
  steady.record_limit = kTotal;
  CyberGloveEmulator glove(Path("glove"), {}, glove_stalls ? stall : steady);
  FastrakEmulator tracker(Path("tracker"), {}, glove_stalls ? steady : stall);
  glove.Start();
  tracker.Start();
  CaptureOptions o;
  o.glove_port = glove.port();
  o.tracker_port = tracker.port();
  o.watchdog_s = c.watchdog_s;
  const CaptureResult r = CaptureUntil(o, Path("s.db"), [&] {
    return glove_stalls ? std::vector<int64_t>{stalled_want, kTotal}
                        : std::vector<int64_t>{kTotal, stalled_want};
  });
  const session::SessionReader s(Path("s.db"));
  const int64_t id = r.devices[glove_stalls ? 0 : 1].device_id;
  std::vector<int64_t> t;
  if (glove_stalls) {
    for (const auto& g : s.GloveSamples()) t.push_back(g.t_ns);
  } else {
    for (const auto& g : s.TrackerSamples()) t.push_back(g.t_ns);
  }
  if (reopens) {
    ASSERT_GT(static_cast<int64_t>(t.size()), kBefore) << r.summary;
  } else {
    ASSERT_EQ(static_cast<int64_t>(t.size()), kTotal) << r.summary;
  }
  const auto gaps = s.Gaps();
  const session::Gap* found = nullptr;
  for (const auto& g : gaps) {
    if (g.device_id == id && g.t_start_ns == t[kBefore - 1]) found = &g;
  }
  ASSERT_NE(found, nullptr) << r.summary;
  EXPECT_EQ(found->t_end_ns, t[kBefore]);
  EXPECT_EQ(found->reason, c.reason);
  EXPECT_GT(static_cast<double>(found->t_end_ns - found->t_start_ns) * 1e-9, 0.25);
  ExpectValid(Path("s.db"));
}

INSTANTIATE_TEST_SUITE_P(Silences, CaptureStall,
                         ::testing::Values(StallCase{"tracker", 0.3, 2.0, "stall"},
                                           StallCase{"glove", 0.3, 2.0, "stall"},
                                           StallCase{"tracker", 1.0, 2.0, "stall"},
                                           StallCase{"glove", 1.0, 0.5, "timeout"}),
                         [](const auto& info) {
                           return std::string(info.param.device) + "_" +
                                  std::to_string(static_cast<int>(info.param.silence_s * 1000)) +
                                  "ms_" + info.param.reason;
                         });

}  // namespace
}  // namespace pbdvr::capture

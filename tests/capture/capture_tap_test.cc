// The live viewer's tap on the capture (capture --view): the file written with a tap holds
// exactly the records the emulators sent, as without one, whether the viewer takes everything,
// or stalls (the tap then drops and counts, and the file is unaffected); what a taking viewer
// receives is exactly what the file holds, in order. Judged by counts and content, never by
// the clock: the emulators send a fixed number of records.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "pbdvr/capture/capture.h"
#include "pbdvr/devices/emulator.h"
#include "pbdvr/session/session.h"
#include "testing/temp_dir.h"

namespace pbdvr::capture {
namespace {
namespace fs = std::filesystem;
using devices::CyberGloveEmulator;
using devices::EmulatorFaults;
using devices::FastrakEmulator;

constexpr int64_t kRecords = 400;

enum class Viewer { kNone, kTaking, kStalled };

struct TapRun {
  std::vector<session::GloveSample> file_glove, tapped_glove;
  std::vector<session::TrackerSample> file_tracker, tapped_tracker;
  std::vector<devices::SentRecord> glove_sent, tracker_sent;
  int64_t dropped = 0, offered = 0;
  int statuses = 0;
};

TapRun CaptureWith(const std::string& dir, Viewer viewer) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  EmulatorFaults f;
  f.record_limit = kRecords;
  f.log_records = true;
  CyberGloveEmulator glove(dir + "/glove", {}, f);
  devices::FastrakEmulatorOptions two;
  two.stations = 2;
  two.rate_hz = 600;
  FastrakEmulator tracker(dir + "/tracker", two, f);
  glove.Start();
  tracker.Start();
  CaptureOptions o;
  o.glove_port = glove.port();
  o.tracker_port = tracker.port();
  o.tracker.stations = 2;
  o.glove.rate_hz = 400;
  o.duration_s = 60;
  o.status_interval_s = 0.05;
  // Stalled: a viewer that never takes, with room for 50 samples only.
  SampleTap tap(viewer == Viewer::kStalled ? 50 : size_t{1} << 16);
  TapRun run;
  std::atomic<bool> done{false}, stop_viewer{false};
  std::thread taker;
  if (viewer == Viewer::kTaking) {
    taker = std::thread([&] {
      const auto take = [&] {
        TapBatch b = tap.Take();
        run.tapped_glove.insert(run.tapped_glove.end(), b.glove.begin(), b.glove.end());
        run.tapped_tracker.insert(run.tapped_tracker.end(), b.tracker.begin(), b.tracker.end());
        run.statuses += b.status ? 1 : 0;
      };
      while (!stop_viewer) {
        take();
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
      }
      take();
    });
  }
  RunCapture(
      o, {}, dir + "/s.db", [&] { return done.load(); },
      [&](const CaptureStatus& st) {
        if (st.devices.size() == 2 && st.devices[0].samples >= kRecords &&
            st.devices[1].samples >= kRecords)
          done = true;
      },
      viewer == Viewer::kNone ? nullptr : &tap);
  stop_viewer = true;
  if (taker.joinable()) taker.join();
  const session::SessionReader s(dir + "/s.db");
  run.file_glove = s.GloveSamples();
  run.file_tracker = s.TrackerSamples();
  run.glove_sent = glove.sent();
  run.tracker_sent = tracker.sent();
  run.dropped = tap.dropped();
  run.offered = tap.offered();
  return run;
}

void ExpectFileIsWhatWasSent(const TapRun& r) {
  ASSERT_EQ(r.glove_sent.size(), static_cast<size_t>(kRecords));
  ASSERT_EQ(r.file_glove.size(), r.glove_sent.size());
  for (size_t i = 0; i < r.file_glove.size(); ++i)
    ASSERT_EQ(r.file_glove[i].raw, r.glove_sent[i].raw) << i;
  ASSERT_EQ(r.tracker_sent.size(), static_cast<size_t>(kRecords));
  ASSERT_EQ(r.file_tracker.size(), r.tracker_sent.size());
  for (size_t i = 0; i < r.file_tracker.size(); ++i) {
    ASSERT_EQ(r.file_tracker[i].station, r.tracker_sent[i].station) << i;
    const Eigen::Vector3d want = r.tracker_sent[i].transmitter_from_receiver.translation();
    ASSERT_LE((r.file_tracker[i].position_m - want).cwiseAbs().maxCoeff(), 0.00005 + 1e-12) << i;
  }
}

class CaptureTap : public ::testing::Test {
 protected:
  std::string Dir(const std::string& name) const { return scratch_.Path(name); }
  pbdvr::testing::TempDir scratch_;
};

TEST_F(CaptureTap, TheFileIsTheSameWithATakingViewerAndWhatItGetsIsTheFile) {
  const TapRun none = CaptureWith(Dir("none"), Viewer::kNone);
  ExpectFileIsWhatWasSent(none);
  const TapRun taking = CaptureWith(Dir("taking"), Viewer::kTaking);
  ExpectFileIsWhatWasSent(taking);
  EXPECT_EQ(taking.dropped, 0);
  EXPECT_EQ(taking.offered, 2 * kRecords);
  EXPECT_GT(taking.statuses, 0);
  // The viewer got every sample the file holds, in the file's order, with the same values.
  ASSERT_EQ(taking.tapped_glove.size(), taking.file_glove.size());
  for (size_t i = 0; i < taking.file_glove.size(); ++i) {
    ASSERT_EQ(taking.tapped_glove[i].t_ns, taking.file_glove[i].t_ns) << i;
    ASSERT_EQ(taking.tapped_glove[i].raw, taking.file_glove[i].raw) << i;
  }
  ASSERT_EQ(taking.tapped_tracker.size(), taking.file_tracker.size());
  for (size_t i = 0; i < taking.file_tracker.size(); ++i) {
    ASSERT_EQ(taking.tapped_tracker[i].t_ns, taking.file_tracker[i].t_ns) << i;
    ASSERT_EQ(taking.tapped_tracker[i].station, taking.file_tracker[i].station) << i;
    ASSERT_EQ(taking.tapped_tracker[i].position_m, taking.file_tracker[i].position_m) << i;
  }
}

TEST_F(CaptureTap, AStalledViewerDropsAndCountsAndTheFileIsUnaffected) {
  const TapRun stalled = CaptureWith(Dir("stalled"), Viewer::kStalled);
  ExpectFileIsWhatWasSent(stalled);
  EXPECT_EQ(stalled.offered, 2 * kRecords);
  EXPECT_EQ(stalled.dropped, 2 * kRecords - 50);
}

}  // namespace
}  // namespace pbdvr::capture

#pragma once
// Live capture: both devices identified first (a device that does not answer stops the capture
// before any file exists), then one reader thread each, and the main loop writing raw and
// decoded samples, devices, calibration and gaps to a session file that is at its path from
// the start (WAL, synchronous=FULL) and committed at least every commit_interval_s, so that a
// kill -9 or power loss loses at most the last interval and never corrupts the file.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/capture/device_worker.h"
#include "pbdvr/core/options.h"
#include "pbdvr/devices/cyberglove_driver.h"
#include "pbdvr/devices/fastrak_driver.h"
#include "pbdvr/session/session.h"

namespace pbdvr::capture {

struct CaptureOptions {
  std::string glove_port;    // CyberGlove serial port (empty: no glove)
  std::string tracker_port;  // FASTRAK serial port (empty: no tracker)
  devices::CyberGloveOptions glove;
  devices::FastrakOptions tracker;
  double duration_s = 0.0;          // stop after this long (0: until stopped)
  double watchdog_s = 2.0;          // no valid record for this long: reopen the device
  double stall_gap_s = 0.25;        // a pause between samples longer than this is a gap (s;
                                    // `pbdvr validate` flags unexplained ones over 0.25 s)
  double commit_interval_s = 0.1;   // longest time between durable commits
  double status_interval_s = 0.25;  // how often the status callback runs
  bool overwrite = false;           // replace an existing session file
  std::string subject;              // meta: subject name
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// What goes into the session besides the samples.
struct CaptureSetup {
  std::optional<devices::cyberglove::Calibration> calibration;  // default: nominal
  std::vector<session::ObjectInfo> objects;                     // from a scene file
  std::vector<session::Frame> frames;
  std::map<std::string, std::string> meta;
};

struct DeviceReport {
  std::string name;  // "glove", "tracker"
  int64_t device_id = 0;
  int64_t samples = 0;         // written to the file
  double nominal_rate_hz = 0;  // per stream (tracker: per station)
  double rate_hz = 0;          // measured over the capture (tracker: per station)
  WorkerStats stats;
};

struct CaptureStatus {
  double elapsed_s = 0;
  std::vector<DeviceReport> devices;  // rate_hz here: over the last status interval
  int64_t gaps = 0;
  int64_t file_bytes = 0;    // session file plus its WAL
  std::string Line() const;  // one status line, e.g. for a terminal
};

// What the capture hands to a live viewer (`capture --view`): the samples and gaps exactly as
// they were written, in the order written, and the latest status.
struct TapBatch {
  std::vector<session::GloveSample> glove;
  std::vector<session::TrackerSample> tracker;
  std::vector<session::Gap> gaps;
  std::optional<CaptureStatus> status;  // the newest one offered since the last Take()
};

// Rows the live environment computed from the tapped samples (`capture --fixtures`: grasp /
// release, object poses, trial events), for the capture to write with its samples.
struct DerivedRows {
  std::vector<session::Event> events;
  std::vector<session::ObjectPose> poses;
  bool empty() const { return events.empty() && poses.empty(); }
};

// A non-blocking tap on the capture (one producer: the capture's main loop, after it has
// written the samples; one consumer: the viewer). The capture never waits on the viewer: it
// stages what it offers and hands it over only when it gets the lock at once (try_lock), else
// at its next drain; once `capacity` samples are waiting (a viewer that stalls or stopped
// taking) further samples are dropped and counted, and the file is unaffected either way.
class SampleTap {
 public:
  explicit SampleTap(size_t capacity_samples = size_t{1} << 16);
  SampleTap(const SampleTap&) = delete;
  SampleTap& operator=(const SampleTap&) = delete;

  // Capture side.
  void Offer(const std::vector<session::GloveSample>& glove,
             const std::vector<session::TrackerSample>& tracker,
             const std::vector<session::Gap>& gaps);
  void OfferStatus(const CaptureStatus& status);
  // After the last Offer (the devices stopped): hands over what is still staged, waiting for
  // the lock (a try-lock that failed at the last drain would otherwise keep it).
  void Flush();
  // Set by RunCapture when the devices start: the wall clock (Unix ns) at session time 0, so
  // that a sample's arrival time is session_start_unix_ns() + t_ns (0 before the start).
  void SetSessionStart(int64_t unix_ns) { start_unix_ns_ = unix_ns; }

  // Viewer side: moves out everything handed over so far.
  TapBatch Take();
  // Viewer side: rows to write (appended to those not yet taken; a brief lock).
  void PostDerived(DerivedRows rows);
  // Capture side: the rows posted so far; never waits unless `wait` (after the capture, for
  // the last ones): empty when the viewer holds the lock.
  DerivedRows TakeDerived(bool wait = false);
  int64_t session_start_unix_ns() const { return start_unix_ns_; }
  int64_t dropped() const { return dropped_; }  // samples not handed on (viewer behind)
  int64_t offered() const { return offered_; }  // samples offered in all

 private:
  void HandOver();  // under mutex_
  size_t capacity_;
  TapBatch staged_;  // capture side only
  std::mutex mutex_;
  TapBatch shared_;      // under mutex_
  DerivedRows derived_;  // under mutex_
  std::atomic<size_t> queued_{0};
  std::atomic<int64_t> dropped_{0}, offered_{0}, start_unix_ns_{0};
};

struct CaptureResult {
  enum class Status { kCompleted, kStopped };  // duration reached / stopped by the caller
  Status status = Status::kCompleted;
  std::string message;
  std::string summary;  // one line
  double duration_s = 0;
  std::vector<DeviceReport> devices;
  std::vector<session::Gap> gaps;
};
// The status as a name in lower snake case (e.g. "stopped"); empty for a value outside the enum.
std::string_view ToString(CaptureResult::Status status);

// Runs a capture into `path` until duration_s, or until should_stop() returns true (polled
// every few milliseconds). on_status (optional) runs every status_interval_s. A tap (optional)
// is offered every sample and gap after it is written, and each status (never waiting); the
// rows posted to it (DerivedRows) are written in the same transactions as the samples. Throws
// pbdvr::Error when a device does not identify (naming the device, port and reason), when the
// path exists without overwrite, and when writing fails (disk full: the file keeps everything
// up to its last commit).
CaptureResult RunCapture(const CaptureOptions& options, const CaptureSetup& setup,
                         const std::string& path, const std::function<bool()>& should_stop,
                         const std::function<void(const CaptureStatus&)>& on_status = {},
                         SampleTap* tap = nullptr);

}  // namespace pbdvr::capture

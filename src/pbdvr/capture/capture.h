#pragma once
// Live capture: both devices identified first (a device that does not answer stops the capture
// before any file exists), then one reader thread each, and the main loop writing raw and
// decoded samples, devices, calibration and gaps to a session file that is at its path from
// the start (WAL, synchronous=FULL) and committed at least every commit_interval_s, so that a
// kill -9 or power loss loses at most the last interval and never corrupts the file.

#include <cstdint>
#include <functional>
#include <map>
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

struct CaptureResult {
  enum class Status { kCompleted, kStopped };  // duration reached / stopped by the caller
  Status status = Status::kCompleted;
  std::string message;
  std::string summary;  // one line
  double duration_s = 0;
  std::vector<DeviceReport> devices;
  std::vector<session::Gap> gaps;
};

// Runs a capture into `path` until duration_s, or until should_stop() returns true (polled
// every few milliseconds). on_status (optional) runs every status_interval_s. Throws
// pbdvr::Error when a device does not identify (naming the device, port and reason), when the
// path exists without overwrite, and when writing fails (disk full: the file keeps everything
// up to its last commit).
CaptureResult RunCapture(const CaptureOptions& options, const CaptureSetup& setup,
                         const std::string& path, const std::function<bool()>& should_stop,
                         const std::function<void(const CaptureStatus&)>& on_status = {});

}  // namespace pbdvr::capture

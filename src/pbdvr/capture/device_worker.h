#pragma once
// One reader thread per device. The thread owns its driver: it reads, decodes and timestamps
// records (host monotonic clock at the first byte) and keeps a watchdog: no valid record for
// watchdog_s means close, reopen and re-initialise the port (retrying until the device
// answers), with the outage recorded as a gap instead of hidden. A shorter silence (a stall
// longer than stall_gap_s, which `pbdvr validate` would flag) is a gap too, reason "stall",
// from the last sample before it to the first one after it. A device that fails never blocks
// the other one.

#include <atomic>
#include <climits>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pbdvr/devices/cyberglove_driver.h"
#include "pbdvr/devices/fastrak_driver.h"
#include "pbdvr/session/session.h"

namespace pbdvr::capture {

struct WorkerOptions {
  double watchdog_s = 2.0;         // no valid record for this long: reopen and re-initialise
  double reopen_interval_s = 0.5;  // wait between failed reopen attempts
  double stall_gap_s = 0.25;       // a pause between two samples longer than this is a gap (s)
};

struct WorkerStats {
  int64_t samples = 0;          // valid records delivered
  int64_t dropped_records = 0;  // records lost on the line (the decoder's estimate)
  int64_t garbage_bytes = 0;
  int64_t garbage_runs = 0;   // stretches of discarded bytes
  int64_t device_errors = 0;  // error codes / error records reported by the device
  int64_t reopens = 0;        // successful re-initialisations after a gap
  int64_t gaps = 0;
  bool in_gap = false;
  std::string last_error;  // why the last reopen failed
};

class DeviceWorker {
 public:
  DeviceWorker(std::string name, WorkerOptions options)
      : name_(std::move(name)), options_(options) {}
  virtual ~DeviceWorker();
  DeviceWorker(const DeviceWorker&) = delete;
  DeviceWorker& operator=(const DeviceWorker&) = delete;

  // Starts the thread on an already opened (identified) device; times are relative to
  // session_start_ns (monotonic).
  void Start(int64_t device_id, int64_t session_start_ns);
  // Stops the thread; an outage still open is closed at the stop time.
  void Stop();
  // Moves out the gaps collected so far.
  std::vector<session::Gap> TakeGaps();
  WorkerStats stats() const;
  const std::string& name() const { return name_; }

 protected:
  virtual void OpenDevice() = 0;
  virtual void StartDevice() = 0;  // streaming on an identified device
  virtual void CloseDevice() = 0;
  // Reads for up to timeout_ms; stores samples (under mutex_) and returns how many, with the
  // host time of the first one. Throws devices::DeviceLost.
  virtual int ReadSome(int timeout_ms, int64_t* first_t_ns) = 0;
  virtual void UpdateCounters(WorkerStats* stats) const = 0;
  // Called (under mutex_) for every sample in time order, with its stream (station) and its
  // time since the session start: records a stall gap when the pause before it is too long.
  void NoteSample(int stream, int64_t t_ns);
  int64_t device_id_ = 0;
  int64_t session_start_ns_ = 0;
  mutable std::mutex mutex_;

 private:
  void Loop();
  std::string name_;
  WorkerOptions options_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  void AddGap(int64_t from_ns, int64_t to_ns, const std::string& reason);  // under mutex_
  std::vector<session::Gap> gaps_;
  WorkerStats stats_;
  std::map<int, int64_t> last_t_ns_;     // last sample time per stream (session time)
  int64_t last_any_t_ns_ = INT64_MIN;    // last sample time of the device
  int64_t last_gap_end_ns_ = INT64_MIN;  // end of the last gap recorded
};

class GloveWorker : public DeviceWorker {
 public:
  GloveWorker(std::string port, devices::CyberGloveOptions options,
              devices::cyberglove::Calibration calibration, WorkerOptions worker = {});
  // Identifies the glove (throws pbdvr::Error naming port and reason); Start() streams.
  void Open() { driver_.Identify(); }
  // Before Start(): the calibration that turns raw bytes into angles.
  void set_calibration(devices::cyberglove::Calibration c) { calibration_ = std::move(c); }
  devices::CyberGloveDriver& driver() { return driver_; }
  std::vector<session::GloveSample> TakeSamples();

 protected:
  void OpenDevice() override { driver_.Open(); }
  void StartDevice() override { driver_.StartStreaming(); }
  void CloseDevice() override { driver_.Close(); }
  int ReadSome(int timeout_ms, int64_t* first_t_ns) override;
  void UpdateCounters(WorkerStats* stats) const override;

 private:
  devices::CyberGloveDriver driver_;
  devices::cyberglove::Calibration calibration_;
  devices::cyberglove::Decoder::Counters counters_;  // snapshot taken under mutex_
  std::vector<devices::cyberglove::Record> records_;
  std::vector<session::GloveSample> samples_;
};

class TrackerWorker : public DeviceWorker {
 public:
  TrackerWorker(std::string port, devices::FastrakOptions options, WorkerOptions worker = {});
  void Open() { driver_.Identify(); }
  devices::FastrakDriver& driver() { return driver_; }
  std::vector<session::TrackerSample> TakeSamples();

 protected:
  void OpenDevice() override { driver_.Open(); }
  void StartDevice() override { driver_.StartStreaming(); }
  void CloseDevice() override { driver_.Close(); }
  int ReadSome(int timeout_ms, int64_t* first_t_ns) override;
  void UpdateCounters(WorkerStats* stats) const override;

 private:
  devices::FastrakDriver driver_;
  devices::fastrak::Decoder::Counters counters_;  // snapshot taken under mutex_
  std::vector<devices::TrackerPose> poses_;
  std::vector<session::TrackerSample> samples_;
};

}  // namespace pbdvr::capture

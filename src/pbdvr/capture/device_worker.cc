#include "pbdvr/capture/device_worker.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace pbdvr::capture {
using devices::MonotonicNs;

DeviceWorker::~DeviceWorker() { Stop(); }

void DeviceWorker::Start(int64_t device_id, int64_t session_start_ns) {
  device_id_ = device_id;
  session_start_ns_ = session_start_ns;
  running_ = true;
  thread_ = std::thread([this] { Loop(); });
}

void DeviceWorker::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

std::vector<session::Gap> DeviceWorker::TakeGaps() {
  std::lock_guard lock(mutex_);
  return std::exchange(gaps_, {});
}

WorkerStats DeviceWorker::stats() const {
  std::lock_guard lock(mutex_);
  WorkerStats s = stats_;
  UpdateCounters(&s);
  return s;
}

void DeviceWorker::AddGap(int64_t from_ns, int64_t to_ns, const std::string& reason) {
  gaps_.push_back({device_id_, from_ns, to_ns, reason});
  stats_.gaps++;
  last_gap_end_ns_ = std::max(last_gap_end_ns_, to_ns);
}

void DeviceWorker::NoteSample(int stream, int64_t t_ns) {
  auto [it, first] = last_t_ns_.try_emplace(stream, t_ns);
  const int64_t prev = it->second;
  it->second = t_ns;
  last_any_t_ns_ = std::max(last_any_t_ns_, t_ns);
  if (first || stats_.in_gap) return;  // an open watchdog gap is closed by Loop()
  const auto stall_ns = static_cast<int64_t>(options_.stall_gap_s * 1e9);
  // A device-wide silence shows on every stream: the first stream to resume records it, the
  // others overlap that gap (which explains them for the validator too).
  if (t_ns - prev > stall_ns && prev >= last_gap_end_ns_) AddGap(prev, t_ns, "stall");
}

void DeviceWorker::Loop() {
  const auto watchdog_ns = static_cast<int64_t>(options_.watchdog_s * 1e9);
  const auto retry_ns = static_cast<int64_t>(options_.reopen_interval_s * 1e9);
  bool open = true;
  try {
    StartDevice();
  } catch (const Error& e) {
    std::lock_guard lock(mutex_);
    stats_.last_error = e.what();
  }
  int64_t last_valid_ns = MonotonicNs();
  int64_t opened_ns = last_valid_ns;
  int64_t gap_start_ns = 0;
  int64_t next_open_ns = 0;
  std::string reason;
  const auto begin_gap = [&](const std::string& why) {
    std::lock_guard lock(mutex_);
    if (stats_.in_gap) return;
    stats_.in_gap = true;
    // From the last sample received: the first missing one would have followed it.
    gap_start_ns = last_any_t_ns_ != INT64_MIN ? last_any_t_ns_ : last_valid_ns - session_start_ns_;
    reason = why;
  };
  const auto close = [&] {
    CloseDevice();
    open = false;
  };
  while (running_) {
    const int64_t now = MonotonicNs();
    if (!open) {
      if (now < next_open_ns) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      try {
        OpenDevice();
        open = true;
        opened_ns = MonotonicNs();
      } catch (const Error& e) {
        std::lock_guard lock(mutex_);
        stats_.last_error = e.what();
        next_open_ns = MonotonicNs() + retry_ns;
      }
      continue;
    }
    int64_t first_t = 0;
    int n = 0;
    try {
      n = ReadSome(50, &first_t);
    } catch (const devices::DeviceLost& e) {
      begin_gap("disconnect");
      {
        std::lock_guard lock(mutex_);
        stats_.last_error = e.what();
      }
      close();
      next_open_ns = MonotonicNs() + retry_ns;
      continue;
    }
    if (n > 0) {
      std::lock_guard lock(mutex_);
      stats_.samples += n;
      if (stats_.in_gap) {
        AddGap(gap_start_ns, first_t - session_start_ns_, reason);
        stats_.in_gap = false;
        stats_.reopens++;
      }
      last_valid_ns = MonotonicNs();
      continue;
    }
    const int64_t t = MonotonicNs();
    if (t - last_valid_ns > watchdog_ns && t - opened_ns > watchdog_ns) {
      // Silent for too long (or reopened and still silent): start over.
      begin_gap("timeout");
      close();
      next_open_ns = t;
    }
  }
  if (open) CloseDevice();
  std::lock_guard lock(mutex_);
  if (stats_.in_gap) {
    AddGap(gap_start_ns, MonotonicNs() - session_start_ns_, reason);
    stats_.in_gap = false;
  }
}

GloveWorker::GloveWorker(std::string port, devices::CyberGloveOptions options,
                         devices::cyberglove::Calibration calibration, WorkerOptions worker)
    : DeviceWorker("glove", worker),
      driver_(std::move(port), std::move(options)),
      calibration_(std::move(calibration)) {}

int GloveWorker::ReadSome(int timeout_ms, int64_t* first_t_ns) {
  records_.clear();
  driver_.Read(timeout_ms, &records_);
  std::lock_guard lock(mutex_);
  counters_ = driver_.counters();
  if (records_.empty()) return 0;
  *first_t_ns = records_.front().t_ns;
  for (const auto& r : records_) {
    session::GloveSample s;
    s.device_id = device_id_;
    s.t_ns = r.t_ns - session_start_ns_;
    s.raw = r.raw;
    s.angles_rad = devices::cyberglove::RawToAngles(r.raw, calibration_);
    NoteSample(0, s.t_ns);
    samples_.push_back(std::move(s));
  }
  return static_cast<int>(records_.size());
}

void GloveWorker::UpdateCounters(WorkerStats* s) const {
  s->dropped_records = counters_.dropped_records;
  s->garbage_bytes = counters_.garbage_bytes;
  s->garbage_runs = counters_.garbage_runs;
  s->device_errors = counters_.error_reports;
}

std::vector<session::GloveSample> GloveWorker::TakeSamples() {
  std::lock_guard lock(mutex_);
  return std::exchange(samples_, {});
}

TrackerWorker::TrackerWorker(std::string port, devices::FastrakOptions options,
                             WorkerOptions worker)
    : DeviceWorker("tracker", worker), driver_(std::move(port), std::move(options)) {}

int TrackerWorker::ReadSome(int timeout_ms, int64_t* first_t_ns) {
  poses_.clear();
  driver_.Read(timeout_ms, &poses_);
  std::lock_guard lock(mutex_);
  counters_ = driver_.counters();
  if (poses_.empty()) return 0;
  *first_t_ns = poses_.front().t_ns;
  for (const auto& p : poses_) {
    session::TrackerSample s;
    s.device_id = device_id_;
    s.station = p.station;
    s.t_ns = p.t_ns - session_start_ns_;
    s.position_m = p.position_m;
    s.orientation = p.orientation;
    NoteSample(s.station, s.t_ns);
    samples_.push_back(s);
  }
  return static_cast<int>(poses_.size());
}

void TrackerWorker::UpdateCounters(WorkerStats* s) const {
  s->dropped_records = counters_.dropped_records;
  s->garbage_bytes = counters_.garbage_bytes;
  s->garbage_runs = counters_.garbage_runs;
  s->device_errors = counters_.error_records;
}

std::vector<session::TrackerSample> TrackerWorker::TakeSamples() {
  std::lock_guard lock(mutex_);
  return std::exchange(samples_, {});
}

}  // namespace pbdvr::capture

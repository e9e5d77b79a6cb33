#include "pbdvr/capture/capture.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pbdvr/core/error.h"

namespace pbdvr::capture {
namespace fs = std::filesystem;
using devices::MonotonicNs;

std::string CaptureOptions::Check() const {
  if (glove_port.empty() && tracker_port.empty())
    return "no device: give a glove and/or a tracker port";
  if (!glove_port.empty()) {
    if (std::string p = glove.Check(); !p.empty()) return p;
  }
  if (!tracker_port.empty()) {
    if (std::string p = tracker.Check(); !p.empty()) return p;
  }
  if (!(duration_s >= 0 && duration_s < 1e7)) return "duration_s must be >= 0 (0: until stopped)";
  if (!(watchdog_s >= 0.2 && watchdog_s <= 60)) return "watchdog_s must be in [0.2, 60]";
  if (!(stall_gap_s > 0 && stall_gap_s <= watchdog_s)) {
    return "stall_gap_s must be in (0, watchdog_s]";
  }
  if (!(commit_interval_s > 0 && commit_interval_s <= 1)) {
    return "commit_interval_s must be in (0, 1]: a crash loses at most this much";
  }
  if (!(status_interval_s > 0)) return "status_interval_s must be > 0";
  return {};
}

void CaptureOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "duration_s", &duration_s, "stop after this many seconds (0: until stopped)");
  r.Add(section, "watchdog_s", &watchdog_s, "reopen a device silent for this long, s");
  r.Add(section, "stall_gap_s", &stall_gap_s,
        "record a pause between samples longer than this as a gap, s (validate: 0.25)");
  r.Add(section, "commit_interval_s", &commit_interval_s,
        "longest time between durable commits, s");
  r.Add(section, "subject", &subject, "subject name stored in the session meta");
}

std::string CaptureStatus::Line() const {
  std::string line = fmt::format("{:7.1f} s", elapsed_s);
  for (const auto& d : devices) {
    line += fmt::format(" | {} {:6.1f} Hz", d.name, d.rate_hz);
    if (d.stats.dropped_records) line += fmt::format(" drop {}", d.stats.dropped_records);
    if (d.stats.garbage_runs) line += fmt::format(" junk {}", d.stats.garbage_runs);
    if (d.stats.in_gap) line += " NO DATA";
  }
  line += fmt::format(" | gaps {} | {:.1f} MB", gaps, static_cast<double>(file_bytes) / 1e6);
  return line;
}

namespace {

int64_t FileBytes(const std::string& path) {
  std::error_code ec;
  int64_t total = 0;
  for (const char* side : {"", "-wal"}) {
    const auto n = fs::file_size(path + side, ec);
    if (!ec) total += static_cast<int64_t>(n);
  }
  return total;
}

}  // namespace

SampleTap::SampleTap(size_t capacity_samples) : capacity_(std::max<size_t>(capacity_samples, 1)) {}

void SampleTap::Offer(const std::vector<session::GloveSample>& glove,
                      const std::vector<session::TrackerSample>& tracker,
                      const std::vector<session::Gap>& gaps) {
  offered_ += static_cast<int64_t>(glove.size() + tracker.size());
  const auto room = [&] {
    const size_t used = queued_.load() + staged_.glove.size() + staged_.tracker.size();
    return used < capacity_ ? capacity_ - used : 0;
  };
  size_t n = std::min(room(), glove.size());
  staged_.glove.insert(staged_.glove.end(), glove.begin(), glove.begin() + n);
  dropped_ += static_cast<int64_t>(glove.size() - n);
  n = std::min(room(), tracker.size());
  staged_.tracker.insert(staged_.tracker.end(), tracker.begin(), tracker.begin() + n);
  dropped_ += static_cast<int64_t>(tracker.size() - n);
  staged_.gaps.insert(staged_.gaps.end(), gaps.begin(), gaps.end());
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (lock.owns_lock()) HandOver();  // else: the viewer is taking; at the next drain
}

void SampleTap::OfferStatus(const CaptureStatus& status) {
  staged_.status = status;
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (lock.owns_lock()) HandOver();
}

void SampleTap::Flush() {
  const std::lock_guard lock(mutex_);
  HandOver();
}

void SampleTap::HandOver() {
  const auto move_all = [](auto& from, auto& to) {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
    from.clear();
  };
  queued_ += staged_.glove.size() + staged_.tracker.size();
  move_all(staged_.glove, shared_.glove);
  move_all(staged_.tracker, shared_.tracker);
  move_all(staged_.gaps, shared_.gaps);
  if (staged_.status) shared_.status = std::move(staged_.status);
  staged_.status.reset();
}

TapBatch SampleTap::Take() {
  TapBatch out;
  const std::lock_guard lock(mutex_);
  std::swap(out, shared_);
  queued_ = 0;
  return out;
}

void SampleTap::PostDerived(DerivedRows rows) {
  if (rows.empty()) return;
  const std::lock_guard lock(mutex_);
  derived_.events.insert(derived_.events.end(), std::make_move_iterator(rows.events.begin()),
                         std::make_move_iterator(rows.events.end()));
  derived_.poses.insert(derived_.poses.end(), std::make_move_iterator(rows.poses.begin()),
                        std::make_move_iterator(rows.poses.end()));
}

DerivedRows SampleTap::TakeDerived(bool wait) {
  DerivedRows out;
  std::unique_lock lock(mutex_, std::defer_lock);
  if (wait) {
    lock.lock();
  } else if (!lock.try_lock()) {
    return out;
  }
  std::swap(out, derived_);
  return out;
}

CaptureResult RunCapture(const CaptureOptions& options, const CaptureSetup& setup,
                         const std::string& path, const std::function<bool()>& should_stop,
                         const std::function<void(const CaptureStatus&)>& on_status,
                         SampleTap* tap) {
  if (const std::string problem = options.Check(); !problem.empty()) throw Error(problem);
  if (path.empty()) throw Error("no output session path");
  if (fs::exists(path) && !options.overwrite) {
    Fail("{}: already exists (use --overwrite to replace it)", path);
  }
  WorkerOptions wo;
  wo.watchdog_s = options.watchdog_s;
  wo.stall_gap_s = options.stall_gap_s;

  // Identify both devices before anything is written.
  std::unique_ptr<GloveWorker> glove;
  std::unique_ptr<TrackerWorker> tracker;
  devices::cyberglove::Calibration calibration;
  if (!options.glove_port.empty()) {
    glove = std::make_unique<GloveWorker>(options.glove_port, options.glove,
                                          devices::cyberglove::Calibration{}, wo);
    glove->Open();
    const auto& id = glove->driver().identity();
    calibration = setup.calibration.value_or(devices::cyberglove::Calibration::Default(id.sensors));
    calibration.right_handed = id.right_handed;
    if (const std::string p = calibration.Check(id.sensors); !p.empty()) {
      Fail("glove on {}: calibration does not fit this glove: {}", options.glove_port, p);
    }
    glove->set_calibration(calibration);
  }
  if (!options.tracker_port.empty()) {
    tracker = std::make_unique<TrackerWorker>(options.tracker_port, options.tracker, wo);
    tracker->Open();
  }

  session::WriterOptions wopt;
  wopt.atomic = false;
  wopt.overwrite = options.overwrite;
  wopt.commit_interval_ns = static_cast<int64_t>(options.commit_interval_s * 1e9);
  auto writer = session::SessionWriter::Create(path, wopt);
  writer->SetMeta("rig", "CyberGlove + FASTRAK (pbdvr capture)");
  if (!options.subject.empty()) writer->SetMeta("subject", options.subject);
  for (const auto& [k, v] : setup.meta) writer->SetMeta(k, v);
  for (const auto& f : setup.frames) writer->AddFrame(f);
  for (const auto& o : setup.objects) writer->AddObject(o);

  std::vector<DeviceReport> reports;
  if (glove) {
    const auto& id = glove->driver().identity();
    session::DeviceInfo d;
    d.kind = "glove";
    d.model = fmt::format("CyberGlove {}", id.sensors);
    d.port = options.glove_port;
    d.rate_hz = options.glove.rate_hz;
    nlohmann::json cfg = {{"sensors", id.sensors},
                          {"mask", fmt::format("0x{:06X}", id.mask)},
                          {"right_handed", id.right_handed},
                          {"version", id.version},
                          {"stream", options.glove.stream},
                          {"timestamp", options.glove.timestamp},
                          {"status_byte", options.glove.status_byte},
                          {"angles", "22-sensor order, rad"},
                          {"distal_coupled", id.sensors == 18},
                          {"ack_bytes", id.ack_bytes},
                          {"stop", id.stop_form},
                          {"baud", options.glove.serial.baud}};
    d.config_json = cfg.dump();
    const int64_t device_id = writer->AddDevice(d);
    if (!id.right_handed)
      writer->SetMeta("hand", "left");
    else
      writer->SetMeta("hand", "right");
    for (int i = 0; i < id.sensors; ++i) {
      writer->AddCalibration({device_id, i, calibration.offset[i], calibration.gain[i]});
    }
    reports.push_back({"glove", device_id, 0, options.glove.rate_hz, 0, {}});
  }
  if (tracker) {
    const auto& id = tracker->driver().identity();
    session::DeviceInfo d;
    d.kind = "tracker";
    d.model = "FASTRAK";
    d.port = options.tracker_port;
    d.rate_hz = 120.0 / options.tracker.stations;
    nlohmann::json cfg = {{"stations", options.tracker.stations},
                          {"format", std::string(ToString(options.tracker.format))},
                          {"angles", std::string(ToString(options.tracker.angles))},
                          {"units", "cm"},
                          {"active", id.active},
                          {"firmware", id.status.firmware},
                          {"system_id", id.status.system_id},
                          {"baud", options.tracker.serial.baud}};
    d.config_json = cfg.dump();
    reports.push_back({"tracker", writer->AddDevice(d), 0, d.rate_hz, 0, {}});
  }
  writer->Commit();

  const int64_t start_ns = MonotonicNs();
  if (tap) {
    tap->SetSessionStart(std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count());
  }
  size_t r = 0;
  if (glove) glove->Start(reports[r++].device_id, start_ns);
  if (tracker) tracker->Start(reports[r++].device_id, start_ns);

  CaptureResult result;
  std::vector<session::Gap> all_gaps;
  const auto stop_all = [&] {
    if (glove) glove->Stop();
    if (tracker) tracker->Stop();
  };
  const auto drain = [&] {
    size_t i = 0;
    std::vector<session::GloveSample> glove_samples;
    std::vector<session::TrackerSample> tracker_samples;
    std::vector<session::Gap> gaps;
    if (glove) {
      glove_samples = glove->TakeSamples();
      for (const auto& s : glove_samples) writer->AddGloveSample(s);
      reports[i++].samples += static_cast<int64_t>(glove_samples.size());
      for (auto& g : glove->TakeGaps()) gaps.push_back(std::move(g));
    }
    if (tracker) {
      tracker_samples = tracker->TakeSamples();
      for (const auto& s : tracker_samples) writer->AddTrackerSample(s);
      reports[i].samples += static_cast<int64_t>(tracker_samples.size());
      for (auto& g : tracker->TakeGaps()) gaps.push_back(std::move(g));
    }
    for (const auto& g : gaps) {
      writer->AddGap(g);
      all_gaps.push_back(g);
    }
    if (tap) {
      tap->Offer(glove_samples, tracker_samples, gaps);
      const DerivedRows rows = tap->TakeDerived();
      for (const auto& e : rows.events) writer->AddEvent(e);
      for (const auto& p : rows.poses) writer->AddObjectPose(p);
    }
  };

  const auto duration_ns = static_cast<int64_t>(options.duration_s * 1e9);
  const auto status_ns = static_cast<int64_t>(options.status_interval_s * 1e9);
  int64_t next_status = start_ns + status_ns;
  std::vector<int64_t> last_counts(reports.size(), 0);
  int64_t last_status_ns = start_ns;
  try {
    while (true) {
      const int64_t now = MonotonicNs();
      if (duration_ns > 0 && now - start_ns >= duration_ns) {
        result.status = CaptureResult::Status::kCompleted;
        break;
      }
      if (should_stop && should_stop()) {
        result.status = CaptureResult::Status::kStopped;
        break;
      }
      drain();
      writer->MaybeCommit();
      if ((on_status || tap) && now >= next_status) {
        CaptureStatus st;
        st.elapsed_s = static_cast<double>(now - start_ns) * 1e-9;
        st.devices = reports;
        size_t i = 0;
        if (glove) st.devices[i++].stats = glove->stats();
        if (tracker) st.devices[i].stats = tracker->stats();
        const double dt = static_cast<double>(now - last_status_ns) * 1e-9;
        for (size_t k = 0; k < reports.size(); ++k) {
          const double per = reports[k].name == "tracker" ? options.tracker.stations : 1;
          st.devices[k].rate_hz =
              static_cast<double>(reports[k].samples - last_counts[k]) / dt / per;
          last_counts[k] = reports[k].samples;
          st.gaps += st.devices[k].stats.gaps + (st.devices[k].stats.in_gap ? 1 : 0);
        }
        st.file_bytes = FileBytes(path);
        last_status_ns = now;
        next_status = now + status_ns;
        if (on_status) on_status(st);
        if (tap) tap->OfferStatus(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const int64_t end_ns = MonotonicNs();
    stop_all();
    drain();
    if (tap) tap->Flush();
    result.duration_s = static_cast<double>(end_ns - start_ns) * 1e-9;
    writer->SetMeta("duration_s", fmt::format("{:.3f}", result.duration_s));
    writer->Close();
  } catch (...) {
    stop_all();
    throw;
  }

  size_t i = 0;
  if (glove) reports[i++].stats = glove->stats();
  if (tracker) reports[i].stats = tracker->stats();
  std::string parts;
  for (auto& d : reports) {
    const double per = d.name == "tracker" ? options.tracker.stations : 1;
    d.rate_hz =
        result.duration_s > 0 ? static_cast<double>(d.samples) / result.duration_s / per : 0;
    parts += fmt::format("{}{} {} samples ({:.1f} Hz{}, {} dropped, {} garbage runs of {} bytes)",
                         parts.empty() ? "" : ", ", d.name, d.samples, d.rate_hz,
                         d.name == "tracker" ? " per station" : "", d.stats.dropped_records,
                         d.stats.garbage_runs, d.stats.garbage_bytes);
  }
  result.devices = reports;
  result.gaps = all_gaps;
  result.message =
      result.status == CaptureResult::Status::kCompleted ? "duration reached" : "stopped";
  result.summary = fmt::format("captured {:.1f} s ({}): {}; {} gaps -> {}", result.duration_s,
                               result.message, parts, all_gaps.size(), path);
  return result;
}

std::string_view ToString(CaptureResult::Status status) {
  switch (status) {
    case CaptureResult::Status::kCompleted:
      return "completed";
    case CaptureResult::Status::kStopped:
      return "stopped";
  }
  return {};
}

}  // namespace pbdvr::capture

#include "pbdvr/devices/fastrak_driver.h"

#include <fmt/format.h>

namespace pbdvr::devices {
namespace ft = fastrak;

std::string FastrakOptions::Check() const {
  if (stations < 1 || stations > 4)
    return fmt::format("tracker stations must be 1..4, not {}", stations);
  if (ToString(format).empty()) {
    return fmt::format("tracker format must be ascii or binary, not {}", static_cast<int>(format));
  }
  if (ToString(angles).empty()) {
    return fmt::format("tracker angles must be quaternion or euler, not {}",
                       static_cast<int>(angles));
  }
  if (!(reply_timeout_s > 0 && reply_timeout_s <= 30))
    return "tracker reply_timeout_s must be in (0, 30]";
  return serial.Check();
}

void FastrakOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "stations", &stations, "receivers to read (stations 1..N must be active)");
  r.AddEnum(section, "format", &format, ft::kFormatNames, "FASTRAK record format (F or f)");
  r.AddEnum(section, "angles", &angles, kTrackerAnglesNames,
            "orientation output item: quaternion (11) or Euler angles (4)");
  r.Add(section, "reply_timeout_s", &reply_timeout_s, "wait for each identification reply, s");
  serial.Describe(r, section);
}

std::vector<int> FastrakOptions::OutputList() const {
  return angles == TrackerAngles::kEuler ? std::vector<int>{2, 4, 1} : std::vector<int>{2, 11, 1};
}

ft::Format FastrakOptions::RecordFormat() const { return format; }

TrackerPose ToPose(const ft::Record& record, bool centimetres) {
  TrackerPose p;
  p.station = record.station;
  p.t_ns = record.t_ns;
  p.position_m = record.position * (centimetres ? 0.01 : ft::kInch_m);
  p.orientation = ft::Orientation(record);
  p.status = record.status;
  return p;
}

FastrakDriver::FastrakDriver(std::string port, FastrakOptions options)
    : port_path_(std::move(port)), options_(std::move(options)) {}

FastrakDriver::~FastrakDriver() { Close(); }

void FastrakDriver::Fail(std::string_view why) const {
  throw Error(fmt::format("tracker on {}: {}", port_path_, why));
}

std::string FastrakDriver::Query(std::string_view command, std::string_view prefix, size_t size) {
  const auto line = port_->Ask(command, options_.reply_timeout_s,
                               [&](std::string& buf) -> std::optional<std::string> {
                                 for (size_t start = buf.find(prefix); start != std::string::npos;
                                      start = buf.find(prefix, start + 1)) {
                                   if (buf.size() - start < size) break;
                                   std::string l = buf.substr(start, size);
                                   if (l.size() >= 2 && l.compare(l.size() - 2, 2, "\r\n") == 0)
                                     return l;
                                 }
                                 return std::nullopt;
                               });
  return line.value_or("");
}

void FastrakDriver::Identify() {
  Close();
  if (const std::string problem = options_.Check(); !problem.empty()) Fail(problem);
  port_ = std::make_unique<SerialPort>(port_path_, options_.serial);
  identity_ = TrackerIdentity{};
  // Stop continuous output left on by a previous run, ASCII replies, centimetres.
  port_->Write("c");
  port_->Drain(60, 400);
  port_->Write("F");
  port_->Write("u");
  const std::string status_line = Query("S", "2", ft::kStatusSize);
  const auto status = ft::ParseStatus(status_line);
  if (!status) {
    Fail(
        fmt::format("no valid status record in answer to S within {} s: is a FASTRAK "
                    "connected and powered at this port and baud rate?",
                    options_.reply_timeout_s));
  }
  identity_.status = *status;
  if (!status->centimetres()) Fail("status record says the unit did not switch to centimetres (u)");
  if (status->self_test != "000") {
    Fail(fmt::format("self-test errors '{}' in the status record", status->self_test));
  }
  const std::string l = Query("l1\r", "21l", 9);
  if (l.size() != 9) Fail("no answer to the station query l1");
  identity_.active = l.substr(3, 4);
  for (int st = 1; st <= options_.stations; ++st) {
    if (identity_.active[static_cast<size_t>(st - 1)] != '1') {
      Fail(fmt::format("station {} is not active (station flags {}); is its receiver plugged in?",
                       st, identity_.active));
    }
  }
  const std::vector<int> items = options_.OutputList();
  for (int st = 1; st <= options_.stations; ++st) {
    std::string cmd = fmt::format("O{}", st);
    for (int item : items) cmd += fmt::format(",{}", item);
    port_->Write(cmd + "\r");
  }
  if (options_.RecordFormat() == ft::Format::kBinary) port_->Write("f");
  decoder_.Configure(items, options_.RecordFormat());
  decoder_.set_byte_time_ns(10'000'000'000LL / options_.serial.baud);
}

void FastrakDriver::StartStreaming() {
  if (!port_) Fail("port is not open");
  // Nothing streams before this moment: no record may be dated before it.
  decoder_.set_time_floor_ns(MonotonicNs());
  port_->Write("C");
}

void FastrakDriver::Close() {
  if (!port_) return;
  try {
    port_->Write("c");
  } catch (const Error&) {
    // Already gone.
  }
  port_.reset();
}

void FastrakDriver::Read(int timeout_ms, std::vector<TrackerPose>* out) {
  if (!port_) throw DeviceLost(fmt::format("tracker on {}: port is not open", port_path_));
  uint8_t chunk[2048];
  const size_t n = port_->Read(chunk, sizeof chunk, timeout_ms);
  if (n == 0) return;
  records_.clear();
  const int64_t now = MonotonicNs();
  decoder_.Feed(chunk, n, now, &records_);
  decoder_.set_time_floor_ns(now);  // the next read's bytes arrived after this one returned
  for (auto& r : records_) {
    if (r.station > options_.stations) continue;
    if (r.t_ns <= last_t_ns_) r.t_ns = last_t_ns_ + 1;
    last_t_ns_ = r.t_ns;
    out->push_back(ToPose(r, true));
  }
}

}  // namespace pbdvr::devices

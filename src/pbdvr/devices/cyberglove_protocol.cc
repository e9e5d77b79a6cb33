#include "pbdvr/devices/cyberglove_protocol.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace pbdvr::devices::cyberglove {
namespace {

// 22-order index of each of the 18 sensors (distal joints 6, 9, 13, 17 are missing).
constexpr int k18To22[18] = {0, 1, 2, 3, 4, 5, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20, 21};
// PIP -> DIP pairs in 22 order for the four fingers.
constexpr int kPip22[4] = {5, 8, 12, 16};
constexpr int kDip22[4] = {6, 9, 13, 17};
// 22-order angles a left hand mirrors: thumb abduction, finger abductions, wrist yaw.
constexpr int kMirrored22[5] = {3, 10, 14, 18, 21};

bool IsHeader(uint8_t b) { return b == 'S' || b == 'G'; }

}  // namespace

uint32_t StandardMask(int sensors) { return sensors == 18 ? kMask18 : sensors == 22 ? kMask22 : 0; }

int MaskCount(uint32_t mask) { return __builtin_popcount(mask & 0xFFFFFF); }

std::string EncodeRecord(const Record& record, const RecordFormat& format) {
  std::string out;
  out.reserve(static_cast<size_t>(format.BodySize()) + 8);
  out += record.header;
  for (int i = 0; i < format.values; ++i) {
    const uint8_t v = i < static_cast<int>(record.raw.size()) ? record.raw[i] : 1;
    out += static_cast<char>(v);
  }
  if (format.timestamp) {
    const uint32_t t = record.device_time.value_or(0);
    uint8_t flag = 0x80;
    std::string bytes;
    for (int k = 0; k < 4; ++k) {
      uint8_t b = static_cast<uint8_t>(t >> (8 * k));
      if (b == 0) {
        b ^= 1;
        flag |= static_cast<uint8_t>(1u << k);
      }
      bytes += static_cast<char>(b);
    }
    out += static_cast<char>(flag);
    out += bytes;
  }
  if (format.status) out += static_cast<char>(record.status.value_or(0x81) | 0x80);
  for (char code : record.errors) {
    out += 'e';
    out += code;
  }
  out += '\0';
  return out;
}

std::string DescribeError(char code) {
  switch (code) {
    case 's':
      return "sample rate cannot be sustained";
    case 'g':
      return "glove not plugged in";
    case '?':
      return "unknown command";
    case 'n':
      return "bad number";
    case 'y':
      return "sync too fast";
    default:
      return fmt::format("error code 0x{:02x}", static_cast<unsigned char>(code));
  }
}

void Decoder::Reset() {
  buffer_.clear();
  times_.clear();
  discards_.Reset();
}

void Decoder::Feed(const uint8_t* data, size_t size, int64_t t_ns, std::vector<Record>* out) {
  size_t begin = 0;
  for (size_t i = 0; i < size; ++i) {
    buffer_.push_back(data[i]);
    times_.push_back(
        std::max(t_ns - static_cast<int64_t>(size - 1 - i) * byte_time_ns_, floor_ns_));
    if (data[i] == 0) {
      OnFrame(begin, buffer_.size() - 1, out);
      buffer_.clear();
      times_.clear();
    }
  }
  // A frame that never ends (a glove streaming zeros-free garbage) must not grow forever.
  const size_t limit = static_cast<size_t>(format_.BodySize()) * 8 + 64;
  if (buffer_.size() > limit) {
    const size_t cut = buffer_.size() - limit / 2;
    discards_.Discard(static_cast<int64_t>(cut));
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(cut));
    times_.erase(times_.begin(), times_.begin() + static_cast<long>(cut));
  }
  counters_.garbage_bytes = discards_.bytes();
  counters_.garbage_runs = discards_.runs();
  counters_.dropped_records = discards_.lost_records();
}

void Decoder::OnFrame(size_t begin, size_t end, std::vector<Record>* out) {
  // Frame = buffer_[begin, end), terminator at `end`.
  const size_t len = end - begin;
  const size_t body = static_cast<size_t>(format_.BodySize());
  const auto record_bytes = static_cast<int64_t>(body + 2);
  // Candidates: header at len-1-body-2k for k error pairs (k = 0 first: the common case).
  for (size_t k = 0; 1 + body + 2 * k <= len && k <= 4; ++k) {
    const size_t h = begin + len - 1 - body - 2 * k;
    if (!IsHeader(buffer_[h])) continue;
    bool pairs_ok = true;
    for (size_t p = 0; p < k; ++p) {
      if (buffer_[h + 1 + body + 2 * p] != 'e') pairs_ok = false;
    }
    if (!pairs_ok) continue;
    // The flag byte of the timestamp is 0x80 plus four flags, the status byte has bit 7 set:
    // a frame whose bytes there break this is not a record (one that lost bytes, completed by
    // stray bytes in front of it). Plain records have no such check (no checksum either).
    const size_t after = h + 1 + static_cast<size_t>(format_.values);
    if (format_.timestamp && (buffer_[after] & 0xF0) != 0x80) continue;
    if (format_.status && !(buffer_[after + (format_.timestamp ? 5 : 0)] & 0x80)) continue;
    Record r;
    r.header = static_cast<char>(buffer_[h]);
    r.t_ns = times_[h];
    size_t pos = h + 1;
    r.raw.assign(buffer_.begin() + static_cast<long>(pos),
                 buffer_.begin() + static_cast<long>(pos) + format_.values);
    pos += static_cast<size_t>(format_.values);
    if (format_.timestamp) {
      const uint8_t flag = buffer_[pos++];
      uint32_t t = 0;
      for (int b = 0; b < 4; ++b) {
        uint8_t v = buffer_[pos++];
        if (flag & (1u << b)) v ^= 1;
        t |= static_cast<uint32_t>(v) << (8 * b);
      }
      r.device_time = t;
    }
    if (format_.status) r.status = buffer_[pos++];
    for (size_t p = 0; p < k; ++p) r.errors += static_cast<char>(buffer_[pos + 2 * p + 1]);
    discards_.Discard(static_cast<int64_t>(h - begin));
    discards_.Accept(record_bytes);
    counters_.records++;
    if (!r.errors.empty()) {
      counters_.error_reports++;
      counters_.last_errors = r.errors;
    }
    out->push_back(std::move(r));
    return;
  }
  // Not a record. An acknowledgement ("A", "AA")? An error report ("e?", "Seg": glove gone)?
  std::string text(buffer_.begin() + static_cast<long>(begin),
                   buffer_.begin() + static_cast<long>(end));
  if (!text.empty() && text.size() <= 2 && std::isalpha(static_cast<unsigned char>(text[0])) &&
      !IsHeader(static_cast<uint8_t>(text[0]))) {
    counters_.acks++;
    discards_.Accept(record_bytes);
    return;
  }
  const size_t e = text.rfind('e');
  if (e != std::string::npos && e + 1 < text.size()) {
    counters_.error_reports++;
    counters_.last_errors = text.substr(e + 1, 1);
    if (text[e + 1] == 'g') counters_.glove_unplugged++;
  }
  // A lone header is a record cut short by a 0 sensor byte: the glove is not connected.
  if (text.size() == 1 && IsHeader(static_cast<uint8_t>(text[0]))) counters_.glove_unplugged++;
  discards_.Discard(static_cast<int64_t>(len + 1));
  discards_.Cut(record_bytes);
}

Calibration Calibration::Default(int sensors) {
  Calibration c;
  c.offset.assign(static_cast<size_t>(sensors), 40.0);
  c.gain.assign(static_cast<size_t>(sensors), 0.01);
  return c;
}

std::string Calibration::Check(int sensors) const {
  if (static_cast<int>(offset.size()) != sensors || static_cast<int>(gain.size()) != sensors) {
    return fmt::format("calibration has {} offsets and {} gains for a {}-sensor glove",
                       offset.size(), gain.size(), sensors);
  }
  for (int i = 0; i < sensors; ++i) {
    if (!std::isfinite(offset[i]) || !std::isfinite(gain[i])) {
      return fmt::format("sensor {}: offset and gain must be finite", i);
    }
    if (gain[i] == 0.0) return fmt::format("sensor {}: gain is zero", i);
  }
  return {};
}

double CoupledDistal(double pip_rad) {
  const double a = std::abs(pip_rad);
  return std::copysign(0.32 * a * a + 0.17 * a, pip_rad);
}

int SensorToAngleIndex(int sensors, int sensor) { return sensors == 18 ? k18To22[sensor] : sensor; }

std::vector<double> RawToAngles(const std::vector<uint8_t>& raw, const Calibration& calibration) {
  const int sensors = static_cast<int>(raw.size());
  std::vector<double> angles(kNumAngles, 0.0);
  for (int i = 0; i < sensors && i < static_cast<int>(calibration.gain.size()); ++i) {
    angles[SensorToAngleIndex(sensors, i)] = (raw[i] - calibration.offset[i]) * calibration.gain[i];
  }
  if (!calibration.right_handed) {
    for (int j : kMirrored22) angles[j] = -angles[j];
  }
  if (sensors == 18) {
    for (int f = 0; f < 4; ++f) angles[kDip22[f]] = CoupledDistal(angles[kPip22[f]]);
  }
  return angles;
}

std::vector<uint8_t> AnglesToRaw(const std::vector<double>& angles22,
                                 const Calibration& calibration) {
  const int sensors = static_cast<int>(calibration.gain.size());
  std::vector<double> a = angles22;
  a.resize(kNumAngles, 0.0);
  if (!calibration.right_handed) {
    for (int j : kMirrored22) a[j] = -a[j];
  }
  std::vector<uint8_t> raw(static_cast<size_t>(sensors));
  for (int i = 0; i < sensors; ++i) {
    const double v =
        a[SensorToAngleIndex(sensors, i)] / calibration.gain[i] + calibration.offset[i];
    raw[i] = static_cast<uint8_t>(std::clamp(std::lround(v), 1L, 255L));
  }
  return raw;
}

}  // namespace pbdvr::devices::cyberglove

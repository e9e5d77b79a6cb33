#include "pbdvr/devices/fastrak_protocol.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace pbdvr::devices::fastrak {
namespace {

constexpr double kPi = 3.141592653589793;

int ItemValues(int item) { return item == 2 || item == 4 ? 3 : item == 11 ? 4 : 0; }
int ItemFixedBytes(int item) { return item == 0 ? 1 : item == 1 ? 2 : 0; }

// A 7-character field: spaces, one optional sign, digits and one point (fields may touch, so
// parse by width; never by whitespace).
bool ParseField(const uint8_t* p, double* value) {
  char text[kFieldWidth + 1];
  std::memcpy(text, p, kFieldWidth);
  text[kFieldWidth] = 0;
  int i = 0;
  while (i < kFieldWidth && text[i] == ' ') ++i;
  if (i < kFieldWidth && (text[i] == '-' || text[i] == '+')) ++i;
  int digits = 0, points = 0;
  for (; i < kFieldWidth; ++i) {
    if (text[i] >= '0' && text[i] <= '9') {
      ++digits;
    } else if (text[i] == '.' && points == 0) {
      ++points;
    } else {
      return false;
    }
  }
  if (digits == 0) return false;
  *value = std::strtod(text, nullptr);
  return std::isfinite(*value);
}

void AppendField(std::string* out, double value, int decimals) {
  const double limit = decimals == 2 ? 999.99 : 9.9999;  // widest signed value in 7 chars
  std::string f = fmt::format("{:7.{}f}", std::clamp(value, -limit, limit), decimals);
  if (f.size() > kFieldWidth) f = f.substr(0, kFieldWidth);
  *out += f;
}

void AppendFloat(std::string* out, double value) {
  const float f = static_cast<float>(value);
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  for (int k = 0; k < 4; ++k) *out += static_cast<char>((bits >> (8 * k)) & 0xFF);
}

float ReadFloat(const uint8_t* p) {
  const uint32_t bits = static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
                        static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace

std::string CheckItems(const std::vector<int>& items) {
  if (items.empty()) return "empty output list";
  bool has_data = false;
  for (int item : items) {
    if (ItemValues(item) == 0 && ItemFixedBytes(item) == 0) {
      return fmt::format("output-list item {} is not supported (use 0, 1, 2, 4, 11)", item);
    }
    has_data |= ItemValues(item) > 0;
  }
  if (!has_data) return "output list has no data items";
  return {};
}

int RecordSize(const std::vector<int>& items, Format format) {
  int size = 3;
  for (int item : items) {
    size += ItemFixedBytes(item) + ItemValues(item) * (format == Format::kAscii ? kFieldWidth : 4);
  }
  return size;
}

std::string EncodeRecord(const Record& record, const std::vector<int>& items, Format format) {
  std::string out;
  out += '0';
  out += static_cast<char>('0' + record.station);
  out += record.status;
  const Eigen::Quaterniond q = Orientation(record);
  const Eigen::Vector3d euler = record.euler_deg.value_or(QuaternionToEuler(q));
  for (int item : items) {
    std::vector<double> values;
    int decimals = 2;
    if (item == 0) out += ' ';
    if (item == 1) out += "\r\n";
    if (item == 2) values = {record.position.x(), record.position.y(), record.position.z()};
    if (item == 4) values = {euler.x(), euler.y(), euler.z()};
    if (item == 11) {
      values = {q.w(), q.x(), q.y(), q.z()};
      decimals = 4;
    }
    for (double v : values) {
      if (format == Format::kAscii) {
        AppendField(&out, v, decimals);
      } else {
        AppendFloat(&out, v);
      }
    }
  }
  return out;
}

Eigen::Quaterniond EulerToQuaternion(const Eigen::Vector3d& d) {
  const double k = kPi / 180.0;
  return Eigen::Quaterniond(Eigen::AngleAxisd(d.x() * k, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(d.y() * k, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(d.z() * k, Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d QuaternionToEuler(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const double el = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double az = std::atan2(r(1, 0), r(0, 0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  return Eigen::Vector3d(az, el, roll) * (180.0 / kPi);
}

Eigen::Quaterniond Orientation(const Record& record) {
  if (record.quaternion) return record.quaternion->normalized();
  if (record.euler_deg) return EulerToQuaternion(*record.euler_deg);
  return Eigen::Quaterniond::Identity();
}

std::string EncodeStatus(const Status& s) {
  std::string out = fmt::format("2{}S{:03X}", s.station, s.flags & 0xFFF);
  out += (s.self_test + "000").substr(0, 3);
  out += "      ";
  out += fmt::format("{:<6.6}", s.firmware);
  out += fmt::format("{:<32.32}", s.system_id);
  out += "\r\n";
  return out;
}

std::optional<Status> ParseStatus(const std::string& b) {
  if (b.size() != kStatusSize || b[0] != '2' || b[2] != 'S' || b.substr(53) != "\r\n") return {};
  if (b[1] < '1' || b[1] > '4') return {};
  Status s;
  s.station = b[1] - '0';
  try {
    size_t used = 0;
    s.flags = std::stoi(b.substr(3, 3), &used, 16);
    if (used != 3) return {};
  } catch (const std::exception&) {
    return {};
  }
  s.self_test = b.substr(6, 3);
  s.firmware = b.substr(15, 6);
  s.system_id = b.substr(21, 32);
  return s;
}

void Decoder::Configure(std::vector<int> items, Format format) {
  items_ = std::move(items);
  format_ = format;
  Reset();
}

void Decoder::Reset() {
  buffer_.clear();
  times_.clear();
}

bool Decoder::Parse(size_t pos, Record* r) const {
  const uint8_t* p = buffer_.data() + pos;
  if (p[0] != '0' || p[1] < '1' || p[1] > '4') return false;
  if (!(p[2] == ' ' || std::isalpha(p[2]))) return false;
  r->station = p[1] - '0';
  r->status = static_cast<char>(p[2]);
  r->euler_deg.reset();
  r->quaternion.reset();
  size_t off = 3;
  for (int item : items_) {
    if (item == 0) {
      if (p[off] != ' ') return false;
      off += 1;
      continue;
    }
    if (item == 1) {
      if (p[off] != '\r' || p[off + 1] != '\n') return false;
      off += 2;
      continue;
    }
    double v[4];
    const int count = ItemValues(item);
    for (int k = 0; k < count; ++k) {
      if (format_ == Format::kAscii) {
        if (!ParseField(p + off, &v[k])) return false;
        off += kFieldWidth;
      } else {
        v[k] = ReadFloat(p + off);
        off += 4;
        if (!std::isfinite(v[k]) || std::abs(v[k]) > 1e4) return false;
      }
    }
    if (item == 2) r->position = Eigen::Vector3d(v[0], v[1], v[2]);
    if (item == 4) {
      if (std::abs(v[0]) > 180.01 || std::abs(v[1]) > 90.01 || std::abs(v[2]) > 180.01)
        return false;
      r->euler_deg = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (item == 11) {
      const Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
      if (std::abs(q.norm() - 1.0) > 0.05) return false;
      r->quaternion = q.normalized();
    }
  }
  return true;
}

void Decoder::Feed(const uint8_t* data, size_t size, int64_t t_ns, std::vector<Record>* out) {
  buffer_.insert(buffer_.end(), data, data + size);
  for (size_t i = 0; i < size; ++i) {
    times_.push_back(t_ns - static_cast<int64_t>(size - 1 - i) * byte_time_ns_);
  }
  const size_t record_size = static_cast<size_t>(RecordSize(items_, format_));
  size_t pos = 0;
  while (pos < buffer_.size()) {
    const uint8_t c = buffer_[pos];
    if (c == '2' && pos + 1 < buffer_.size() &&
        ((buffer_[pos + 1] >= '1' && buffer_[pos + 1] <= '4') || buffer_[pos + 1] == ' ')) {
      // A reply or error line ("2 E...", "21l1000"): skip it whole when its CR LF is here.
      size_t end = pos + 1;
      while (end + 1 < buffer_.size() && end - pos < 96 &&
             !(buffer_[end] == '\r' && buffer_[end + 1] == '\n')) {
        ++end;
      }
      if (end + 1 < buffer_.size() && buffer_[end] == '\r' && buffer_[end + 1] == '\n') {
        const bool error = end - pos >= 3 && (buffer_[pos + 1] == ' ' || buffer_[pos + 2] == 'E');
        (error ? counters_.error_records : counters_.replies)++;
        pos = end + 2;
        continue;
      }
      if (end - pos < 96) break;  // wait for the rest of the line
      counters_.garbage_bytes++;
      ++pos;
      continue;
    }
    if (c != '0') {
      counters_.garbage_bytes++;
      ++pos;
      continue;
    }
    if (pos + record_size > buffer_.size()) break;  // wait for the rest of the record
    Record r;
    if (Parse(pos, &r)) {
      r.t_ns = times_[pos];
      counters_.records++;
      if (r.status != ' ') counters_.flagged++;
      out->push_back(std::move(r));
      pos += record_size;
    } else {
      counters_.garbage_bytes++;
      ++pos;
    }
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(pos));
  times_.erase(times_.begin(), times_.begin() + static_cast<long>(pos));
}

}  // namespace pbdvr::devices::fastrak

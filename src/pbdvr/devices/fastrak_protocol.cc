#include "pbdvr/devices/fastrak_protocol.h"

#include <algorithm>
#include <cctype>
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

bool PlausibleReply(const std::string& line);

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
  // Three hex digits (std::stoi would skip leading white space such as a CR).
  for (int i = 3; i < 6; ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(b[i]))) return {};
  }
  for (int i = 6; i < 53; ++i) {
    if (b[i] < 0x20 || b[i] > 0x7e) return {};
  }
  s.flags = std::stoi(b.substr(3, 3), nullptr, 16);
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
  discards_.Reset();
  skipped_cr_ = false;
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

namespace {

bool PlausibleReply(const std::string& line) {
  // The status record has a fixed shape; other replies are short printable text. A stray "2"
  // (or "21S") before a record, intact or damaged, must not pass: the line would swallow the
  // record. Records hold a header ("0", station, status) and decimal fields, replies neither.
  if (line[2] == 'S') return ParseStatus(line).has_value();
  for (size_t q = 1; q + 2 < line.size(); ++q) {
    const auto c = static_cast<unsigned char>(line[q]);
    if (c < 0x20 || c > 0x7e) return false;
    if (c == '0' && line[q + 1] >= '1' && line[q + 1] <= '4' &&
        (line[q + 2] == ' ' || std::isalpha(static_cast<unsigned char>(line[q + 2])))) {
      return false;
    }
    if (c == '.' && std::isdigit(static_cast<unsigned char>(line[q - 1])) &&
        std::isdigit(static_cast<unsigned char>(line[q + 1]))) {
      return false;
    }
  }
  return true;
}

}  // namespace

long Decoder::ReplyLength(size_t pos) const {
  constexpr size_t kLongestLine = 96;
  const size_t size = buffer_.size();
  const auto station_or_blank = [](uint8_t b) { return (b >= '1' && b <= '4') || b == ' '; };
  if (pos + 1 >= size) return -1;
  if (!station_or_blank(buffer_[pos + 1])) return 0;
  if (pos + 2 >= size) return -1;
  // Replies and error lines carry a command letter third ("21S", "21l", "2 E"); numeric
  // record fields never do, so a '2' inside a damaged record does not start a line.
  if (!std::isalpha(buffer_[pos + 2])) return 0;
  size_t end = pos + 3;
  while (end + 1 < size && end - pos < kLongestLine &&
         !(buffer_[end] == '\r' && buffer_[end + 1] == '\n')) {
    ++end;
  }
  if (end + 1 >= size) return end - pos < kLongestLine ? -1 : 0;
  if (buffer_[end] != '\r' || buffer_[end + 1] != '\n') return 0;
  const std::string line(buffer_.begin() + static_cast<long>(pos),
                         buffer_.begin() + static_cast<long>(end + 2));
  return PlausibleReply(line) ? static_cast<long>(line.size()) : 0;
}

void Decoder::Skip(size_t pos) {
  const uint8_t b = buffer_[pos];
  discards_.Discard(1);
  // A CR LF among skipped bytes ends a piece (a damaged record ends with its CR LF).
  if (b == '\n' && skipped_cr_) discards_.Cut(RecordSize(items_, format_));
  skipped_cr_ = b == '\r';
}

void Decoder::Feed(const uint8_t* data, size_t size, int64_t t_ns, std::vector<Record>* out) {
  buffer_.insert(buffer_.end(), data, data + size);
  for (size_t i = 0; i < size; ++i) {
    times_.push_back(
        std::max(t_ns - static_cast<int64_t>(size - 1 - i) * byte_time_ns_, floor_ns_));
  }
  const size_t record_size = static_cast<size_t>(RecordSize(items_, format_));
  const auto accept = [&] {
    discards_.Accept(static_cast<int64_t>(record_size));
    skipped_cr_ = false;
  };
  size_t pos = 0;
  while (pos < buffer_.size()) {
    const uint8_t c = buffer_[pos];
    if (c == '0') {
      if (pos + record_size > buffer_.size()) break;  // wait for the rest of the record
      Record r;
      if (Parse(pos, &r)) {
        r.t_ns = times_[pos];
        counters_.records++;
        if (r.status != ' ') counters_.flagged++;
        out->push_back(std::move(r));
        accept();
        pos += record_size;
        continue;
      }
    } else if (c == '2') {
      // A reply or error line ("2 E...", "21l1000"): taken whole when it is one.
      const long n = ReplyLength(pos);
      if (n < 0) break;  // wait for the rest of the line
      if (n > 0) {
        const bool error = buffer_[pos + 1] == ' ' || buffer_[pos + 2] == 'E';
        (error ? counters_.error_records : counters_.replies)++;
        accept();
        pos += static_cast<size_t>(n);
        continue;
      }
    }
    Skip(pos);
    ++pos;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(pos));
  times_.erase(times_.begin(), times_.begin() + static_cast<long>(pos));
  counters_.garbage_bytes = discards_.bytes();
  counters_.garbage_runs = discards_.runs();
  counters_.dropped_records = discards_.lost_records();
}

}  // namespace pbdvr::devices::fastrak

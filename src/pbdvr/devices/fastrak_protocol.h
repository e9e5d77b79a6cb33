#pragma once
// Polhemus FASTRAK serial protocol (docs/protocols.md): output-list records in
// ASCII (fixed 7-character fields, which may touch) and binary (little-endian float32), the
// status record, Euler conversion, and a decoder that resynchronises on the record header.

#include <climits>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/devices/discards.h"

namespace pbdvr::devices::fastrak {

enum class Format { kAscii, kBinary };
inline constexpr EnumName<Format> kFormatNames[] = {{Format::kAscii, "ascii"},
                                                    {Format::kBinary, "binary"}};
// The format's option name ("ascii", "binary"); empty for a value outside the enum.
inline std::string_view ToString(Format f) { return NameOf(f, kFormatNames); }

inline constexpr char kCtrlK = 0x0B;  // save configuration: drivers never send it
inline constexpr char kCtrlY = 0x19;  // reinitialise
inline constexpr int kFieldWidth = 7;
inline constexpr double kInch_m = 0.0254;

// Output-list items this code understands: 0 space, 1 CR LF, 2 x y z, 4 az el roll,
// 11 quaternion w x y z. Returns an error message for others (empty when all are supported).
std::string CheckItems(const std::vector<int>& items);
// Bytes of one record (3-byte header included).
int RecordSize(const std::vector<int>& items, Format format);

struct Record {
  int station = 1;                                     // 1..4
  char status = ' ';                                   // ' ' normally; a letter signals a problem
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // device units (in or cm)
  std::optional<Eigen::Vector3d> euler_deg;            // azimuth, elevation, roll
  std::optional<Eigen::Quaterniond> quaternion;        // w, x, y, z
  int64_t t_ns = 0;                                    // host monotonic time of the header byte
};

std::string EncodeRecord(const Record& record, const std::vector<int>& items, Format format);

// R = Rz(azimuth) * Ry(elevation) * Rx(roll), angles in degrees.
Eigen::Quaterniond EulerToQuaternion(const Eigen::Vector3d& az_el_roll_deg);
Eigen::Vector3d QuaternionToEuler(const Eigen::Quaterniond& q);  // degrees, az/roll in (-180, 180]

// Receiver orientation of a record (quaternion when present, else from the Euler angles).
Eigen::Quaterniond Orientation(const Record& record);

struct Status {
  int station = 1;
  int flags = 0;  // bit0 binary, bit1 centimetres, bit2 compensation, bit3 continuous
  std::string self_test = "000";
  std::string firmware;   // 6 characters
  std::string system_id;  // 32 characters
  bool binary() const { return flags & 1; }
  bool centimetres() const { return flags & 2; }
  bool continuous() const { return flags & 8; }
};
inline constexpr int kStatusSize = 55;
std::string EncodeStatus(const Status& status);
// Parses a 55-byte status record; nullopt when malformed.
std::optional<Status> ParseStatus(const std::string& bytes);

// Stream decoder for a known output list and format. It resynchronises on the record header:
// a byte that does not start a record (or a reply line) is dropped alone, so stray bytes never
// take the next record with them. A reply line ("2" + station or blank + a command letter, up
// to CR LF) is accepted only when no record header ("0", station, status) lies inside it: a
// stray '2' before a record is a stray byte, not the start of a line that would swallow it.
class Decoder {
 public:
  Decoder(std::vector<int> items, Format format) : items_(std::move(items)), format_(format) {}
  void Configure(std::vector<int> items, Format format);
  // Transmission time of one byte (see cyberglove::Decoder::set_byte_time_ns).
  void set_byte_time_ns(int64_t ns) { byte_time_ns_ = ns; }
  // Bytes fed from now on are dated no earlier than this (host monotonic ns): dating a read
  // backwards at the line rate must not put a byte before the moment it could have been sent
  // (the stream command, the previous read).
  void set_time_floor_ns(int64_t ns) { floor_ns_ = ns; }
  void Feed(const uint8_t* data, size_t size, int64_t t_ns, std::vector<Record>* out);
  void Reset();

  struct Counters {
    int64_t records = 0;
    int64_t garbage_bytes = 0;    // bytes skipped while hunting for a header
    int64_t garbage_runs = 0;     // stretches of skipped bytes between accepted records/lines
    int64_t dropped_records = 0;  // records lost on the line (discards.h: skipped pieces of
                                  // at least half a record)
    int64_t error_records = 0;    // "2 E..." lines
    int64_t replies = 0;          // other "2..." lines seen while streaming
    int64_t flagged = 0;          // records whose status character is not a space
  };
  const Counters& counters() const { return counters_; }

 private:
  // Parses a record at buffer_[pos]; false when the bytes there are not one.
  bool Parse(size_t pos, Record* record) const;
  // A reply line at buffer_[pos]: its length with the CR LF, 0 when the bytes there are not
  // one, -1 when more bytes are needed to decide.
  long ReplyLength(size_t pos) const;
  void Skip(size_t pos);  // drops buffer_[pos] as garbage
  std::vector<int> items_;
  Format format_;
  int64_t byte_time_ns_ = 86'806;  // 115200 baud
  int64_t floor_ns_ = INT64_MIN;
  std::vector<uint8_t> buffer_;
  std::vector<int64_t> times_;
  Discards discards_;
  bool skipped_cr_ = false;  // the last byte skipped was a CR
  Counters counters_;
};

}  // namespace pbdvr::devices::fastrak

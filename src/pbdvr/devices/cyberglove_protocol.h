#pragma once
// CyberGlove / CyberTouch serial protocol (docs/protocols.md): record layout,
// encoder (used by the emulator) and a resynchronising stream decoder (used by the driver),
// plus the raw-to-angle calibration and the distal coupling of 18-sensor gloves.

#include <climits>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pbdvr/devices/discards.h"

namespace pbdvr::devices::cyberglove {

inline constexpr uint32_t kMask18 = 0x7BBB3F;
inline constexpr uint32_t kMask22 = 0x7FFF7F;
inline constexpr int kNumAngles = 22;  // decoded angles are always in 22-sensor order
inline constexpr uint8_t kCtrlC = 0x03;
inline constexpr uint8_t kCtrlR = 0x12;

// Standard sensor mask of an 18- or 22-sensor glove (0 for any other count).
uint32_t StandardMask(int sensors);
// Number of bits set in a 24-bit sensor mask.
int MaskCount(uint32_t mask);

// What each record carries, as set by the N/M, D and U commands.
struct RecordFormat {
  int values = 22;         // sensor bytes per record (N)
  bool timestamp = false;  // D switch: flag byte + 4 timestamp bytes
  bool status = false;     // U switch: one status byte
  // Bytes between the header and the terminating 0x00 in a record without error pairs.
  int BodySize() const { return values + (timestamp ? 5 : 0) + (status ? 1 : 0); }
};

struct Record {
  char header = 'S';                    // 'S' streamed, 'G' polled
  std::vector<uint8_t> raw;             // sensor bytes (1..255), in mask bit order
  std::optional<uint32_t> device_time;  // glove clock, when the timestamp switch is on
  std::optional<uint8_t> status;        // status byte, when the status switch is on
  std::string errors;  // error codes inserted before the terminator ("s", "g", ...)
  int64_t t_ns = 0;    // host monotonic time of the header byte
};

// Bytes of one record exactly as the glove sends it (zero timestamp bytes XOR 1, flagged).
std::string EncodeRecord(const Record& record, const RecordFormat& format);

// Error codes of PROTOCOLS.md in words ("s" -> "sample rate cannot be sustained").
std::string DescribeError(char code);

// Stream decoder: feed bytes as they arrive (with the host time of their arrival); complete
// records come out. The 0x00 terminator delimits frames (sensor bytes are never 0); a frame is
// a record when a header byte sits exactly where the format says it must, optionally followed
// by `e` error pairs. Anything else is counted and dropped, so the decoder resynchronises on
// the next frame whatever garbage came before: stray bytes before a record stay in front of
// its header and are cut off, and a stray 0x00 ends at most the frame it falls in, so no stray
// byte can take the next record with it. Limit (no checksum in the protocol): a record that
// lost n bytes right behind n stray bytes of which the first is 'S' or 'G' has a record's
// shape and is taken as one (with the timestamp or status switch on, their fixed bits catch
// most of these).
class Decoder {
 public:
  explicit Decoder(RecordFormat format) : format_(format) {}
  void set_format(RecordFormat format) { format_ = format; }
  // Transmission time of one byte on the line (10 bits per byte): the bytes of one read are
  // dated backwards from the time of the read, so records read together get distinct times.
  void set_byte_time_ns(int64_t ns) { byte_time_ns_ = ns; }
  // Bytes fed from now on are dated no earlier than this (host monotonic ns; see
  // fastrak::Decoder::set_time_floor_ns).
  void set_time_floor_ns(int64_t ns) { floor_ns_ = ns; }
  const RecordFormat& format() const { return format_; }

  // Appends bytes received at t_ns and appends every completed record to `out`.
  void Feed(const uint8_t* data, size_t size, int64_t t_ns, std::vector<Record>* out);
  void Reset();

  struct Counters {
    int64_t records = 0;          // valid records decoded
    int64_t dropped_records = 0;  // records lost on the line (discards.h: discarded pieces of
                                  // at least half a record between terminators)
    int64_t garbage_bytes = 0;    // bytes outside any valid record
    int64_t garbage_runs = 0;     // stretches of such bytes between accepted frames
    int64_t acks = 0;             // command acknowledgements seen in the stream
    int64_t error_reports = 0;    // `e` codes seen (in records or alone)
    int64_t glove_unplugged = 0;  // records saying the glove is not connected (eg / zero byte)
    std::string last_errors;      // codes of the last error report
  };
  const Counters& counters() const { return counters_; }

 private:
  void OnFrame(size_t begin, size_t end, std::vector<Record>* out);
  RecordFormat format_;
  int64_t byte_time_ns_ = 86'806;  // 115200 baud
  int64_t floor_ns_ = INT64_MIN;
  Discards discards_;
  std::vector<uint8_t> buffer_;
  std::vector<int64_t> times_;  // arrival time of each buffered byte
  Counters counters_;
};

// Per-user calibration: angle = (raw - offset) * gain per sensor (gain in rad per raw unit,
// may be negative). Left-handed gloves mirror abductions and wrist yaw (sign flipped).
struct Calibration {
  std::vector<double> offset;  // one per glove sensor
  std::vector<double> gain;    // one per glove sensor, rad per raw unit
  bool right_handed = true;
  // A nominal calibration (offset 40, gain 0.01 rad per raw unit) for emulators and tests.
  static Calibration Default(int sensors);
  std::string Check(int sensors) const;
};

// Distal (DIP) angle estimated from the proximal (PIP) one for 18-sensor gloves:
// DIP = 0.32 PIP^2 + 0.17 PIP (rad), applied to |PIP| with PIP's sign.
double CoupledDistal(double pip_rad);

// Calibrated joint angles in 22-sensor order (PROTOCOLS.md "Sensor order"). For an 18-sensor
// glove the four distal joints are coupled to their proximal ones.
std::vector<double> RawToAngles(const std::vector<uint8_t>& raw, const Calibration& calibration);

// The inverse for emulators and tests: raw bytes (clamped to 1..255) that an ideal glove with
// `calibration` reports for these 22-order angles (the distal entries are ignored for 18).
std::vector<uint8_t> AnglesToRaw(const std::vector<double>& angles22,
                                 const Calibration& calibration);

// Index into the 22-order angle vector of glove sensor i (18: skips the distal joints).
int SensorToAngleIndex(int sensors, int sensor);

}  // namespace pbdvr::devices::cyberglove

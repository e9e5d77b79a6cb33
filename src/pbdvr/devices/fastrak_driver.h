#pragma once
// Polhemus FASTRAK driver: identifies the tracker (status record, active stations), sets
// centimetres, the output list and the format, and streams in continuous mode. It never sends
// W (factory defaults) or Ctrl-K (save): they would wipe the user's saved settings.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/options.h"
#include "pbdvr/devices/fastrak_protocol.h"
#include "pbdvr/devices/serial_port.h"

namespace pbdvr::devices {

// The orientation items of each record: quaternion (item 11) or Euler angles (item 4).
enum class TrackerAngles { kQuaternion, kEuler };
inline constexpr EnumName<TrackerAngles> kTrackerAnglesNames[] = {
    {TrackerAngles::kQuaternion, "quaternion"}, {TrackerAngles::kEuler, "euler"}};
// The option name ("quaternion", "euler"); empty for a value outside the enum.
inline std::string_view ToString(TrackerAngles a) { return NameOf(a, kTrackerAnglesNames); }

struct FastrakOptions {
  int stations = 1;  // receivers to read: stations 1..N must be active (1..4)
  fastrak::Format format = fastrak::Format::kAscii;  // record format
  TrackerAngles angles = TrackerAngles::kQuaternion;
  double reply_timeout_s = 1.0;  // how long to wait for each reply during identification
  SerialOptions serial;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
  std::vector<int> OutputList() const;  // 2,11,1 or 2,4,1
  fastrak::Format RecordFormat() const;
};

struct TrackerIdentity {
  fastrak::Status status;
  std::string active;  // "1100": station flags from the l query
};

// One receiver pose in SI units.
struct TrackerPose {
  int station = 1;
  int64_t t_ns = 0;  // host monotonic time of the record's first byte
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // transmitter_from_receiver
  char status = ' ';
};

// A record in centimetres (or inches) converted to metres and a unit quaternion.
TrackerPose ToPose(const fastrak::Record& record, bool centimetres);

class FastrakDriver {
 public:
  FastrakDriver(std::string port, FastrakOptions options);
  ~FastrakDriver();
  // Throws pbdvr::Error "tracker on PORT: WHY" when the tracker does not identify.
  void Open() {
    Identify();
    StartStreaming();
  }
  // Open() in two steps, so that a capture identifies every device before any streams.
  void Identify();
  void StartStreaming();
  void Close();
  bool is_open() const { return port_ != nullptr; }
  // Waits up to timeout_ms and appends decoded poses. Throws DeviceLost.
  void Read(int timeout_ms, std::vector<TrackerPose>* out);

  const TrackerIdentity& identity() const { return identity_; }
  const fastrak::Decoder::Counters& counters() const { return decoder_.counters(); }
  const std::string& port_path() const { return port_path_; }
  const FastrakOptions& options() const { return options_; }

 private:
  [[noreturn]] void Fail(std::string_view why) const;
  // Sends `command`, returns the first CR LF-terminated line starting with `prefix`.
  std::string Query(std::string_view command, std::string_view prefix, size_t size);

  std::string port_path_;
  FastrakOptions options_;
  std::unique_ptr<SerialPort> port_;
  TrackerIdentity identity_;
  fastrak::Decoder decoder_{{2, 11, 1}, fastrak::Format::kAscii};
  std::vector<fastrak::Record> records_;
  int64_t last_t_ns_ = 0;  // record times are kept strictly increasing
};

}  // namespace pbdvr::devices

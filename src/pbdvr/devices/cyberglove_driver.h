#pragma once
// CyberGlove / CyberTouch driver: identifies the glove, configures it and decodes its records.
// Not thread-safe: one reader thread owns a driver.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/enum_names.h"
#include "pbdvr/core/options.h"
#include "pbdvr/devices/cyberglove_protocol.h"
#include "pbdvr/devices/serial_port.h"

namespace pbdvr::devices {

// How the driver stops a streaming glove: the Ctrl-C byte 0x03, the text ^c, or each in turn.
enum class GloveStop { kAuto, kCtrlC, kCaret };
inline constexpr EnumName<GloveStop> kGloveStopNames[] = {
    {GloveStop::kAuto, "auto"}, {GloveStop::kCtrlC, "ctrl-c"}, {GloveStop::kCaret, "caret"}};
// The option name ("auto", "ctrl-c", "caret"), also GloveIdentity::stop_form; empty for a value
// outside the enum.
inline std::string_view ToString(GloveStop s) { return NameOf(s, kGloveStopNames); }

struct CyberGloveOptions {
  int sensors = 0;           // expected sensor count, 18 or 22 (0: accept what the glove reports)
  double rate_hz = 150.0;    // sample rate set with the T command (0: as fast as possible)
  bool stream = true;        // stream records with S (false: poll each one with G)
  bool timestamp = false;    // ask for the glove's own timestamp in each record (D switch)
  bool status_byte = false;  // ask for the status byte in each record (U switch)
  double reply_timeout_s = 0.5;       // how long to wait for each reply during identification
  GloveStop stop = GloveStop::kAuto;  // stop-streaming form
  SerialOptions serial;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct GloveIdentity {
  int sensors = 0;           // ?S
  bool right_handed = true;  // ?R
  int glove_status = 0;      // ?G: bit0 initialised, bit1 connected
  uint32_t mask = 0;         // ?K hardware mask (0 when the unit does not answer it)
  std::string version;       // ?V (empty when not answered)
  std::string stop_form;     // the stop form that worked: "ctrl-c" or "caret"
  int ack_bytes = 2;         // 2 (letter 0x00) or 3 (letter letter 0x00)
};

class CyberGloveDriver {
 public:
  CyberGloveDriver(std::string port, CyberGloveOptions options);
  ~CyberGloveDriver();

  // Opens the port, stops any streaming, identifies the glove (?S ?R ?G, then ?K ?V), sets the
  // sample period and switches and starts streaming. Throws pbdvr::Error
  // "glove on PORT: WHY" when the glove does not identify or refuses a setting.
  void Open() {
    Identify();
    StartStreaming();
  }
  // Open() in two steps, so that a capture identifies every device before any streams.
  void Identify();
  void StartStreaming();
  void Close();
  bool is_open() const { return port_ != nullptr; }

  // Waits up to timeout_ms for input and appends decoded records (host time of the header
  // byte in t_ns). In polling mode sends G whenever a sample is due. Throws DeviceLost.
  void Read(int timeout_ms, std::vector<cyberglove::Record>* out);

  // CyberTouch: one actuator (0 thumb .. 4 pinky, 5 palm) or all six, amplitude 0..255.
  void SetActuator(int actuator, int amplitude);
  void SetActuators(const std::array<uint8_t, 6>& amplitudes);
  // Ctrl-R: reboots the unit and waits for its answer (0x12 CR LF or the text ^R CR LF).
  void Reboot(double timeout_s = 4.0);

  const GloveIdentity& identity() const { return identity_; }
  const cyberglove::Decoder::Counters& counters() const { return decoder_.counters(); }
  const std::string& port_path() const { return port_path_; }
  const CyberGloveOptions& options() const { return options_; }

 private:
  std::string Fail(std::string_view why) const;
  // Sends `command` and returns the reply up to its 0x00 terminator, which must come at or
  // after `min_size` bytes from the start of `prefix`. Empty on timeout.
  std::string Transact(std::string_view command, std::string_view prefix, size_t min_size);
  void Setting(std::string_view command, char letter, std::string_view what);
  bool StopStreaming(GloveStop form);  // kCtrlC or kCaret

  std::string port_path_;
  CyberGloveOptions options_;
  std::unique_ptr<SerialPort> port_;
  GloveIdentity identity_;
  cyberglove::Decoder decoder_{cyberglove::RecordFormat{}};
  int64_t next_poll_ns_ = 0;
  int64_t last_t_ns_ = 0;  // record times are kept strictly increasing
  bool poll_outstanding_ = false;
};

}  // namespace pbdvr::devices

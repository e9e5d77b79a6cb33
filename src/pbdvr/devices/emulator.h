#pragma once
// Protocol-faithful device emulators on pseudo-terminals. Each emulator owns a PtyLink and a
// thread that answers commands and streams records at the device's real rate, with faults on
// demand (garbage between records, records that lose bytes, a device that stops answering, a
// device unplugged for good). Samples come from a caller-supplied source so that the emulators
// stay below the synthetic models and the session reader in the module order.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/random.h"
#include "pbdvr/devices/cyberglove_protocol.h"
#include "pbdvr/devices/fastrak_protocol.h"
#include "pbdvr/devices/pty_link.h"

namespace pbdvr::devices {

struct EmulatorFaults {
  double garbage_rate = 0.0;  // probability per record of a burst of 1..8 garbage bytes before it
  double drop_rate = 0.0;     // probability per record of losing some of its bytes
  uint64_t random_seed = 1;   // seeds the faults (and nothing else)
  // A stall: after this many records the device goes silent (neither answers nor streams, input
  // is discarded) for silence_for_s, then carries on; counted in records, not seconds, so that
  // a test knows which record is the last before the stall whatever the machine's load.
  int64_t silence_after_records = -1;  // -1: never
  double silence_for_s = 0.0;          // length of that silence (s)
  // A finite recording: streaming stops after this many records (0: no limit), so that a test
  // can compare everything that was sent with everything that was stored.
  int64_t record_limit = 0;
  bool log_records = false;  // keep every record sent (Emulator::sent()) for comparisons
  std::string Check() const;
};

struct EmulatorStats {
  int64_t records_sent = 0;
  int64_t records_damaged = 0;   // records sent with bytes lost (drop faults)
  int64_t records_silenced = 0;  // records due while silent (not sent)
  int64_t garbage_bursts = 0;
  int64_t commands = 0;
  std::string forbidden;  // forbidden commands received (FASTRAK: "W", "^K")
};

// One record as the emulator meant to send it (before faults), for stored-vs-sent checks.
struct SentRecord {
  int64_t index = 0;  // 0, 1, ... in sending order
  int station = 0;    // FASTRAK station (0 for the glove)
  Eigen::Isometry3d transmitter_from_receiver = Eigen::Isometry3d::Identity();  // FASTRAK, m
  std::vector<uint8_t> raw;  // glove sensor bytes
  bool damaged = false;      // went out with bytes lost (drop fault)
  bool garbage = false;      // a garbage burst went out just before it
};

class Emulator {
 public:
  explicit Emulator(std::string link_path, EmulatorFaults faults);
  virtual ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  void Start();
  void Stop();
  // A hung device: while silent it neither answers nor streams (input is discarded).
  void SetSilent(bool silent) { silent_ = silent; }
  // The device is gone for good: the pty closes, the driver sees a hang-up.
  void Unplug();
  const std::string& port() const { return link_.port(); }
  EmulatorStats stats() const;
  // Every record sent so far (with EmulatorFaults::log_records).
  std::vector<SentRecord> sent() const;

 protected:
  // Called with every input byte (under the emulator's mutex, on its thread).
  virtual void OnInput(uint8_t byte, int64_t now_ns) = 0;
  // Called at and after each due time; returns the next due time (INT64_MAX: nothing due).
  virtual int64_t OnTick(int64_t now_ns) = 0;
  // Sends bytes (as one record when `record` is set: faults apply). For a record, returns
  // whether it went out and logs `log` (index and fault flags filled in) when logging.
  bool Send(const std::string& bytes, bool record = false, SentRecord log = {});
  int64_t start_ns() const { return start_ns_; }
  EmulatorStats stats_;
  mutable std::mutex mutex_;

 private:
  void Loop();
  bool Silent(int64_t now_ns) const { return silent_ || now_ns < silence_until_ns_; }
  std::vector<SentRecord> sent_;
  int64_t silence_until_ns_ = 0;  // scheduled stall (emulator thread only)
  bool stall_done_ = false;
  PtyLink link_;
  EmulatorFaults faults_;
  Rng rng_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> silent_{false};
  std::atomic<bool> unplug_{false};
  int64_t start_ns_ = 0;
};

struct CyberGloveEmulatorOptions {
  int sensors = 22;  // 18 or 22
  bool right_handed = true;
  bool glove_connected = true;   // false: ?G answers 1 and records say "eg"
  bool ack_three_bytes = false;  // variant: acknowledge settings with letter letter 0x00
  bool caret_stop = false;       // variant: stop streaming on the text ^c, ignore Ctrl-C
  bool caret_reboot = false;     // variant: answer a reboot with the text ^R
  double reboot_delay_s = 2.5;   // time the unit takes to reboot
  int baud = 115200;             // limits "as fast as possible" streaming
  std::string version = "pbdvr CyberGlove emulator 1.0";
  std::string Check() const;
};

// Raw sensor bytes (1..255, `sensors` of them) of the glove at t_ns since emulator start.
using GloveSource = std::function<std::vector<uint8_t>(int64_t t_ns)>;
// A slowly moving hand (each sensor a slow sine) through the nominal calibration.
GloveSource DefaultGloveSource(int sensors);

class CyberGloveEmulator : public Emulator {
 public:
  CyberGloveEmulator(std::string link_path, CyberGloveEmulatorOptions options,
                     EmulatorFaults faults = {}, GloveSource source = {});
  ~CyberGloveEmulator() override;
  // Period currently set by T (s; 0 = as fast as possible), whether it streams, actuators.
  double period_s() const;
  bool streaming() const;
  std::vector<uint8_t> actuators() const;

 protected:
  void OnInput(uint8_t byte, int64_t now_ns) override;
  int64_t OnTick(int64_t now_ns) override;

 private:
  void Execute(const std::string& command, int64_t now_ns);
  void Ack(char letter);
  void SendRecord(char header, int64_t now_ns);
  size_t ArgBytes(const std::string& pending) const;  // 0: command complete; else bytes needed
  CyberGloveEmulatorOptions options_;
  GloveSource source_;
  std::string pending_;
  cyberglove::RecordFormat format_;
  double period_s_ = 0.01;  // power-up default: t 1152 1 = 100 Hz
  bool streaming_ = false;
  int64_t next_record_ns_ = 0;
  int64_t reboot_done_ns_ = 0;
  int64_t last_device_time_us_ = -1;  // the glove clock of the last record sent
  std::vector<uint8_t> actuators_ = std::vector<uint8_t>(6, 0);
};

struct FastrakEmulatorOptions {
  int stations = 1;        // receivers plugged in (1..4)
  double rate_hz = 120.0;  // measurement cycles per second, shared by the active stations
  std::string firmware = "3.0emu";
  std::string system_id = "POLHEMUS FASTRAK (pbdvr emulator)";
  std::string Check() const;
};

// transmitter_from_receiver (metres) of `station` at t_ns since emulator start.
using TrackerSource = std::function<Eigen::Isometry3d(int station, int64_t t_ns)>;
TrackerSource DefaultTrackerSource();

class FastrakEmulator : public Emulator {
 public:
  FastrakEmulator(std::string link_path, FastrakEmulatorOptions options, EmulatorFaults faults = {},
                  TrackerSource source = {});
  ~FastrakEmulator() override;
  bool continuous() const;
  bool centimetres() const;

 protected:
  void OnInput(uint8_t byte, int64_t now_ns) override;
  int64_t OnTick(int64_t now_ns) override;

 private:
  void ExecuteLine(const std::string& line);
  void SendRecord(int station, int64_t now_ns);
  std::vector<int> ActiveStations() const;
  FastrakEmulatorOptions options_;
  TrackerSource source_;
  std::string line_;
  bool in_line_ = false;
  bool centimetres_ = false;  // power-up: inches
  bool binary_ = false;
  bool continuous_ = false;
  bool suspended_ = false;
  std::vector<std::vector<int>> lists_ = std::vector<std::vector<int>>(4, {2, 4, 1});
  std::vector<bool> active_ = std::vector<bool>(4, false);
  size_t next_station_ = 0;
  int64_t next_record_ns_ = 0;
};

}  // namespace pbdvr::devices

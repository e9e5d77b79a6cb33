#include "pbdvr/devices/emulator.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/devices/serial_port.h"

namespace pbdvr::devices {

std::string EmulatorFaults::Check() const {
  if (!(garbage_rate >= 0 && garbage_rate <= 1)) return "garbage rate must be in [0, 1]";
  if (!(drop_rate >= 0 && drop_rate <= 1)) return "drop rate must be in [0, 1]";
  if (!(silence_for_s >= 0 && silence_for_s < 3600)) return "silence must be in [0, 3600) s";
  if (record_limit < 0) return "record limit must be >= 0 (0: no limit)";
  return {};
}

Emulator::Emulator(std::string link_path, EmulatorFaults faults)
    : link_(std::move(link_path)), faults_(faults), rng_(faults.random_seed) {
  if (const std::string problem = faults_.Check(); !problem.empty()) Fail("emulator: {}", problem);
}

Emulator::~Emulator() { Stop(); }

void Emulator::Start() {
  if (running_) return;
  running_ = true;
  start_ns_ = MonotonicNs();
  thread_ = std::thread([this] { Loop(); });
}

void Emulator::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void Emulator::Unplug() { unplug_ = true; }

EmulatorStats Emulator::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::vector<SentRecord> Emulator::sent() const {
  std::lock_guard lock(mutex_);
  return sent_;
}

bool Emulator::Send(const std::string& bytes, bool record, SentRecord log) {
  const int64_t now = MonotonicNs();
  if (record && !stall_done_ && faults_.silence_after_records >= 0 &&
      stats_.records_sent >= faults_.silence_after_records) {
    stall_done_ = true;
    silence_until_ns_ = now + static_cast<int64_t>(faults_.silence_for_s * 1e9);
  }
  if (record && faults_.record_limit > 0 && stats_.records_sent >= faults_.record_limit) {
    return false;
  }
  if (Silent(now) || link_.unplugged()) {
    if (record) stats_.records_silenced++;
    return false;
  }
  std::string out;
  if (record && faults_.garbage_rate > 0 && rng_.Bernoulli(faults_.garbage_rate)) {
    // Stray fragments like real units emit: "e1S", a lone terminator, random bytes.
    static const char kPieces[] = {'e', '1', 'S', 'G', '\0', '0', '2', '\r', '\n', '.', '-', 0x7f};
    const int64_t n = rng_.UniformInt(1, 8);
    for (int64_t i = 0; i < n; ++i) {
      out += rng_.Bernoulli(0.5) ? kPieces[rng_.UniformInt(0, sizeof kPieces - 1)]
                                 : static_cast<char>(rng_.UniformInt(1, 255));
    }
    stats_.garbage_bursts++;
    log.garbage = true;
  }
  std::string body = bytes;
  if (record && faults_.drop_rate > 0 && body.size() > 4 && rng_.Bernoulli(faults_.drop_rate)) {
    const int64_t lose = rng_.UniformInt(1, 3);
    for (int64_t i = 0; i < lose && body.size() > 2; ++i) {
      body.erase(static_cast<size_t>(rng_.UniformInt(1, static_cast<int64_t>(body.size()) - 2)), 1);
    }
    stats_.records_damaged++;
    log.damaged = true;
  }
  out += body;
  if (record) {
    log.index = stats_.records_sent++;
    if (faults_.log_records) sent_.push_back(std::move(log));
  }
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::write(link_.master_fd(), out.data() + done, out.size() - done);
    if (n <= 0) break;  // nobody reading and the buffer is full: bytes are lost, as on a line
    done += static_cast<size_t>(n);
  }
  return true;
}

void Emulator::Loop() {
  int64_t next_due = MonotonicNs();
  uint8_t buf[512];
  while (running_) {
    if (unplug_ && !link_.unplugged()) {
      std::lock_guard lock(mutex_);
      link_.Unplug();
    }
    if (link_.unplugged()) {
      ::usleep(10'000);
      continue;
    }
    int64_t now = MonotonicNs();
    if (now >= next_due) {
      std::lock_guard lock(mutex_);
      next_due = OnTick(now);
    }
    now = MonotonicNs();
    const int64_t wait_ns = std::clamp<int64_t>(next_due - now, 0, 20'000'000);
    pollfd p{link_.master_fd(), POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>((wait_ns + 999'999) / 1'000'000));
    if (r > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(link_.master_fd(), buf, sizeof buf);
      if (n > 0 && !Silent(MonotonicNs())) {
        std::lock_guard lock(mutex_);
        const int64_t t = MonotonicNs();
        for (ssize_t i = 0; i < n; ++i) OnInput(buf[i], t);
        next_due = std::min(next_due, MonotonicNs());
      }
    } else if (r > 0) {
      ::usleep(5'000);  // hang-up without a reader: wait for one
    }
  }
}

// ---------------------------------------------------------------- CyberGlove

std::string CyberGloveEmulatorOptions::Check() const {
  if (sensors != 18 && sensors != 22)
    return fmt::format("sensors must be 18 or 22, not {}", sensors);
  if (!(reboot_delay_s >= 0 && reboot_delay_s < 60)) return "reboot delay must be in [0, 60) s";
  if (baud < 1200) return "baud must be at least 1200";
  return {};
}

GloveSource DefaultGloveSource(int sensors) {
  const cyberglove::Calibration calib = cyberglove::Calibration::Default(sensors);
  return [calib](int64_t t_ns) {
    const double t = static_cast<double>(t_ns) * 1e-9;
    std::vector<double> angles(cyberglove::kNumAngles);
    for (int i = 0; i < cyberglove::kNumAngles; ++i) {
      angles[i] = 0.6 + 0.4 * std::sin(2 * 3.141592653589793 * 0.3 * t + i);
    }
    return cyberglove::AnglesToRaw(angles, calib);
  };
}

CyberGloveEmulator::CyberGloveEmulator(std::string link_path, CyberGloveEmulatorOptions options,
                                       EmulatorFaults faults, GloveSource source)
    : Emulator(std::move(link_path), faults),
      options_(std::move(options)),
      source_(std::move(source)) {
  if (const std::string problem = options_.Check(); !problem.empty()) Fail("emulator: {}", problem);
  if (!source_) source_ = DefaultGloveSource(options_.sensors);
  format_.values = options_.sensors;
}

CyberGloveEmulator::~CyberGloveEmulator() { Stop(); }

double CyberGloveEmulator::period_s() const {
  std::lock_guard lock(mutex_);
  return period_s_;
}

bool CyberGloveEmulator::streaming() const {
  std::lock_guard lock(mutex_);
  return streaming_;
}

std::vector<uint8_t> CyberGloveEmulator::actuators() const {
  std::lock_guard lock(mutex_);
  return actuators_;
}

size_t CyberGloveEmulator::ArgBytes(const std::string& p) const {
  const auto c = static_cast<unsigned char>(p[0]);
  size_t need = 1;
  if (c == '?' || c == '^') need = 2;
  if (std::islower(c)) return p.back() == '\r' ? 0 : 1;
  switch (c) {
    case 'B':
    case 'N':
    case 'D':
    case 'F':
    case 'L':
    case 'U':
    case 'Q':
    case 'Y':
      need = 2;
      break;
    case 'M':
    case 'P':
      need = 4;
      break;
    case 'T':
      need = 5;
      break;
    case 'A':
      if (p.size() < 2) return 1;
      need = static_cast<unsigned char>(p[1]) == 255 ? 8 : 2 + 2 * static_cast<unsigned char>(p[1]);
      break;
    default:
      break;
  }
  return p.size() >= need ? 0 : need - p.size();
}

void CyberGloveEmulator::OnInput(uint8_t byte, int64_t now_ns) {
  if (reboot_done_ns_ != 0) return;  // rebooting: deaf
  if (pending_.empty() && (byte == '\r' || byte == '\n' || byte == ' ')) return;
  pending_ += static_cast<char>(byte);
  if (ArgBytes(pending_) == 0) {
    const std::string command = std::move(pending_);
    pending_.clear();
    stats_.commands++;
    Execute(command, now_ns);
  }
}

void CyberGloveEmulator::Ack(char letter) {
  std::string a(1, letter);
  if (options_.ack_three_bytes) a += letter;
  a += '\0';
  Send(a);
}

void CyberGloveEmulator::SendRecord(char header, int64_t now_ns) {
  if (!options_.glove_connected) {
    Send(std::string(1, header) + "eg" + std::string(1, '\0'), true);
    return;
  }
  cyberglove::Record r;
  r.header = header;
  r.raw = source_(now_ns - start_ns());
  for (auto& b : r.raw) b = std::max<uint8_t>(b, 1);
  r.raw.resize(static_cast<size_t>(format_.values), 1);
  // The glove clock in microseconds, strictly increasing: a glove takes each sample at its own
  // instant, even when two polls reach the emulator in one read (a driver's retry on a loaded
  // machine) and are answered at the same now_ns.
  last_device_time_us_ = std::max((now_ns - start_ns()) / 1000, last_device_time_us_ + 1);
  r.device_time = static_cast<uint32_t>(last_device_time_us_);
  r.status = 0x81;
  SentRecord log;
  log.raw = r.raw;
  Send(cyberglove::EncodeRecord(r, format_), true, std::move(log));
}

void CyberGloveEmulator::Execute(const std::string& c, int64_t now_ns) {
  const char letter = c[0];
  const auto arg = [&](size_t i) { return static_cast<unsigned char>(c[i]); };
  if (letter == cyberglove::kCtrlC) {
    if (!options_.caret_stop) streaming_ = false;
    return;  // the caret variant ignores the byte
  }
  if (letter == '^') {
    if ((c[1] == 'c' || c[1] == 'C') && options_.caret_stop) {
      streaming_ = false;
    } else {
      Send(std::string("e?") + '\0');
    }
    return;
  }
  if (letter == cyberglove::kCtrlR) {
    streaming_ = false;
    reboot_done_ns_ = now_ns + static_cast<int64_t>(options_.reboot_delay_s * 1e9);
    return;
  }
  if (letter == '?') {
    std::string reply = c;
    switch (c[1]) {
      case 'S':
        reply += static_cast<char>(options_.sensors);
        break;
      case 'R':
        reply += static_cast<char>(options_.right_handed ? 1 : 0);
        break;
      case 'G':
        reply += static_cast<char>(options_.glove_connected ? 3 : 1);
        break;
      case 'N':
        reply += static_cast<char>(format_.values);
        break;
      case 'K': {
        const uint32_t m = cyberglove::StandardMask(options_.sensors);
        reply += static_cast<char>(m >> 16);
        reply += static_cast<char>(m >> 8);
        reply += static_cast<char>(m);
        break;
      }
      case 'V':
        reply += options_.version;
        break;
      case 'i':
        reply += "CyberTouch emulator, 6 actuators";
        break;
      default:
        reply += "e?";
        break;
    }
    Send(reply + '\0');
    return;
  }
  // ASCII form: lowercase letter, decimal arguments, CR.
  std::vector<long> args;
  const bool ascii = std::islower(static_cast<unsigned char>(letter));
  if (ascii) {
    const std::string text = c.substr(1, c.size() - 2);
    size_t pos = 0;
    while (pos < text.size()) {
      while (pos < text.size() && text[pos] == ' ') ++pos;
      if (pos >= text.size()) break;
      size_t used = 0;
      try {
        args.push_back(std::stol(text.substr(pos), &used));
      } catch (const std::exception&) {
        Send(std::string(1, letter) + "en" + '\0');
        return;
      }
      pos += used;
    }
  } else {
    for (size_t i = 1; i < c.size(); ++i) args.push_back(arg(i));
  }
  const char upper = static_cast<char>(std::toupper(static_cast<unsigned char>(letter)));
  switch (upper) {
    case 'S':
      streaming_ = true;
      next_record_ns_ = now_ns;
      return;  // records follow, no acknowledgement
    case 'G':
      SendRecord('G', now_ns);
      return;
    case 'T': {
      long w1 = 0, w2 = 0;
      if (ascii && args.size() == 2) {
        w1 = args[0];
        w2 = args[1];
      } else if (!ascii && args.size() == 4) {
        w1 = args[0] << 8 | args[1];
        w2 = args[2] << 8 | args[3];
      } else {
        Send(std::string(1, letter) + "en" + '\0');
        return;
      }
      const double min_period = static_cast<double>(format_.BodySize() + 2) * 10.0 / options_.baud;
      const double period = static_cast<double>(w1) * static_cast<double>(w2) / 115200.0;
      if (w2 != 0 && period < min_period) {
        Send(std::string(1, letter) + "es" + '\0');
        return;
      }
      period_s_ = w2 == 0 ? 0.0 : period;
      break;
    }
    case 'D':
      if (!args.empty()) format_.timestamp = args[0] != 0;
      break;
    case 'U':
      if (!args.empty()) format_.status = args[0] != 0;
      break;
    case 'N':
      if (args.empty() || args[0] < 1 || args[0] > options_.sensors) {
        Send(std::string(1, letter) + "en" + '\0');
        return;
      }
      format_.values = static_cast<int>(args[0]);
      break;
    case 'A':
      if (!args.empty() && args[0] == 255 && args.size() >= 7) {
        for (int i = 0; i < 6; ++i) actuators_[i] = static_cast<uint8_t>(args[1 + i]);
      } else {
        for (size_t i = 1; i + 1 < args.size(); i += 2) {
          if (args[i] >= 0 && args[i] < 6) actuators_[args[i]] = static_cast<uint8_t>(args[i + 1]);
        }
      }
      break;
    case 'B':
    case 'M':
    case 'P':
    case 'C':
    case 'F':
    case 'L':
    case 'Q':
    case 'Y':
      break;
    default:
      Send(std::string("e?") + '\0');
      return;
  }
  Ack(letter);
}

int64_t CyberGloveEmulator::OnTick(int64_t now_ns) {
  if (reboot_done_ns_ != 0) {
    if (now_ns < reboot_done_ns_) return reboot_done_ns_;
    reboot_done_ns_ = 0;
    period_s_ = 0.01;
    format_ = cyberglove::RecordFormat{options_.sensors, false, false};
    Send(options_.caret_reboot ? std::string("^R\r\n") + '\0' : std::string("\x12\r\n") + '\0');
  }
  if (!streaming_) return now_ns + 20'000'000;
  const double period = period_s_ > 0
                            ? period_s_
                            : static_cast<double>(format_.BodySize() + 2) * 10.0 / options_.baud;
  const auto period_ns = static_cast<int64_t>(period * 1e9);
  while (next_record_ns_ <= now_ns) {
    SendRecord('S', now_ns);
    next_record_ns_ += period_ns;
    // Far behind (the host stalled us): keep the rate, do not burst to catch up.
    if (now_ns - next_record_ns_ > 5 * period_ns) next_record_ns_ = now_ns + period_ns;
  }
  return next_record_ns_;
}

// ---------------------------------------------------------------- FASTRAK

std::string FastrakEmulatorOptions::Check() const {
  if (stations < 1 || stations > 4) return fmt::format("stations must be 1..4, not {}", stations);
  if (!(rate_hz > 0 && rate_hz <= 1000)) return "rate must be in (0, 1000] Hz";
  return {};
}

TrackerSource DefaultTrackerSource() {
  return [](int station, int64_t t_ns) {
    const double t = static_cast<double>(t_ns) * 1e-9;
    const double w = 2 * 3.141592653589793 * 0.5;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.30 + 0.10 * std::cos(w * t),
                                         0.10 * std::sin(w * t) + 0.05 * (station - 1),
                                         0.15 + 0.02 * std::sin(2 * w * t));
    pose.linear() = (Eigen::AngleAxisd(0.5 * std::sin(w * t), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(0.2 * std::cos(w * t), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    return pose;
  };
}

FastrakEmulator::FastrakEmulator(std::string link_path, FastrakEmulatorOptions options,
                                 EmulatorFaults faults, TrackerSource source)
    : Emulator(std::move(link_path), faults),
      options_(std::move(options)),
      source_(std::move(source)) {
  if (const std::string problem = options_.Check(); !problem.empty()) Fail("emulator: {}", problem);
  if (!source_) source_ = DefaultTrackerSource();
  for (int i = 0; i < options_.stations; ++i) active_[i] = true;
}

FastrakEmulator::~FastrakEmulator() { Stop(); }

bool FastrakEmulator::continuous() const {
  std::lock_guard lock(mutex_);
  return continuous_;
}

bool FastrakEmulator::centimetres() const {
  std::lock_guard lock(mutex_);
  return centimetres_;
}

std::vector<int> FastrakEmulator::ActiveStations() const {
  std::vector<int> out;
  for (int i = 0; i < 4; ++i) {
    if (active_[i]) out.push_back(i + 1);
  }
  return out;
}

void FastrakEmulator::SendRecord(int station, int64_t now_ns) {
  const Eigen::Isometry3d pose = source_(station, now_ns - start_ns());
  fastrak::Record r;
  r.station = station;
  r.position = pose.translation() * (centimetres_ ? 100.0 : 1.0 / fastrak::kInch_m);
  const Eigen::Quaterniond q(pose.linear());
  r.quaternion = q.w() < 0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  r.euler_deg = fastrak::QuaternionToEuler(q);
  SentRecord log;
  log.station = station;
  log.transmitter_from_receiver = pose;
  Send(fastrak::EncodeRecord(r, lists_[station - 1],
                             binary_ ? fastrak::Format::kBinary : fastrak::Format::kAscii),
       true, std::move(log));
}

void FastrakEmulator::OnInput(uint8_t byte, int64_t now_ns) {
  if (in_line_) {
    if (byte == '\r') {
      in_line_ = false;
      stats_.commands++;
      ExecuteLine(line_);
      line_.clear();
    } else if (line_.size() < 128) {
      line_ += static_cast<char>(byte);
    }
    return;
  }
  switch (byte) {
    case 'P':
      for (int st : ActiveStations()) SendRecord(st, now_ns);
      break;
    case 'C':
      continuous_ = true;
      next_record_ns_ = now_ns;
      break;
    case 'c':
      continuous_ = false;
      break;
    case 'F':
      binary_ = false;
      break;
    case 'f':
      binary_ = true;
      break;
    case 'U':
      centimetres_ = false;
      break;
    case 'u':
      centimetres_ = true;
      break;
    case 'S': {
      fastrak::Status s;
      const auto active = ActiveStations();
      s.station = active.empty() ? 1 : active.front();
      s.flags = (binary_ ? 1 : 0) | (centimetres_ ? 2 : 0) | (continuous_ ? 8 : 0);
      s.firmware = options_.firmware;
      s.system_id = options_.system_id;
      Send(fastrak::EncodeStatus(s));
      break;
    }
    case 'W':
      stats_.forbidden += "W";
      lists_.assign(4, {2, 4, 1});
      centimetres_ = binary_ = false;
      break;
    case fastrak::kCtrlK:
      stats_.forbidden += "^K";
      break;
    case fastrak::kCtrlY:
      continuous_ = binary_ = centimetres_ = false;
      lists_.assign(4, {2, 4, 1});
      break;
    case 0x13:
      suspended_ = true;
      break;
    case 0x11:
      suspended_ = false;
      break;
    case 'O':
    case 'l':
    case 'H':
    case 'R':
    case 'b':
    case 'x':
    case 'v':
    case 'o':
    case 'e':
      in_line_ = true;
      line_ = std::string(1, static_cast<char>(byte));
      return;
    default:
      return;
  }
  stats_.commands++;
}

void FastrakEmulator::ExecuteLine(const std::string& line) {
  std::vector<std::string> parts;
  size_t start = 1;
  while (start <= line.size()) {
    const size_t comma = line.find(',', start);
    parts.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  int station = 0;
  try {
    station = parts.empty() || parts[0].empty() ? 1 : std::stoi(parts[0]);
  } catch (const std::exception&) {
    station = 0;
  }
  if (station < 1 || station > 4) {
    Send("2 E bad station\r\n");
    return;
  }
  if (line[0] == 'O') {
    if (parts.size() == 1) {
      std::string reply = fmt::format("2{}O", station);
      for (int item : lists_[station - 1]) reply += fmt::format("{:3d},", item);
      Send(reply + "\r\n");
      return;
    }
    std::vector<int> items;
    try {
      for (size_t i = 1; i < parts.size(); ++i) items.push_back(std::stoi(parts[i]));
    } catch (const std::exception&) {
      Send("2 E bad output list\r\n");
      return;
    }
    if (!fastrak::CheckItems(items).empty()) {
      Send("2 E bad output list\r\n");
      return;
    }
    lists_[station - 1] = items;
    return;
  }
  if (line[0] == 'l') {
    if (parts.size() == 1) {
      std::string flags;
      for (int i = 0; i < 4; ++i) flags += active_[i] ? '1' : '0';
      Send(fmt::format("2{}l{}\r\n", station, flags));
    } else if (station <= options_.stations) {
      active_[station - 1] = parts[1] == "1";
    }
  }
  // H, R, b, x, v, o: accepted (hemisphere, alignment, boresight, filters, baud).
}

int64_t FastrakEmulator::OnTick(int64_t now_ns) {
  if (!continuous_ || suspended_) return now_ns + 20'000'000;
  const auto active = ActiveStations();
  if (active.empty()) return now_ns + 20'000'000;
  const auto period_ns = static_cast<int64_t>(1e9 / options_.rate_hz);
  while (next_record_ns_ <= now_ns) {
    SendRecord(active[next_station_ % active.size()], now_ns);
    next_station_ = (next_station_ + 1) % active.size();
    next_record_ns_ += period_ns;
    if (now_ns - next_record_ns_ > 5 * period_ns) next_record_ns_ = now_ns + period_ns;
  }
  return next_record_ns_;
}

}  // namespace pbdvr::devices

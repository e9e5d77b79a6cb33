#include "pbdvr/devices/cyberglove_driver.h"

#include <chrono>
#include <cmath>
#include <thread>

#include <fmt/format.h>

namespace pbdvr::devices {
namespace cg = cyberglove;

std::string CyberGloveOptions::Check() const {
  if (sensors != 0 && sensors != 18 && sensors != 22) {
    return fmt::format("glove sensors must be 18 or 22 (or 0 to accept the glove's), not {}",
                       sensors);
  }
  if (!std::isfinite(rate_hz) || (rate_hz != 0 && (rate_hz < 2 || rate_hz > 1000))) {
    return fmt::format("glove rate_hz must be 0 (as fast as possible) or in 2..1000, not {}",
                       rate_hz);
  }
  if (!stream && rate_hz == 0) return "glove polling needs a rate_hz > 0";
  if (!(reply_timeout_s > 0 && reply_timeout_s <= 30))
    return "glove reply_timeout_s must be in (0, 30]";
  if (ToString(stop).empty()) {
    return fmt::format("glove stop must be auto, ctrl-c or caret, not {}", static_cast<int>(stop));
  }
  return serial.Check();
}

void CyberGloveOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "sensors", &sensors, "expected sensor count 18 or 22 (0: what the glove reports)");
  r.Add(section, "rate_hz", &rate_hz,
        "glove sample rate in Hz set with T (0: as fast as possible)");
  r.Add(section, "stream", &stream, "stream records with S (false: poll each with G)");
  r.Add(section, "timestamp", &timestamp, "ask for the glove timestamp in each record (D)");
  r.Add(section, "status_byte", &status_byte, "ask for the status byte in each record (U)");
  r.Add(section, "reply_timeout_s", &reply_timeout_s, "wait for each identification reply, s");
  r.AddEnum(section, "stop", &stop, kGloveStopNames,
            "stop-streaming form: Ctrl-C byte, the text ^c, or try both");
  serial.Describe(r, section);
}

CyberGloveDriver::CyberGloveDriver(std::string port, CyberGloveOptions options)
    : port_path_(std::move(port)), options_(std::move(options)) {}

CyberGloveDriver::~CyberGloveDriver() { Close(); }

std::string CyberGloveDriver::Fail(std::string_view why) const {
  throw Error(fmt::format("glove on {}: {}", port_path_, why));
}

std::string CyberGloveDriver::Transact(std::string_view command, std::string_view prefix,
                                       size_t min_size) {
  const auto reply = port_->Ask(
      command, options_.reply_timeout_s, [&](std::string& buf) -> std::optional<std::string> {
        const size_t start = buf.find(prefix);
        if (start == std::string::npos) return std::nullopt;
        for (size_t z = start + prefix.size(); z < buf.size(); ++z) {
          if (buf[z] != '\0') continue;
          std::string r = buf.substr(start, z - start);
          // An error code right after the prefix ("?Xe?") ends the reply early.
          if (r.size() >= prefix.size() + 2 && r[prefix.size()] == 'e' && z - start < min_size) {
            return r;
          }
          if (z - start >= min_size) return r;
        }
        return std::nullopt;
      });
  return reply.value_or("");
}

void CyberGloveDriver::Setting(std::string_view command, char letter, std::string_view what) {
  const char upper = static_cast<char>(std::toupper(static_cast<unsigned char>(letter)));
  const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(letter)));
  const auto ack = port_->Ask(
      command, options_.reply_timeout_s, [&](std::string& buf) -> std::optional<std::string> {
        const size_t z = buf.find('\0');
        if (z == std::string::npos) return std::nullopt;
        std::string reply = buf.substr(0, z);
        buf.erase(0, z + 1);
        const size_t e = reply.find('e');
        if (e != std::string::npos && e + 1 < reply.size() &&
            (e == 0 || reply[0] == upper || reply[0] == lower)) {
          Fail(fmt::format("refused {}: {}", what, cg::DescribeError(reply[e + 1])));
        }
        if (!reply.empty() && (reply[0] == upper || reply[0] == lower)) return reply;
        return std::nullopt;  // something else (a stray fragment): keep looking
      });
  if (ack) {
    identity_.ack_bytes = ack->size() >= 2 ? 3 : 2;
    return;
  }
  Fail(fmt::format("no acknowledgement of {} within {} s", what, options_.reply_timeout_s));
}

bool CyberGloveDriver::StopStreaming(GloveStop form) {
  port_->Write(form == GloveStop::kCaret ? std::string_view("^c") : std::string_view("\x03", 1));
  // Quiet line within 0.3 s: the glove is not streaming (any more).
  const size_t discarded = port_->Drain(60, 300);
  if (discarded == 0) return true;
  return port_->Drain(60, 200) == 0;
}

void CyberGloveDriver::Identify() {
  Close();
  if (const std::string problem = options_.Check(); !problem.empty()) Fail(problem);
  port_ = std::make_unique<SerialPort>(port_path_, options_.serial);
  identity_ = GloveIdentity{};
  decoder_.Reset();
  poll_outstanding_ = false;

  // A glove left streaming by a previous run floods the line: stop it first.
  bool stopped = false;
  if (options_.stop == GloveStop::kAuto) {
    for (const GloveStop form : {GloveStop::kCtrlC, GloveStop::kCaret}) {
      if (StopStreaming(form)) {
        identity_.stop_form = ToString(form);
        stopped = true;
        break;
      }
    }
  } else {
    stopped = StopStreaming(options_.stop);
    identity_.stop_form = ToString(options_.stop);
  }
  if (!stopped) {
    Fail("keeps streaming after the stop command (tried " + std::string(ToString(options_.stop)) +
         ")");
  }

  const std::string s = Transact("?S", "?S", 3);
  if (s.empty()) {
    Fail(
        fmt::format("no answer to ?S (number of sensors) within {} s: is a CyberGlove "
                    "interface connected and powered at this port and baud rate?",
                    options_.reply_timeout_s));
  }
  if (s.size() < 3 || s[2] == 'e') Fail("?S (number of sensors) answered with an error");
  identity_.sensors = static_cast<unsigned char>(s[2]);
  if (identity_.sensors != 18 && identity_.sensors != 22) {
    Fail(fmt::format("reports {} sensors; only 18- and 22-sensor gloves are supported",
                     identity_.sensors));
  }
  if (options_.sensors != 0 && options_.sensors != identity_.sensors) {
    Fail(fmt::format("reports {} sensors, but {} were expected (--glove-sensors)",
                     identity_.sensors, options_.sensors));
  }
  const std::string r = Transact("?R", "?R", 3);
  if (r.size() < 3 || r[2] == 'e') Fail("no valid answer to ?R (right-handed)");
  identity_.right_handed = r[2] != 0;
  const std::string g = Transact("?G", "?G", 3);
  if (g.size() < 3 || g[2] == 'e') Fail("no valid answer to ?G (glove status)");
  identity_.glove_status = static_cast<unsigned char>(g[2]);
  if ((identity_.glove_status & 3) != 3) {
    Fail(fmt::format("glove status {}: {}", identity_.glove_status,
                     (identity_.glove_status & 2) == 0
                         ? "the glove is not connected to its interface unit"
                         : "the interface unit is not initialised"));
  }
  const std::string k = Transact("?K", "?K", 5);
  if (k.size() >= 5 && k[2] != 'e') {
    identity_.mask = (static_cast<uint32_t>(static_cast<unsigned char>(k[2])) << 16) |
                     (static_cast<uint32_t>(static_cast<unsigned char>(k[3])) << 8) |
                     static_cast<unsigned char>(k[4]);
  }
  const std::string v = Transact("?V", "?V", 2);
  if (v.size() > 2 && v[2] != 'e') identity_.version = v.substr(2);

  // Sample period: w1 * w2 / 115200 s (ASCII form, unambiguous about byte order).
  const std::string period =
      options_.rate_hz == 0
          ? std::string("t 1152 0\r")
          : fmt::format("t {} 1\r", static_cast<int>(std::lround(115200.0 / options_.rate_hz)));
  Setting(period, 't', "the sample period");
  Setting(std::string("D") + static_cast<char>(options_.timestamp ? 1 : 0), 'D',
          "the timestamp switch");
  Setting(std::string("U") + static_cast<char>(options_.status_byte ? 1 : 0), 'U',
          "the status-byte switch");
  decoder_.set_format(
      cg::RecordFormat{identity_.sensors, options_.timestamp, options_.status_byte});
  decoder_.set_byte_time_ns(10'000'000'000LL / options_.serial.baud);
}

void CyberGloveDriver::StartStreaming() {
  if (!port_) Fail("port is not open");
  // Nothing streams before this moment: no record may be dated before it (t >= 0 in a capture
  // that starts its clock before starting the devices).
  decoder_.set_time_floor_ns(MonotonicNs());
  if (options_.stream) {
    port_->Write("S");
  } else {
    next_poll_ns_ = MonotonicNs();
  }
}

void CyberGloveDriver::Close() {
  if (!port_) return;
  if (options_.stream) {
    try {
      port_->Write(identity_.stop_form == "caret" ? std::string_view("^c")
                                                  : std::string_view("\x03", 1));
    } catch (const Error&) {
      // The port is gone already: nothing to stop.
    }
  }
  port_.reset();
}

void CyberGloveDriver::Read(int timeout_ms, std::vector<cg::Record>* out) {
  if (!port_) throw DeviceLost(fmt::format("glove on {}: port is not open", port_path_));
  int wait_ms = timeout_ms;
  if (!options_.stream) {
    const int64_t now = MonotonicNs();
    if (now >= next_poll_ns_) {
      port_->Write("G");
      next_poll_ns_ += static_cast<int64_t>(1e9 / options_.rate_hz);
      if (next_poll_ns_ < now) next_poll_ns_ = now + static_cast<int64_t>(1e9 / options_.rate_hz);
    }
    wait_ms = std::min<int>(timeout_ms, static_cast<int>((next_poll_ns_ - now) / 1'000'000) + 1);
    wait_ms = std::max(wait_ms, 0);
  }
  uint8_t chunk[1024];
  const size_t n = port_->Read(chunk, sizeof chunk, wait_ms);
  if (n == 0) return;
  const size_t first = out->size();
  const int64_t now = MonotonicNs();
  decoder_.Feed(chunk, n, now, out);
  // The next read's bytes arrived after this one returned.
  decoder_.set_time_floor_ns(now);
  for (size_t i = first; i < out->size(); ++i) {
    auto& r = (*out)[i];
    if (r.t_ns <= last_t_ns_) r.t_ns = last_t_ns_ + 1;
    last_t_ns_ = r.t_ns;
  }
}

void CyberGloveDriver::SetActuator(int actuator, int amplitude) {
  if (actuator < 0 || actuator > 5) Fail(fmt::format("no actuator {} (0..5)", actuator));
  std::string cmd = "A";
  cmd += static_cast<char>(1);
  cmd += static_cast<char>(actuator);
  cmd += static_cast<char>(std::clamp(amplitude, 0, 255));
  port_->Write(cmd);  // acknowledged by "A" 0x00, which the decoder counts as an ack
}

void CyberGloveDriver::SetActuators(const std::array<uint8_t, 6>& amplitudes) {
  std::string cmd = "A";
  cmd += static_cast<char>(255);
  for (uint8_t a : amplitudes) cmd += static_cast<char>(a);
  port_->Write(cmd);
}

void CyberGloveDriver::Reboot(double timeout_s) {
  if (!port_) Fail("port is not open");
  const auto answer = port_->Ask(std::string(1, static_cast<char>(cg::kCtrlR)), timeout_s,
                                 [](std::string& buf) -> std::optional<std::string> {
                                   const bool crlf = buf.find("\x12\r\n", 0) != std::string::npos ||
                                                     buf.find("^R\r\n") != std::string::npos;
                                   if (crlf && buf.find('\0') != std::string::npos) return buf;
                                   return std::nullopt;
                                 });
  if (answer) return;
  Fail(fmt::format("no answer to the reboot command within {} s", timeout_s));
}

}  // namespace pbdvr::devices

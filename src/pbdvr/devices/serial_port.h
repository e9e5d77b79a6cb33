#pragma once
// Serial transport over POSIX termios: raw mode, 8N1, no flow control. The same code drives
// real ports (/dev/ttyS*, /dev/ttyUSB*) and pseudo-terminals (emulators, tests).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::devices {

// The port went away (USB adapter unplugged, emulator gone): reads and writes fail for good
// until the port is opened again.
class DeviceLost : public Error {
 public:
  using Error::Error;
};

struct SerialOptions {
  int baud = 115200;  // line speed in bit/s (one of the standard termios speeds)
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

class SerialPort {
 public:
  // Opens `path` non-blocking, sets raw 8N1 at options.baud and discards stale input.
  // Throws pbdvr::Error naming the path and the system's reason.
  SerialPort(std::string path, const SerialOptions& options);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Waits up to timeout_ms for input and reads what is there (at most `capacity` bytes).
  // Returns 0 on timeout; throws DeviceLost on hang-up or I/O error.
  size_t Read(uint8_t* buffer, size_t capacity, int timeout_ms);
  // Writes every byte (waiting while the output queue is full); throws DeviceLost on failure.
  void Write(std::string_view bytes);
  // Discards input until the line has been quiet for quiet_ms (at most max_ms in all);
  // returns the number of bytes discarded.
  size_t Drain(int quiet_ms, int max_ms);
  // The devices' request and reply: writes `command`, then reads for up to timeout_s and after
  // each read hands everything read so far to `reply`, which returns the reply once it is
  // complete (and may erase from the buffer what it has passed over, or throw on an error
  // answer). Returns that reply, or nullopt when none came in time.
  using ReplyMatcher = std::function<std::optional<std::string>(std::string& buffer)>;
  std::optional<std::string> Ask(std::string_view command, double timeout_s,
                                 const ReplyMatcher& reply);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// Monotonic host clock in nanoseconds (CLOCK_MONOTONIC), the time base of every record.
int64_t MonotonicNs();

}  // namespace pbdvr::devices

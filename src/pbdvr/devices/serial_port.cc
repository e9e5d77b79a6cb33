#include "pbdvr/devices/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace pbdvr::devices {
namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

}  // namespace

std::string SerialOptions::Check() const {
  if (BaudConstant(baud) == B0) {
    return fmt::format("baud {} is not a standard rate (1200..921600, e.g. 9600, 115200)", baud);
  }
  return {};
}

void SerialOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "baud", &baud, "serial line speed in bit/s (8N1, no flow control)");
}

int64_t MonotonicNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

SerialPort::SerialPort(std::string path, const SerialOptions& options) : path_(std::move(path)) {
  if (const std::string problem = options.Check(); !problem.empty()) Fail("{}: {}", path_, problem);
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) Fail("{}: cannot open serial port: {}", path_, std::strerror(errno));
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    Fail("{}: not a serial port: {}", path_, std::strerror(err));
  }
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, BaudConstant(options.baud));
  ::cfsetospeed(&tio, BaudConstant(options.baud));
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    Fail("{}: cannot configure serial port: {}", path_, std::strerror(err));
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

size_t SerialPort::Read(uint8_t* buffer, size_t capacity, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw DeviceLost(fmt::format("{}: poll failed: {}", path_, std::strerror(errno)));
  }
  if (r == 0) return 0;
  if (p.revents & POLLIN) {
    const ssize_t n = ::read(fd_, buffer, capacity);
    if (n > 0) return static_cast<size_t>(n);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    throw DeviceLost(
        fmt::format("{}: device lost: {}", path_, n == 0 ? "end of file" : std::strerror(errno)));
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    throw DeviceLost(fmt::format("{}: device lost (hang-up)", path_));
  }
  return 0;
}

void SerialPort::Write(std::string_view bytes) {
  size_t done = 0;
  const int64_t deadline = MonotonicNs() + 2'000'000'000;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (MonotonicNs() > deadline) throw DeviceLost(fmt::format("{}: write timed out", path_));
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
      continue;
    }
    throw DeviceLost(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
  }
}

std::optional<std::string> SerialPort::Ask(std::string_view command, double timeout_s,
                                           const ReplyMatcher& reply) {
  Write(command);
  std::string buffer;
  const int64_t deadline = MonotonicNs() + static_cast<int64_t>(timeout_s * 1e9);
  uint8_t chunk[256];
  while (MonotonicNs() < deadline) {
    const size_t n = Read(chunk, sizeof chunk, 20);
    buffer.append(reinterpret_cast<const char*>(chunk), n);
    if (std::optional<std::string> r = reply(buffer)) return r;
  }
  return std::nullopt;
}

size_t SerialPort::Drain(int quiet_ms, int max_ms) {
  uint8_t buf[512];
  size_t total = 0;
  const int64_t end = MonotonicNs() + static_cast<int64_t>(max_ms) * 1'000'000;
  while (MonotonicNs() < end) {
    const size_t n = Read(buf, sizeof buf, quiet_ms);
    if (n == 0) break;
    total += n;
  }
  return total;
}

}  // namespace pbdvr::devices

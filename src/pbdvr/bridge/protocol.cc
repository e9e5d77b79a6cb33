#include "pbdvr/bridge/protocol.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "pbdvr/core/error.h"

namespace pbdvr::bridge {
namespace {

void WriteAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) Fail("bridge: the connection is gone ({})", std::strerror(errno));
    p += w, n -= static_cast<std::size_t>(w);
  }
}

// Reads exactly n bytes; false when the peer closed before the first byte.
bool ReadAll(int fd, char* p, std::size_t n, bool first) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::recv(fd, p + got, n - got, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      if (got == 0 && first) return false;
      Fail("bridge: the connection closed in the middle of a message");
    }
    got += static_cast<std::size_t>(r);
  }
  return true;
}

}  // namespace

void SendFrame(int fd, const Json& message) {
  const std::string body = message.dump();
  if (body.size() > kMaxFrameBytes) Fail("bridge: message of {} bytes is too large", body.size());
  const uint32_t n = htonl(static_cast<uint32_t>(body.size()));
  std::string frame(reinterpret_cast<const char*>(&n), 4);
  frame += body;
  WriteAll(fd, frame.data(), frame.size());
}

bool ReceiveFrame(int fd, Json* message) {
  uint32_t n = 0;
  if (!ReadAll(fd, reinterpret_cast<char*>(&n), 4, true)) return false;
  n = ntohl(n);
  if (n > kMaxFrameBytes) Fail("bridge: a message of {} bytes is over the 16 MiB limit", n);
  std::string body(n, '\0');
  ReadAll(fd, body.data(), n, false);
  try {
    *message = Json::parse(body);
  } catch (const std::exception& e) {
    Fail("bridge: a message is not JSON: {}", e.what());
  }
  if (!message->is_object()) Fail("bridge: a message is not a JSON object");
  return true;
}

std::pair<std::string, int> ParseHostPort(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    Fail("'{}' is not HOST:PORT (for example 127.0.0.1:7007)", text);
  }
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    Fail("'{}' is not HOST:PORT: the port is not a number", text);
  }
  if (port < 1 || port > 65535) Fail("'{}': port must be 1..65535", text);
  return {text.substr(0, colon), port};
}

int Listen(const std::string& host, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) Fail("bridge: socket: {}", std::strerror(errno));
  const int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    Fail("bridge: '{}' is not an IPv4 address (use 127.0.0.1 for this machine only)", host);
  }
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    Fail("bridge: cannot listen on {}:{}: {}", host, port, why);
  }
  return fd;
}

int LocalPort(int listen_fd) {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&a), &n);
  return ntohs(a.sin_port);
}

int Connect(const std::string& host, int port) {
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0 || !res) {
    Fail("bridge: cannot resolve '{}'", host);
  }
  const int fd = ::socket(res->ai_family, res->ai_socktype, res->ai_protocol);
  const int rc = fd < 0 ? -1 : ::connect(fd, res->ai_addr, res->ai_addrlen);
  ::freeaddrinfo(res);
  if (rc != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    Fail("bridge: no robot server at {}:{} ({})", host, port, why);
  }
  const int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  return fd;
}

}  // namespace pbdvr::bridge

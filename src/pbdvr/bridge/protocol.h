#pragma once
// The robot execution bridge's wire protocol (docs/bridge.md): over TCP, each message is a
// 4-byte big-endian length N (at most 16 MiB) followed by N bytes of one UTF-8 JSON object.
// Every request has an "op"; every request gets exactly one reply, {"ok": true, ...} or
// {"ok": false, "error": "..."}. This is the thesis's Manipulator interface (section 3.1.4:
// speed, joint moves, gripper open/close, halt, state) without CORBA.

#include <string>

#include "pbdvr/core/json.h"

namespace pbdvr::bridge {

inline constexpr int kProtocolVersion = 1;
inline constexpr uint32_t kMaxFrameBytes = 16u << 20;

// Blocking frame I/O on a connected socket. SendFrame throws pbdvr::Error when the peer is
// gone; ReceiveFrame returns false on an orderly close (or a reset) before a frame starts and
// throws on a truncated or oversized frame or bad JSON.
void SendFrame(int fd, const Json& message);
bool ReceiveFrame(int fd, Json* message);

// "host:port" -> {host, port}; throws pbdvr::Error with the accepted form otherwise.
std::pair<std::string, int> ParseHostPort(const std::string& text);

// A listening TCP socket on host:port (port 0: any free port); returns the fd.
int Listen(const std::string& host, int port);
int LocalPort(int listen_fd);
// Connects to host:port; throws pbdvr::Error naming the address when nothing answers.
int Connect(const std::string& host, int port);

}  // namespace pbdvr::bridge

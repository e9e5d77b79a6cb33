#pragma once
// Sample times are int64 nanoseconds since the session's t = 0 (session/session.h); seconds
// are for output and options. One conversion, so that no file carries its own copy.

#include <cmath>
#include <cstdint>

namespace pbdvr {

constexpr double NsToSeconds(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }
inline int64_t SecondsToNs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

}  // namespace pbdvr

#pragma once
// What `pbdvr info` and `pbdvr validate` show about a session file.

#include <string>
#include <vector>

#include "pbdvr/core/options.h"
#include "pbdvr/session/session.h"

namespace pbdvr::session {

// One screen: duration, devices with nominal and measured rates, sample counts, gaps, events by
// kind, objects, frames. Recorded gaps (from the capture watchdog) are listed; validate does not
// count a pause in a stream as a problem when a recorded gap explains it.
std::string SessionSummary(const SessionReader& session);

// Counts for `pbdvr info` over many files: one line per file and a total.
struct SessionCounts {
  double duration_s = 0.0;
  int64_t devices = 0, tracker_samples = 0, glove_samples = 0, events = 0, grasps = 0;
  void Add(const SessionCounts& other);
};
SessionCounts CountSession(const SessionReader& session);
// "12.345 s, 2 devices, 1480 tracker + 1850 glove samples, 4 events (2 grasps)".
std::string OneLine(const SessionCounts& counts);

struct ValidateOptions {
  double max_gap_s = 0.25;             // a sampling interval longer than this is reported as a gap
  int max_reports = 5;                 // per check and stream; the rest are counted in one line
  double quaternion_tolerance = 1e-3;  // allowed | |q| - 1 |

  std::string Check() const;
  void Describe(OptionRegistry& r, std::string_view section);
};

// Every problem found, one line each ("FILE: what, where"); empty when the session is clean.
// A file that cannot be opened as a session gives a single problem line.
std::vector<std::string> ValidateSession(const std::string& path, const ValidateOptions& options);

}  // namespace pbdvr::session

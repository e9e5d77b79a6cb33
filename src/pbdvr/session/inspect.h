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

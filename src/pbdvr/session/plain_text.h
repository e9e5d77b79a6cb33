#pragma once
// Plain-text interchange of sessions (`pbdvr import`, `pbdvr export`). Formats:
//   demos    demo,t,x,y,z                       (session/demos.h)
//   tracker  device_id,station,t,x,y,z,qw,qx,qy,qz   t in s, position in m (transmitter frame)
//   glove    device_id,t,a0,...,a<N-1>         joint angles in rad, sensor order of PROTOCOLS.md
//   events   t,kind,object,data_json

#include <string>
#include <vector>

#include "pbdvr/session/positions.h"

namespace pbdvr::session {

enum class PlainTextKind { kDemos, kTracker, kGlove, kEvents };

// Parses "demos|tracker|glove|events" (throws CheckPlainTextKind's message otherwise).
PlainTextKind ParsePlainTextKind(const std::string& name);
// Empty when ParsePlainTextKind takes `name`, else the one-line message (naming --what).
std::string CheckPlainTextKind(const std::string& name);

// Writes one kind of a session's data as CSV (atomically). Returns the number of rows.
size_t ExportCsv(const std::string& session_path, PlainTextKind kind, const std::string& out);

struct ImportOptions {
  double rate_hz = 100.0;  // for demonstrations CSV without a t column
  bool planar = false;     // demonstrations CSV with x,y only: z = 0
  bool overwrite = false;
  // Units, column names and plausibility of demonstrations and tracker positions (each
  // mapping of `columns` must match a column of at least one file).
  PositionInputOptions input;
};

// Builds one session from CSV files of any of the kinds above, told apart by their header
// (demos: demo,x,y,z; tracker: station,qw; glove: a0; events: kind). Demonstrations cannot be
// mixed with the other kinds (their session layout is derived from the demos).
void ImportCsv(const std::vector<std::string>& files, const std::string& session_path,
               const ImportOptions& options);
// Empty, or what ImportCsv refuses before reading a file: no file, or options.input.Check().
std::string CheckImportCsv(const std::vector<std::string>& files, const ImportOptions& options);

}  // namespace pbdvr::session

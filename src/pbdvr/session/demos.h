#pragma once
// Demonstrations: the path of the grasped object between a grasp and its release (thesis
// section 2.2.4, eq. 2.3), from a session or from the plain-text demonstrations CSV
// `demo,t,x,y,z` (t in seconds, optional; extra columns such as vx,vy,vz are ignored).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/session/inputs.h"
#include "pbdvr/session/positions.h"
#include "pbdvr/session/session.h"

namespace pbdvr::session {

struct Demonstration {
  std::string source;       // file it came from
  int index = 0;            // the `demo` id (CSV) or the grasp's ordinal in the session
  std::string object;       // grasped object ("" for CSV input)
  std::vector<double> t_s;  // seconds from the demonstration's start
  std::vector<Eigen::Vector3d> position_m;  // object centre in the world frame
  Labels labels;  // manifest columns of the input it came from (subject, condition, ...)
};

// One demonstration per grasp/release pair, in time order. Object positions come from the
// session's object_poses while grasped; when a session has none, they are computed from the
// hand tracker (station `station`): world_from_object(t) = world_from_transmitter *
// transmitter_from_receiver(t) * receiver_from_object, with receiver_from_object fixed at the
// grasp (eq. 2.3). Throws for an unknown object, a grasp without tracker data, or a session
// without grasp events.
std::vector<Demonstration> ExtractDemonstrations(const SessionReader& session, int station = 1);

struct DemoCsvOptions {
  double rate_hz = 100.0;  // sample rate assumed when the CSV has no `t` column
  // Planar data (demo,[t,]x,y without a z column) is read with z = 0. Explicit, so that a
  // misnamed z column in 3D data stays an error.
  bool planar = false;
  PositionInputOptions input;  // units, column names, plausibility check

  // Empty, or the problem: a rate that is not a positive number of Hz, or input.Check().
  std::string Check() const;
};

// Reads `demo,t,x,y,z` (or `demo,t,x,y` with options.planar), the columns renamed by
// options.input.columns, positions converted from options.input.units to metres and checked
// for plausibility (positions.h). Demos are ordered by first appearance; within a demo, rows
// keep file order and t must increase strictly (unsorted or duplicate times are errors naming
// the row).
std::vector<Demonstration> ReadDemonstrationsCsv(const std::string& path,
                                                 const DemoCsvOptions& options = {});
// Writes `demo,t,x,y,z` plus one column per label name (manifest columns). When demo ids repeat
// (several inputs), demos are renumbered 0.. in order and a `source` column names each one's
// file, so that the file reads back as the same demonstrations.
void WriteDemonstrationsCsv(const std::string& path, const std::vector<Demonstration>& demos,
                            const std::vector<std::string>& label_names = {});

// Sessions or demonstrations CSVs, by content (SQLite header) rather than by file name.
bool IsSessionFile(const std::string& path);
// Sessions are metres by definition (options.input.units applies to CSV only), but their
// demonstrations are checked for plausibility too.
std::vector<Demonstration> LoadDemonstrations(const std::vector<std::string>& inputs,
                                              const DemoCsvOptions& options = {});
// The same over expanded inputs (inputs.h): each demonstration carries its input's labels.
std::vector<Demonstration> LoadDemonstrations(const InputList& inputs,
                                              const DemoCsvOptions& options = {});
// Empty, or LoadDemonstrations' message for an empty list of inputs.
std::string CheckDemonstrationInputs(const std::vector<std::string>& inputs);
// The plausibility check of positions.h over demonstrations of one file.
void CheckPlausibleDemonstrations(const std::vector<Demonstration>& demos,
                                  const std::string& source, const PositionInputOptions& options,
                                  bool times_assumed, bool from_session);

// Writes demonstrations as a session (import): one tracker whose receiver carries the object,
// object poses, and a grasp/release pair around each demo, demos one second apart.
void WriteDemonstrationsSession(const std::string& path, const std::vector<Demonstration>& demos,
                                bool overwrite);

}  // namespace pbdvr::session

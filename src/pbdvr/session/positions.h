#pragma once
// How positions are read from users' plain-text files, the same in every command that reads
// them (import, demos, cluster, learn, nurbs fit, trajectory --demos): the length unit, a map
// from the user's column names to pbdvr's, and a plausibility check that refuses numbers that
// cannot be metres of a human demonstration (millimetres read as metres made `learn` run for
// minutes and return trajectories 819 m long).
//
// Plausibility thresholds (generous for a human; see datasets/README.md "Units, columns,
// folders and manifests"):
// - span: the largest extent (bounding-box diagonal) of one demonstration or tracker stream.
//   An arm's reach is about 2 m; max_span_m = 10 leaves room for a demonstrator who walks.
//   Millimetres of a 20 cm movement span 200 "m".
// - speed: the 95th percentile of the sample-to-sample speeds of the whole file. Peak hand
//   speeds reach ~10 m/s (throwing); real demonstrations stay far below at the 95th percentile
//   (0.24-0.50 m/s in datasets/kinesthetic-3d). The percentile, not the maximum, so that a
//   tracker glitch (single 18 cm jumps between samples occur in 3D-cube-pick.csv) does not
//   refuse real data. Skipped below kMinStepsForSpeed steps, where a percentile is one glitch.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/enum_names.h"

namespace pbdvr {
class OptionRegistry;
struct CsvTable;
}  // namespace pbdvr

namespace pbdvr::session {

// Length units of positions in input files (sessions are always metres).
enum class LengthUnit { kMetre, kCentimetre, kMillimetre, kInch };
inline constexpr EnumName<LengthUnit> kLengthUnitNames[] = {{LengthUnit::kMetre, "m"},
                                                            {LengthUnit::kCentimetre, "cm"},
                                                            {LengthUnit::kMillimetre, "mm"},
                                                            {LengthUnit::kInch, "in"}};
// The unit's option name ("m", "cm", "mm", "in"); empty for a value outside the enum.
inline std::string_view ToString(LengthUnit u) { return NameOf(u, kLengthUnitNames); }
// Metres per unit (exact: 1, 0.01, 0.001, 0.0254); 0 for a value outside the enum.
double MetresPerUnit(LengthUnit u);

struct PositionInputOptions {
  LengthUnit units = LengthUnit::kMetre;  // of positions in CSV input
  // Map of pbdvr column names to the file's: "demo=trial,t=time,x=px,y=py,z=pz" (any subset;
  // empty: the file uses demo,t,x,y,z). Keys: demo, t, x, y, z, device_id, station.
  std::string columns;
  bool plausibility_check = true;  // refuse positions that cannot be metres of a human
  double max_span_m = 10.0;        // largest extent of one demonstration or stream (m)
  double max_speed_m_s = 10.0;     // 95th percentile of sample-to-sample speed (m/s)

  std::string Check() const;
  // Keys units (alias --units), columns (alias --columns), plausibility_check, max_span_m,
  // max_speed_m_s. The CLI adds --no-plausibility-check.
  void Describe(OptionRegistry& registry, std::string_view section);
  // Metres per unit (exact: 1, 0.01, 0.001, 0.0254).
  double MetresPerUnit() const;
};

inline constexpr size_t kMinStepsForSpeed = 20;

// The parsed `columns` map: (pbdvr name, file name) pairs; throws pbdvr::Error when malformed.
std::vector<std::pair<std::string, std::string>> ParseColumnMap(std::string_view columns);

// Renames the file's columns to pbdvr's names as `columns` says and returns the pbdvr names it
// mapped. Throws naming the file when a mapped column is absent (unless !require_all: import
// maps each of several files by the columns it has), or when the file also has a column of the
// pbdvr name.
std::vector<std::string> ApplyColumnMap(CsvTable& table, const PositionInputOptions& options,
                                        bool require_all = true);

// Converts a position read in `options.units` to metres.
inline Eigen::Vector3d ToMetres(const Eigen::Vector3d& p, const PositionInputOptions& options) {
  // Dividing by the exact count per metre (100, 1000) keeps cm and mm inputs within an ulp of
  // the same numbers typed in metres.
  if (options.units == LengthUnit::kCentimetre) return p / 100.0;
  if (options.units == LengthUnit::kMillimetre) return p / 1000.0;
  return p * options.MetresPerUnit();
}

// One demonstration or stream for the check: positions (already in metres) with times (s).
struct PositionTrack {
  std::string name;  // "demo 3", "station 1"
  const std::vector<double>* t_s = nullptr;
  const std::vector<Eigen::Vector3d>* position_m = nullptr;
};

struct PlausibilityStats {
  double span_m = 0.0;         // largest extent of one track
  std::string widest;          // its name
  double median_step_m = 0.0;  // median distance between consecutive samples
  double p95_speed_m_s = 0.0;  // 95th percentile of consecutive-sample speeds
  size_t steps = 0;            // number of consecutive-sample pairs
};
PlausibilityStats MeasurePositions(const std::vector<PositionTrack>& tracks);

// Throws pbdvr::Error (one line naming `source`, what it saw and the likely fix) unless the
// tracks look like metres of a human demonstration; nothing when options.plausibility_check is
// false. `times_assumed`: the times come from --rate-hz, so a wrong rate is also suggested.
// `from_session`: the positions come from a session file (metres by definition), so the fix is
// to re-import the data with --units.
void CheckPlausiblePositions(const std::vector<PositionTrack>& tracks, std::string_view source,
                             const PositionInputOptions& options, bool times_assumed,
                             bool from_session = false);

}  // namespace pbdvr::session

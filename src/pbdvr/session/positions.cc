#include "pbdvr/session/positions.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::session {
namespace {

const std::set<std::string>& MappableColumns() {
  static const std::set<std::string> kNames = {"demo", "t", "x", "y", "z", "device_id", "station"};
  return kNames;
}

std::string_view Trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The value at fraction q of the sorted values (nearest rank).
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The unit the numbers most likely are in, from how far they overshoot metres of a human.
std::string LikelyUnit(const PlausibilityStats& s) {
  if (s.span_m >= 100.0 || s.p95_speed_m_s >= 100.0) return "millimetres? use --units mm";
  return "centimetres? use --units cm (or --units in for inches)";
}

}  // namespace

std::string PositionInputOptions::Check() const {
  if (ToString(units).empty()) {
    return fmt::format("units must be m, cm, mm or in, not {}", static_cast<int>(units));
  }
  if (!(max_span_m > 0) || !std::isfinite(max_span_m)) return "max_span_m must be positive";
  if (!(max_speed_m_s > 0) || !std::isfinite(max_speed_m_s)) {
    return "max_speed_m_s must be positive";
  }
  try {
    ParseColumnMap(columns);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

void PositionInputOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.AddEnum(section, "units", &units, kLengthUnitNames,
            "length unit of the positions in CSV input (sessions are always metres)");
  r.Add(section, "columns", &columns,
        "the file's names for pbdvr's columns, e.g. demo=trial,t=time,x=px,y=py,z=pz");
  r.Add(section, "plausibility_check", &plausibility_check,
        "refuse positions that cannot be metres of a human demonstration (span, speed)");
  r.Add(section, "max_span_m", &max_span_m,
        "plausibility: largest extent of one demonstration or tracker stream (m)");
  r.Add(section, "max_speed_m_s", &max_speed_m_s,
        "plausibility: 95th percentile of sample-to-sample speed (m/s)");
  const std::string s(section);
  r.Alias(s + ".units", "units");
  r.Alias(s + ".columns", "columns");
}

double PositionInputOptions::MetresPerUnit() const { return session::MetresPerUnit(units); }

double MetresPerUnit(LengthUnit u) {
  switch (u) {
    case LengthUnit::kMetre:
      return 1.0;
    case LengthUnit::kCentimetre:
      return 0.01;
    case LengthUnit::kMillimetre:
      return 0.001;
    case LengthUnit::kInch:
      return 0.0254;
  }
  return 0.0;
}

std::vector<std::pair<std::string, std::string>> ParseColumnMap(std::string_view columns) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> seen;
  size_t pos = 0;
  while (pos <= columns.size() && !Trimmed(columns).empty()) {
    const size_t comma = std::min(columns.find(',', pos), columns.size());
    const std::string_view item = Trimmed(columns.substr(pos, comma - pos));
    pos = comma + 1;
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw Error(fmt::format("--columns: '{}' is not NAME=COLUMN (e.g. x=px)", item));
    }
    const std::string key(Trimmed(item.substr(0, eq)));
    const std::string value(Trimmed(item.substr(eq + 1)));
    if (!MappableColumns().count(key)) {
      throw Error(
          fmt::format("--columns: '{}' is not one of demo, t, x, y, z, device_id, station", key));
    }
    if (value.empty()) throw Error(fmt::format("--columns: '{}=' names no column", key));
    if (!seen.insert(key).second) {
      throw Error(fmt::format("--columns: '{}' is mapped twice", key));
    }
    out.emplace_back(key, value);
  }
  return out;
}

std::vector<std::string> ApplyColumnMap(CsvTable& table, const PositionInputOptions& options,
                                        bool require_all) {
  auto map = ParseColumnMap(options.columns);
  if (!require_all) {
    std::erase_if(map, [&](const auto& m) { return table.Column(m.second) < 0; });
  }
  // Look every name up before renaming, so that swaps (x=y,y=x) work.
  std::vector<std::pair<int, std::string>> renames;
  std::vector<std::string> used;
  for (const auto& [ours, theirs] : map) {
    const int c = table.Column(theirs);
    used.push_back(ours);
    if (c < 0) {
      Fail("{}: --columns maps {}={} but the file has no column '{}' (header has: {})",
           table.source, ours, theirs, theirs, fmt::join(table.header, ","));
    }
    renames.emplace_back(c, ours);
  }
  for (const auto& [ours, theirs] : map) {
    const int clash = table.Column(ours);
    bool renamed = false;
    for (const auto& [c, name] : renames) renamed |= c == clash;
    if (clash >= 0 && !renamed && ours != theirs) {
      Fail("{}: --columns maps {}={} but the file also has a column '{}': map or rename it",
           table.source, ours, theirs, ours);
    }
  }
  for (const auto& [c, name] : renames) table.header[static_cast<size_t>(c)] = name;
  return used;
}

PlausibilityStats MeasurePositions(const std::vector<PositionTrack>& tracks) {
  PlausibilityStats s;
  std::vector<double> steps, speeds;
  size_t samples = 0;  // reserved: 300,000 steps grown by doubling were a tenth of reading
  for (const auto& track : tracks) samples += track.position_m->size();
  steps.reserve(samples);
  speeds.reserve(samples);
  for (const auto& track : tracks) {
    const auto& p = *track.position_m;
    if (p.empty()) continue;
    Eigen::Vector3d lo = p.front(), hi = p.front();
    for (size_t i = 0; i < p.size(); ++i) {
      lo = lo.cwiseMin(p[i]);
      hi = hi.cwiseMax(p[i]);
      if (i == 0) continue;
      const double step = (p[i] - p[i - 1]).norm();
      steps.push_back(step);
      const double dt =
          track.t_s && track.t_s->size() == p.size() ? (*track.t_s)[i] - (*track.t_s)[i - 1] : 0.0;
      if (dt > 0) speeds.push_back(step / dt);
    }
    const double span = (hi - lo).norm();
    if (span > s.span_m || s.widest.empty()) {
      s.span_m = span;
      s.widest = track.name;
    }
  }
  s.steps = steps.size();
  s.median_step_m = Quantile(std::move(steps), 0.5);
  s.p95_speed_m_s = Quantile(std::move(speeds), 0.95);
  return s;
}

void CheckPlausiblePositions(const std::vector<PositionTrack>& tracks, std::string_view source,
                             const PositionInputOptions& options, bool times_assumed,
                             bool from_session) {
  if (!options.plausibility_check) return;
  const PlausibilityStats s = MeasurePositions(tracks);
  const bool too_wide = s.span_m > options.max_span_m;
  const bool too_fast = s.steps >= kMinStepsForSpeed && s.p95_speed_m_s > options.max_speed_m_s;
  if (!too_wide && !too_fast) return;
  std::string fix = from_session ? "a session holds metres: re-import the data with --units"
                                 : "are they " + LikelyUnit(s);
  if (!too_wide && times_assumed) fix += "; or is the sample rate not the --rate-hz assumed?";
  Fail(
      "{}: positions span {:.3g} m ({}) and move {:.3g} m between samples ({:.3g} m/s at the "
      "95th percentile; limits {:g} m, {:g} m/s): {} (--no-plausibility-check reads them "
      "anyway)",
      source, s.span_m, s.widest, s.median_step_m, s.p95_speed_m_s, options.max_span_m,
      options.max_speed_m_s, fix);
}

}  // namespace pbdvr::session

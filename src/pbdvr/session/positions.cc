#include "pbdvr/session/positions.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/parallel.h"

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
  // Track k's steps and speeds go to slots [first[k], first[k + 1]) (one per step, speeds
  // counted in speed_count[k]), the tracks spread over the cores; the quantiles do not depend
  // on the order of the values, the widest track is the first of the largest span as before.
  std::vector<size_t> first(tracks.size() + 1, 0);
  for (size_t k = 0; k < tracks.size(); ++k) {
    const size_t n = tracks[k].position_m->size();
    first[k + 1] = first[k] + (n > 0 ? n - 1 : 0);
  }
  std::vector<double> steps(first.back()), speeds(first.back());
  std::vector<size_t> speed_count(tracks.size(), 0);
  std::vector<double> span(tracks.size(), -1.0);  // -1: an empty track
  ParallelFor(tracks.size(), [&](size_t k) {
    const auto& p = *tracks[k].position_m;
    if (p.empty()) return;
    const std::vector<double>* t = tracks[k].t_s;
    const bool timed = t && t->size() == p.size();
    Eigen::Vector3d lo = p.front(), hi = p.front();
    size_t out = first[k], fast = first[k];
    for (size_t i = 0; i < p.size(); ++i) {
      lo = lo.cwiseMin(p[i]);
      hi = hi.cwiseMax(p[i]);
      if (i == 0) continue;
      const double step = (p[i] - p[i - 1]).norm();
      steps[out++] = step;
      const double dt = timed ? (*t)[i] - (*t)[i - 1] : 0.0;
      if (dt > 0) speeds[fast++] = step / dt;
    }
    speed_count[k] = fast - first[k];
    span[k] = (hi - lo).norm();
  });
  size_t kept = 0;  // the speeds packed to the front, track by track
  for (size_t k = 0; k < tracks.size(); ++k) {
    std::copy_n(speeds.begin() + static_cast<std::ptrdiff_t>(first[k]), speed_count[k],
                speeds.begin() + static_cast<std::ptrdiff_t>(kept));
    kept += speed_count[k];
    if (span[k] >= 0.0 && (span[k] > s.span_m || s.widest.empty())) {
      s.span_m = span[k];
      s.widest = tracks[k].name;
    }
  }
  speeds.resize(kept);
  s.steps = steps.size();
  ParallelFor(2, [&](size_t q) {
    if (q == 0) {
      s.median_step_m = Quantile(std::move(steps), 0.5);
    } else {
      s.p95_speed_m_s = Quantile(std::move(speeds), 0.95);
    }
  });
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

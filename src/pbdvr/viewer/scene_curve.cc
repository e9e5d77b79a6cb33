// Curves (`nurbs fit`), trajectories (`pbdvr trajectory`, learn's trajectory_<k>.json), scene
// files and demonstrations CSV in the viewer.

#include <filesystem>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/viewer/document_builder.h"

namespace pbdvr::viewer {

Json& AddCurveEntry(DocumentBuilder& b, const std::string& id, const std::string& label,
                    const Json& curve_json, const std::string& source, const std::string& color) {
  // The nurbs reader checks the curve: what the page draws is a curve the pipeline accepts.
  const nurbs::Curve c = nurbs::CurveFromJson(curve_json, source);
  std::vector<double> samples;
  const int n = b.options().curve_samples;
  for (int i = 0; i < n; ++i) {
    const double u = c.u_min() + (c.u_max() - c.u_min()) * i / (n - 1);
    const auto p = c.Evaluate(u);
    samples.insert(samples.end(), {p.x(), p.y(), p.z()});
  }
  b.AddLayer("curves", "NURBS curves");
  b.AddLayer("control_points", "Control points");
  return b.AddCurve({{"id", id},
                     {"layer", "curves"},
                     {"label", label},
                     {"nurbs", nurbs::CurveToJson(c)},
                     {"samples_m", b.Numbers(samples)},
                     {"color", color},
                     {"info",
                      {{"source", source},
                       {"degree", c.degree()},
                       {"control_points", c.num_control_points()},
                       {"rational", c.is_rational()},
                       {"length_m", c.Length()}}}});
}

void AddCurveFile(DocumentBuilder& b, const std::string& path) {
  const Json j = ReadJsonFile(path);
  const std::string stem = std::filesystem::path(path).stem().string();
  AddCurveEntry(b, "curve/" + stem, stem, j, path, "#d62728");
  b.AddSummary(fmt::format("{}: NURBS curve", path));
}

namespace {

std::vector<double> WaypointPoints(const Json& waypoints, const std::string& source,
                                   std::vector<double>* t_s) {
  if (!waypoints.is_array()) Fail("{}: 'waypoints': must be an array", source);
  std::vector<double> points;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const std::string where = fmt::format("{} waypoint {}", source, i);
    const Json& w = waypoints[i];
    t_s->push_back(JsonNumber(w, "t", where));
    for (const char* k : {"x", "y", "z"}) points.push_back(JsonNumber(w, k, where));
  }
  return points;
}

}  // namespace

void AddTrajectoryFile(DocumentBuilder& b, const std::string& path) {
  const Json j = ReadJsonFile(path);
  const std::string stem = std::filesystem::path(path).stem().string();
  Json& curve =
      AddCurveEntry(b, "trajectory/" + stem, stem, JsonRequire(j, "curve", path), path, "#1f77b4");
  curve["info"]["frame"] = j.value("frame", "world");
  for (const char* k : {"speed_m_s", "duration_s", "length_m", "max_deviation_m"}) {
    if (j.contains(k)) curve["info"][k] = j[k];
  }
  std::vector<double> t;
  const auto points = WaypointPoints(JsonRequire(j, "waypoints", path), path, &t);
  b.AddLayer("trajectories", "Trajectory waypoints");
  b.AddPolyline({{"id", "waypoints/" + stem},
                 {"layer", "trajectories"},
                 {"label", stem + " waypoints"},
                 {"points_m", b.Numbers(points)},
                 {"color", "#1f77b4"},
                 {"width_px", 1},
                 {"dashed", true},
                 {"info", {{"waypoints", t.size()}, {"source", path}}}});
  if (!t.empty()) b.ExtendTime(t.front(), t.back());
  b.AddSummary(fmt::format("{}: trajectory, {} waypoints", path, t.size()));
}

void AddSceneFile(DocumentBuilder& b, const std::string& path) {
  if (b.SceneDrawn(path)) return;
  const scene::Scene sc = scene::ReadScene(path);
  b.AddSceneObjects(sc, path);
  b.AddSummary(fmt::format("{}: scene, {} objects", path, sc.objects.size()));
}

std::vector<double> DemoPoints(const session::Demonstration& d) {
  std::vector<double> points;
  points.reserve(d.position_m.size() * 3);
  for (const auto& p : d.position_m) points.insert(points.end(), {p.x(), p.y(), p.z()});
  return points;
}

void AddDemosCsv(DocumentBuilder& b, const std::string& path) {
  const auto demos = session::ReadDemonstrationsCsv(path);
  b.AddLayer("demos", "Demonstrations");
  for (size_t i = 0; i < demos.size(); ++i) {
    const auto& d = demos[i];
    b.AddPolyline(
        {{"id", fmt::format("demo/{}", d.index)},
         {"layer", "demos"},
         {"label", fmt::format("demo {}", d.index)},
         {"points_m", b.Numbers(DemoPoints(d))},
         {"color", PaletteColor(i)},
         {"info", {{"demo", d.index}, {"samples", d.position_m.size()}, {"source", path}}}});
  }
  b.AddSummary(fmt::format("{}: {} demonstrations", path, demos.size()));
}

}  // namespace pbdvr::viewer

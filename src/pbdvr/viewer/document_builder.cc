#include "pbdvr/viewer/document_builder.h"

#include <algorithm>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/scene/geometry.h"

namespace pbdvr::viewer {

std::string ColorHex(const std::string& colour) {
  static const std::map<std::string, std::string> kNamed = {
      {"red", "#d62728"},    {"green", "#2ca02c"},  {"blue", "#1f77b4"},  {"yellow", "#e6c619"},
      {"white", "#f2f2f2"},  {"grey", "#8c8c8c"},   {"gray", "#8c8c8c"},  {"black", "#222222"},
      {"orange", "#ff7f0e"}, {"purple", "#9467bd"}, {"brown", "#8c564b"}, {"cyan", "#17becf"}};
  if (colour.size() == 7 && colour[0] == '#') return colour;
  const auto it = kNamed.find(colour);
  return it == kNamed.end() ? "#8c8c8c" : it->second;
}

std::string PaletteColor(size_t i) {
  static const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                   "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#d62728"};
  return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

DocumentBuilder::DocumentBuilder(const ViewOptions& options) : options_(options) {
  doc_["format"] = std::string(kFormat);
  doc_["version"] = kVersion;
  doc_["frame"] = "world";
  doc_["units"] = {{"length", "m"}, {"time", "s"}};
  doc_["sources"] = Json::array();
  doc_["clocks"] = Json::object();
  for (const char* k : {"layers", "nodes", "polylines", "curves", "markers", "events", "legend"}) {
    doc_[k] = Json::array();
  }
}

std::string DocumentBuilder::UniqueId(const std::string& wanted) {
  std::string id = wanted;
  for (int k = 2; ids_.count(id); ++k) id = fmt::format("{}:{}", wanted, k);
  ids_.insert(id);
  return id;
}

void DocumentBuilder::AddLayer(const std::string& id, const std::string& label, bool visible) {
  if (!layers_.insert(id).second) return;
  doc_["layers"].push_back({{"id", id}, {"label", label}, {"visible", visible}});
}

std::string DocumentBuilder::AddClock(const std::string& wanted_id,
                                      const std::vector<double>& t_s) {
  std::string id = wanted_id;
  for (int k = 2; doc_["clocks"].contains(id); ++k) id = fmt::format("{}:{}", wanted_id, k);
  doc_["clocks"][id] = EncodeNumbers(t_s, options_.base64_min_values, true);
  if (!t_s.empty()) ExtendTime(t_s.front(), t_s.back());
  return id;
}

void DocumentBuilder::ExtendTime(double t0_s, double t1_s) {
  t0_ = t0_ ? std::min(*t0_, t0_s) : t0_s;
  t1_ = t1_ ? std::max(*t1_, t1_s) : t1_s;
}

Json DocumentBuilder::Numbers(const std::vector<double>& values) const {
  return EncodeNumbers(values, options_.base64_min_values);
}

Json& DocumentBuilder::AddNode(Json node) {
  node["id"] = UniqueId(node.at("id").get<std::string>());
  if (!node.contains("opacity")) node["opacity"] = 1.0;
  if (!node.contains("info")) node["info"] = Json::object();
  doc_["nodes"].push_back(std::move(node));
  return doc_["nodes"].back();
}

Json& DocumentBuilder::AddPolyline(Json polyline) {
  polyline["id"] = UniqueId(polyline.at("id").get<std::string>());
  if (!polyline.contains("width_px")) polyline["width_px"] = 2;
  if (!polyline.contains("dashed")) polyline["dashed"] = false;
  if (!polyline.contains("info")) polyline["info"] = Json::object();
  doc_["polylines"].push_back(std::move(polyline));
  return doc_["polylines"].back();
}

Json& DocumentBuilder::AddCurve(Json curve) {
  curve["id"] = UniqueId(curve.at("id").get<std::string>());
  if (!curve.contains("editable")) curve["editable"] = false;
  if (!curve.contains("info")) curve["info"] = Json::object();
  doc_["curves"].push_back(std::move(curve));
  return doc_["curves"].back();
}

Json& DocumentBuilder::AddMarker(Json marker) {
  marker["id"] = UniqueId(marker.at("id").get<std::string>());
  if (!marker.contains("info")) marker["info"] = Json::object();
  doc_["markers"].push_back(std::move(marker));
  return doc_["markers"].back();
}

void DocumentBuilder::AddEvent(double t_s, const std::string& kind, const std::string& label,
                               std::optional<double> t_end_s) {
  Json e = {{"t_s", t_s}, {"kind", kind}, {"label", label}};
  if (t_end_s) e["t_end_s"] = *t_end_s;
  doc_["events"].push_back(std::move(e));
}

std::string GraspEventLabel(const session::Event& e) {
  std::string label = e.kind + " " + e.object;
  if (e.kind != "release" || e.data_json.empty()) return label;
  const Json data = Json::parse(e.data_json, nullptr, /*allow_exceptions=*/false);
  if (data.is_object() && data.contains("snapped_on") && data["snapped_on"].is_string()) {
    label += " on " + data["snapped_on"].get<std::string>();
  }
  return label;
}

void DocumentBuilder::AddLegend(const std::string& label, const std::string& color) {
  if (!legend_.insert(label + color).second) return;
  doc_["legend"].push_back({{"label", label}, {"color", color}});
}

void DocumentBuilder::AddSource(const std::string& path) { doc_["sources"].push_back(path); }
void DocumentBuilder::AddSummary(const std::string& text) { summary_.push_back(text); }

void DocumentBuilder::AddLearn(Json learn) {
  if (!doc_.contains("learn")) doc_["learn"] = Json::array();
  doc_["learn"].push_back(std::move(learn));
}

namespace {

Json BoxShape(const Eigen::Vector3d& size) {
  return {{"type", "box"}, {"size_m", {size.x(), size.y(), size.z()}}};
}

// Triangles of a box part, appended to a mesh in the object's frame.
void AppendBoxMesh(const scene::ConvexPart& part, std::vector<double>& positions,
                   std::vector<int>& indices) {
  const Eigen::Vector3d h = part.size_m / 2.0;
  const int base = static_cast<int>(positions.size() / 3);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                            (k & 4) ? h.z() : -h.z());
    const Eigen::Vector3d p = part.object_from_part * c;
    positions.insert(positions.end(), {p.x(), p.y(), p.z()});
  }
  // Outward-facing triangles (counter-clockwise seen from outside) of the six faces.
  static const int kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                    {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                    {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : kFaces) {
    for (int v : f) indices.push_back(base + v);
  }
}

Json ObjectShape(const scene::SceneObject& o, const DocumentBuilder& b) {
  switch (o.shape) {
    case scene::Shape::kBox:
      return BoxShape(o.size_m);
    case scene::Shape::kCylinder:
      return {{"type", "cylinder"}, {"radius_m", o.size_m.x()}, {"length_m", o.size_m.z()}};
    case scene::Shape::kSphere:
      return {{"type", "sphere"}, {"radius_m", o.size_m.x()}};
    case scene::Shape::kPlane:
      break;
    case scene::Shape::kContainer: {
      // The collision parts (bottom slab and four walls), so the hole the peg goes in is drawn
      // as the checks see it.
      std::vector<double> positions;
      std::vector<int> indices;
      for (const auto& part : scene::ConvexParts(o)) AppendBoxMesh(part, positions, indices);
      return {{"type", "mesh"}, {"positions_m", b.Numbers(positions)}, {"indices", indices}};
    }
  }
  // The table: the 2 cm slab of the collision model, its top on the plane.
  const double x = o.size_m.x() > 0 ? o.size_m.x() : 2.0;
  const double y = o.size_m.y() > 0 ? o.size_m.y() : 2.0;
  return BoxShape(Eigen::Vector3d(x, y, 0.02));
}

}  // namespace

std::map<std::string, std::string> DocumentBuilder::AddSceneObjects(const scene::Scene& sc,
                                                                    const std::string& source) {
  std::map<std::string, std::string> ids;
  drawn_scenes_.insert(source);
  AddLayer("objects", "Objects");
  for (const auto& o : sc.objects) {
    Eigen::Isometry3d pose = o.world_from_object;
    if (o.shape == scene::Shape::kPlane) pose.translate(Eigen::Vector3d(0, 0, -0.01));
    Json node = {{"id", o.name},
                 {"layer", "objects"},
                 {"label", o.name},
                 {"shape", ObjectShape(o, *this)},
                 {"color", ColorHex(o.colour)},
                 {"opacity", o.shape == scene::Shape::kPlane ? 0.6 : 1.0},
                 {"pose", PoseVector(pose)},
                 {"info",
                  {{"role", std::string(scene::RoleName(o.role))},
                   {"shape", std::string(scene::ShapeName(o.shape))},
                   {"size_m", {o.size_m.x(), o.size_m.y(), o.size_m.z()}},
                   {"source", source}}}};
    ids[o.name] = AddNode(std::move(node))["id"].get<std::string>();
  }
  return ids;
}

Json HandSegmentShape(const hand::HandSegment& s) {
  if (!s.is_capsule()) {
    return {{"type", "box"}, {"size_m", {s.box_size_m.x(), s.box_size_m.y(), s.box_size_m.z()}}};
  }
  return {{"type", "capsule"}, {"radius_m", s.radius_m}, {"length_m", s.length_m}};
}

Eigen::Isometry3d HandSegmentNodePose(const hand::HandSegment& s) {
  return s.is_capsule() ? PhalanxNodePose(s) : s.world_from_segment;
}

Json DocumentBuilder::Finish(const std::string& title) {
  doc_["title"] = title;
  if (t0_) doc_["time"] = {{"start_s", *t0_}, {"end_s", *t1_}};
  std::stable_sort(doc_["events"].begin(), doc_["events"].end(), [](const Json& a, const Json& b) {
    return a["t_s"].get<double>() < b["t_s"].get<double>();
  });
  std::string summary;
  for (const auto& s : summary_) summary += (summary.empty() ? "" : "; ") + s;
  doc_["summary"] = summary;
  return std::move(doc_);
}

}  // namespace pbdvr::viewer

#pragma once
// Internal to the viewer module: the document under construction, shared by the builders of
// each input kind (scene_session.cc, scene_learn.cc, scene_curve.cc, scene_robot.cc, ...).

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pbdvr/core/json.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/viewer/scene_document.h"

namespace pbdvr::viewer {

class DocumentBuilder {
 public:
  explicit DocumentBuilder(const ViewOptions& options);
  const ViewOptions& options() const { return options_; }

  // Ids are made unique by suffixing ":2", ":3"... (several inputs may name the same object).
  std::string UniqueId(const std::string& wanted);
  void AddLayer(const std::string& id, const std::string& label, bool visible = true);
  // A clock of display times (already decimated); returns its id (unique).
  std::string AddClock(const std::string& wanted_id, const std::vector<double>& t_s);
  void ExtendTime(double t0_s, double t1_s);
  Json Numbers(const std::vector<double>& values) const;

  Json& AddNode(Json node);  // node must have "id" (made unique) and "layer"
  Json& AddPolyline(Json polyline);
  Json& AddCurve(Json curve);
  Json& AddMarker(Json marker);
  void AddEvent(double t_s, const std::string& kind, const std::string& label,
                std::optional<double> t_end_s = {});
  void AddLegend(const std::string& label, const std::string& color);
  void AddSource(const std::string& path);
  void AddSummary(const std::string& text);
  // A learn folder's clusters and linkage (top-level "learn" list).
  void AddLearn(Json learn);
  Json& Nodes() { return doc_["nodes"]; }
  // The scene's objects as static nodes in layer "objects" (ids = object names, unique). The
  // table is drawn as a thin slab; a container from its collision parts (bottom and walls).
  // Returns the node ids by object name.
  std::map<std::string, std::string> AddSceneObjects(const scene::Scene& scene,
                                                     const std::string& source);
  // Scenes already drawn (by source path), so merged inputs do not draw one scene twice.
  bool SceneDrawn(const std::string& key) const { return drawn_scenes_.count(key) > 0; }

  Json Finish(const std::string& title);

 private:
  ViewOptions options_;
  Json doc_;
  std::set<std::string> ids_;
  std::set<std::string> layers_;
  std::set<std::string> drawn_scenes_;
  std::set<std::string> legend_;
  std::vector<std::string> summary_;
  std::optional<double> t0_, t1_;
};

// "#rrggbb" for a scene colour ("red", "#aabbcc", ...), grey for an unknown name.
std::string ColorHex(const std::string& colour);
// A distinct colour for index i (clusters, demos).
std::string PaletteColor(size_t i);

// Builders, one per input kind. Each adds its layers, nodes and events to `b`.
void AddSession(DocumentBuilder& b, const std::string& path);
void AddLearnFolder(DocumentBuilder& b, const std::string& dir,
                    const std::vector<std::string>& demo_csvs);
void AddDemosCsv(DocumentBuilder& b, const std::string& path);  // without a learn folder
void AddCurveFile(DocumentBuilder& b, const std::string& path);
void AddTrajectoryFile(DocumentBuilder& b, const std::string& path);
void AddSimulationFolder(DocumentBuilder& b, const std::string& dir);
void AddMobilePlan(DocumentBuilder& b, const std::string& path);
void AddSceneFile(DocumentBuilder& b, const std::string& path);

// A hand segment as a document node: its shape (box palm, capsule phalanges) and world_from_node
// (the same for a session's tracks and the live view's frames).
Json HandSegmentShape(const hand::HandSegment& segment);
Eigen::Isometry3d HandSegmentNodePose(const hand::HandSegment& segment);

// The timeline label of a grasping event: "grasp cylinder", "release blue_box", and for a
// release the snap fixture moved onto a support, "release blue_box on yellow_box" (the session
// view and the live view say the same).
std::string GraspEventLabel(const session::Event& e);

// x, y, z of every sample, flat.
std::vector<double> DemoPoints(const session::Demonstration& d);

// A curve entry (nurbs JSON, samples, control points) in layer "curves"; returns it.
Json& AddCurveEntry(DocumentBuilder& b, const std::string& id, const std::string& label,
                    const Json& curve_json, const std::string& source, const std::string& color);

}  // namespace pbdvr::viewer

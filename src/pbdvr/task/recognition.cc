#include "pbdvr/task/recognition.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/time.h"

namespace pbdvr::task {
namespace {

using scene::Role;
using scene::SceneObject;
using scene::Shape;

class PoseTimeline {
 public:
  explicit PoseTimeline(const std::vector<session::ObjectPose>& poses) {
    for (const auto& p : poses) by_object_[p.object].emplace_back(p.t_ns, p.world_from_object);
    for (auto& [name, v] : by_object_) {
      std::stable_sort(v.begin(), v.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    }
  }
  // The last pose at or before t; `fallback` when there is none.
  Eigen::Isometry3d At(const std::string& object, int64_t t_ns,
                       const Eigen::Isometry3d& fallback) const {
    auto it = by_object_.find(object);
    if (it == by_object_.end()) return fallback;
    const auto& v = it->second;
    auto up = std::upper_bound(v.begin(), v.end(), t_ns,
                               [](int64_t t, const auto& p) { return t < p.first; });
    if (up == v.begin()) return fallback;
    return std::prev(up)->second;
  }

 private:
  std::map<std::string, std::vector<std::pair<int64_t, Eigen::Isometry3d>>> by_object_;
};

double HandSpeed(const session::Event& e) {
  try {
    const Json j = Json::parse(e.data_json);
    if (j.is_object() && j.contains("hand_speed_m_s") && j["hand_speed_m_s"].is_number()) {
      return j["hand_speed_m_s"].get<double>();
    }
  } catch (const std::exception&) {
  }
  return 0.0;
}

}  // namespace

std::string_view TaskTypeName(TaskType type) {
  static constexpr std::string_view kNames[] = {"PickAndPlaceOnTable", "PickAndPlaceOnObj",
                                                "PegInHole"};
  return kNames[static_cast<int>(type)];
}

std::string_view IssueKindName(IssueKind kind) {
  static constexpr std::string_view kNames[] = {"released_in_mid_air", "dropped", "regrasped",
                                                "not_upright", "still_held"};
  return kNames[static_cast<int>(kind)];
}

std::string RecognitionOptions::Check() const {
  if (!(support_tolerance_m > 0.0 && support_tolerance_m < 0.1)) {
    return "recognition.support_tolerance_m must be in (0, 0.1)";
  }
  if (!(footprint_margin_m >= 0.0)) return "recognition.footprint_margin_m must be >= 0";
  if (!(min_insertion_m >= 0.0)) return "recognition.min_insertion_m must be >= 0";
  if (!(max_tilt_rad > 0.0 && max_tilt_rad < 1.6))
    return "recognition.max_tilt_rad must be in (0, 1.6)";
  if (!(drop_speed_m_s > 0.0)) return "recognition.drop_speed_m_s must be positive";
  if (!(regrasp_window_s >= 0.0)) return "recognition.regrasp_window_s must be >= 0";
  return {};
}

void RecognitionOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "support_tolerance_m", &support_tolerance_m,
        "largest gap between faces that still rests on a support (m)");
  r.Add(section, "footprint_margin_m", &footprint_margin_m,
        "how far the centre may overhang a supporting top face (m)");
  r.Add(section, "min_insertion_m", &min_insertion_m,
        "a peg this far below the container top is inserted (m)");
  r.Add(section, "max_tilt_rad", &max_tilt_rad, "an object tilted more than this is not upright");
  r.Add(section, "drop_speed_m_s", &drop_speed_m_s,
        "an unsupported release with the hand faster than this is a drop (m/s)");
  r.Add(section, "regrasp_window_s", &regrasp_window_s,
        "an unsupported release regrasped within this is a regrasp (s)");
}

Placement ClassifyPlacement(const RecognitionOptions& o, const scene::Scene& scene,
                            const scene::PoseMap& poses, const std::string& object,
                            const Eigen::Isometry3d& pose) {
  Placement best;
  const SceneObject& x = scene.Require(object, "recognition");
  auto pose_of = [&](const SceneObject& b) {
    auto it = poses.find(b.name);
    return it != poses.end() ? it->second : b.world_from_object;
  };
  if (x.shape != Shape::kSphere && scene::Tilt(pose) > o.max_tilt_rad) {
    best.upright = false;
    return best;
  }
  const double bottom = pose.translation().z() - x.HalfHeight();
  double best_gap = 1e300;
  auto consider = [&](TaskType type, const std::string& target, double z_f, double gap) {
    if (std::abs(gap) < best_gap) {
      best_gap = std::abs(gap);
      best.supported = true;
      best.type = type;
      best.target = target;
      best.z_f_m = z_f;
    }
  };
  for (const auto& b : scene.objects) {
    if (b.name == object || b.role == Role::kTable) continue;
    const Eigen::Isometry3d pb = pose_of(b);
    if (scene::Tilt(pb) > o.max_tilt_rad) continue;
    const Eigen::Vector3d local = pb.inverse() * pose.translation();
    const double top = pb.translation().z() + b.HalfHeight();
    if (b.shape == Shape::kContainer) {
      const double radial = std::hypot(local.x(), local.y());
      if (radial <= b.hole_radius_m && bottom < top - o.min_insertion_m &&
          bottom >= top - b.hole_depth_m - o.support_tolerance_m) {
        best.supported = true;
        best.type = TaskType::kPegInHole;
        best.target = b.name;
        best.z_f_m = top;
        return best;  // inside a hole: nothing else can hold it
      }
    }
    const Eigen::Vector2d half = b.HalfFootprint();
    bool over = false;
    if (b.shape == Shape::kBox || b.shape == Shape::kContainer) {
      over = std::abs(local.x()) <= half.x() + o.footprint_margin_m &&
             std::abs(local.y()) <= half.y() + o.footprint_margin_m;
    } else if (b.shape == Shape::kCylinder) {
      over = std::hypot(local.x(), local.y()) <= half.x() + o.footprint_margin_m;
    }
    const double gap = bottom - top;
    if (over && std::abs(gap) <= o.support_tolerance_m) {
      consider(TaskType::kPickAndPlaceOnObj, b.name, top, gap);
    }
  }
  const SceneObject& table = scene.Table();
  const Eigen::Vector3d on_table = table.world_from_object.inverse() * pose.translation();
  const Eigen::Vector2d half = table.HalfFootprint();
  const bool within = (half.x() <= 0 || std::abs(on_table.x()) <= half.x()) &&
                      (half.y() <= 0 || std::abs(on_table.y()) <= half.y());
  const double gap = bottom - scene.table_z_m();
  if (within && std::abs(gap) <= o.support_tolerance_m) {
    consider(TaskType::kPickAndPlaceOnTable, "", scene.table_z_m(), gap);
  }
  return best;
}

RecognitionResult RecogniseTasks(const RecognitionOptions& options,
                                 const DemonstrationEvents& demo) {
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  const scene::Scene& scene = demo.scene;
  (void)scene.Table();  // a scene without a table cannot be interpreted
  std::vector<const session::Event*> events;
  int64_t last_t = std::numeric_limits<int64_t>::min();
  for (size_t i = 0; i < demo.events.size(); ++i) {
    const auto& e = demo.events[i];
    if (e.kind != "grasp" && e.kind != "release") continue;
    const std::string where =
        fmt::format("event {} ({} at t = {:.3f} s)", i + 1, e.kind, NsToSeconds(e.t_ns));
    if (e.t_ns < last_t) Fail("{}: events are not in time order", where);
    last_t = e.t_ns;
    const SceneObject& o = scene.Require(e.object, where);
    if (!o.movable())
      Fail("{}: object '{}' has role {}, not graspable", where, e.object, scene::RoleName(o.role));
    events.push_back(&e);
  }
  const PoseTimeline timeline(demo.poses);
  scene::PoseMap current;
  for (const auto& o : scene.objects) current[o.name] = o.world_from_object;

  RecognitionResult result;
  std::string held;
  bool chain_open = false;  // an unsupported release waiting for its regrasp
  HighLevelTask pending;
  for (size_t i = 0; i < events.size(); ++i) {
    const session::Event& e = *events[i];
    const std::string where =
        fmt::format("{} of '{}' at t = {:.3f} s", e.kind, e.object, NsToSeconds(e.t_ns));
    if (e.kind == "grasp") {
      if (!held.empty()) Fail("{}: '{}' is still held", where, held);
      held = e.object;
      if (chain_open && pending.object == e.object) {
        chain_open = false;  // regrasp continues the same operation
        continue;
      }
      chain_open = false;
      pending = HighLevelTask{};
      pending.object = e.object;
      pending.grasp_t_ns = e.t_ns;
      pending.pick_pose = timeline.At(e.object, e.t_ns, current[e.object]);
      continue;
    }
    if (held != e.object) {
      Fail("{}: the object is not held{}", where, held.empty() ? "" : " ('" + held + "' is)");
    }
    held.clear();
    const Eigen::Isometry3d pose = timeline.At(e.object, e.t_ns, current[e.object]);
    current[e.object] = pose;
    const Placement place = ClassifyPlacement(options, scene, current, e.object, pose);
    const double z = pose.translation().z();
    if (!place.upright) {
      result.issues.push_back({IssueKind::kNotUpright, e.object, e.t_ns,
                               fmt::format("{}: the object is tilted {:.0f} deg: no basic task can "
                                           "place it so",
                                           where, scene::Tilt(pose) * 180 / M_PI)});
      continue;
    }
    if (!place.supported) {
      const bool regrasp = i + 1 < events.size() && events[i + 1]->kind == "grasp" &&
                           events[i + 1]->object == e.object &&
                           NsToSeconds(events[i + 1]->t_ns - e.t_ns) <= options.regrasp_window_s;
      const double speed = HandSpeed(e);
      const double clearance = z - scene.Require(e.object, "").HalfHeight() - scene.table_z_m();
      if (regrasp) {
        chain_open = true;
        result.issues.push_back(
            {IssueKind::kRegrasped, e.object, e.t_ns,
             fmt::format("{}: released {:.3f} m above the table with no support "
                         "and regrasped {:.2f} s later: merged with the next "
                         "release",
                         where, clearance, NsToSeconds(events[i + 1]->t_ns - e.t_ns))});
      } else if (speed > options.drop_speed_m_s) {
        result.issues.push_back(
            {IssueKind::kDropped, e.object, e.t_ns,
             fmt::format("{}: let go while the hand moved at {:.2f} m/s, {:.3f} m "
                         "above the table",
                         where, speed, clearance)});
      } else {
        result.issues.push_back({IssueKind::kReleasedInMidAir, e.object, e.t_ns,
                                 fmt::format("{}: released {:.3f} m above the table, resting on "
                                             "nothing",
                                             where, clearance)});
      }
      continue;
    }
    HighLevelTask task = pending;
    task.type = place.type;
    task.target = place.target;
    task.release_t_ns = e.t_ns;
    task.place_pose = pose;
    task.z_f_m = place.z_f_m;
    if (!task.target.empty()) task.target_from_object = current[task.target].inverse() * pose;
    result.tasks.push_back(task);
  }
  if (!held.empty()) {
    result.issues.push_back({IssueKind::kStillHeld, held, last_t,
                             fmt::format("'{}' is still held when the demonstration ends", held)});
  }
  if (!result.issues.empty()) {
    result.status = RecognitionResult::Status::kIssues;
    result.message = fmt::format("{} operation(s) could not be interpreted", result.issues.size());
  }
  result.summary =
      fmt::format("{} tasks recognised, {} issue(s)", result.tasks.size(), result.issues.size());
  return result;
}

std::string_view ToString(RecognitionResult::Status status) {
  switch (status) {
    case RecognitionResult::Status::kComplete:
      return "complete";
    case RecognitionResult::Status::kIssues:
      return "issues";
  }
  return {};
}

}  // namespace pbdvr::task

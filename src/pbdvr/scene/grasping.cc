#include "pbdvr/scene/grasping.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"

namespace pbdvr::scene {
namespace {

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double WrapAngle(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

}  // namespace

std::string GraspOptions::Check() const {
  if (!(friction_coefficient > 0.0 && friction_coefficient < 10.0)) {
    return "grasp.friction_coefficient must be in (0, 10)";
  }
  if (min_fingers < 2 || min_fingers > 5) return "grasp.min_fingers must be 2..5";
  if (!(grasp_epsilon_m >= 0.0) || !(release_epsilon_m >= grasp_epsilon_m)) {
    return "grasp.release_epsilon_m must be >= grasp.grasp_epsilon_m >= 0";
  }
  if (!(snap_xy_m >= 0 && snap_gap_m >= 0 && snap_yaw_rad >= 0)) return "grasp.snap_* must be >= 0";
  if (!(speed_window_s > 0.0)) return "grasp.speed_window_s must be positive";
  return {};
}

void GraspOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "friction_coefficient", &friction_coefficient,
        "Coulomb friction coefficient mu of the friction-cone test");
  r.Add(section, "min_fingers", &min_fingers, "fingers needed to grasp, thumb included");
  r.Add(section, "grasp_epsilon_m", &grasp_epsilon_m, "contact distance that starts a grasp (m)");
  r.Add(section, "release_epsilon_m", &release_epsilon_m,
        "contact distance that keeps a grasp (m, hysteresis)");
  r.Add(section, "snap_fixture", &snap_fixture,
        "align a box released nearly on top of another on it (experiment 3)");
  r.Add(section, "snap_xy_m", &snap_xy_m, "snap: largest horizontal offset of the centres (m)");
  r.Add(section, "snap_gap_m", &snap_gap_m, "snap: largest gap between the faces (m)");
  r.Add(section, "snap_yaw_rad", &snap_yaw_rad, "snap: largest yaw difference (rad)");
  r.Add(section, "speed_window_s", &speed_window_s, "window of the hand speed at release (s)");
}

GraspCheck EvaluateGrasp(const std::vector<HandContact>& contacts, std::string_view object,
                         const GraspOptions& options, double epsilon_m) {
  GraspCheck check;
  // Contacts of this object within the epsilon, by finger (every phalanx of a finger counts).
  std::map<int, std::vector<const HandContact*>> by_finger;
  for (const auto& c : contacts) {
    if (c.object != object || c.finger < 0 || c.distance_m > epsilon_m) continue;
    by_finger[c.finger].push_back(&c);
  }
  const int kThumb = static_cast<int>(hand::Finger::kThumb);
  auto thumb = by_finger.find(kThumb);
  if (thumb == by_finger.end()) {
    check.reason = by_finger.empty() ? "no finger touches" : "the thumb does not touch";
    return check;
  }
  const double cone = std::atan(options.friction_coefficient);
  auto opposed = [cone](const HandContact& t, const HandContact& c) {
    const Eigen::Vector3d line = c.point_world - t.point_world;
    if (line.norm() < 1e-6) return false;
    const Eigen::Vector3d d = line.normalized();
    return Angle(d, -t.normal_world) <= cone && Angle(-d, -c.normal_world) <= cone;
  };
  std::vector<std::string> holding;
  std::string thumb_part;
  for (const auto& [finger, list] : by_finger) {
    if (finger == kThumb) continue;
    // A finger holds when one of its contacts is in force closure with one of the thumb's.
    bool found = false;
    for (const HandContact* t : thumb->second) {
      for (const HandContact* c : list) {
        if (!found && opposed(*t, *c)) {
          found = true;
          holding.push_back(c->hand_part);
          if (thumb_part.empty()) thumb_part = t->hand_part;
        }
      }
    }
  }
  if (static_cast<int>(holding.size()) + 1 < options.min_fingers) {
    check.reason = fmt::format("{} finger(s) in force closure with the thumb, {} needed",
                               holding.size(), options.min_fingers - 1);
    return check;
  }
  check.grasped = true;
  check.parts.push_back(thumb_part);
  check.parts.insert(check.parts.end(), holding.begin(), holding.end());
  return check;
}

Eigen::Isometry3d SnapOnTop(const GraspOptions& options, const Scene& scene, const PoseMap& poses,
                            const std::string& object, const Eigen::Isometry3d& released,
                            std::string* snapped_on) {
  const SceneObject& o = scene.Require(object, "snap fixture");
  if (o.shape != Shape::kBox) return released;
  const double bottom = released.translation().z() - o.HalfHeight();
  for (const auto& b : scene.objects) {
    if (b.name == object || b.shape != Shape::kBox) continue;
    auto it = poses.find(b.name);
    const Eigen::Isometry3d& pb = it != poses.end() ? it->second : b.world_from_object;
    if (Tilt(pb) > 0.05) continue;
    const double top = pb.translation().z() + b.HalfHeight();
    const double gap = bottom - top;
    const double xy = (released.translation() - pb.translation()).head<2>().norm();
    // Boxes are symmetric under quarter turns: compare yaws modulo 90 degrees.
    double dyaw = WrapAngle(Yaw(released) - Yaw(pb));
    dyaw = std::remainder(dyaw, M_PI / 2);
    if (gap > -options.snap_gap_m * 0.5 && gap < options.snap_gap_m && xy < options.snap_xy_m &&
        std::abs(dyaw) < options.snap_yaw_rad) {
      Eigen::Isometry3d snapped = pb;
      snapped.linear() =
          pb.linear() *
          Eigen::AngleAxisd(std::round((Yaw(released) - Yaw(pb) - dyaw) / (M_PI / 2)) * (M_PI / 2),
                            Eigen::Vector3d::UnitZ())
              .toRotationMatrix();
      snapped.translation().z() = top + o.HalfHeight();
      if (snapped_on) *snapped_on = b.name;
      return snapped;
    }
  }
  return released;
}

GraspingResult RunVirtualGrasping(const GraspOptions& options, const Scene& scene,
                                  const hand::HandModel& model,
                                  const std::vector<HandFrame>& frames) {
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  GraspingResult result;
  PoseMap poses;
  for (const auto& o : scene.objects) {
    if (o.role == Role::kTable) continue;
    poses[o.name] = o.world_from_object;
    if (!frames.empty()) result.poses.push_back({frames.front().t_ns, o.name, o.world_from_object});
  }
  ContactFinder finder(scene);
  ContactOptions contact_options;
  contact_options.collision_epsilon_m = options.release_epsilon_m;
  std::string held;
  // A released object cannot be grasped again until the fingers have left it: the snap
  // fixture moves it under the opening hand, which must not count as a new grasp.
  std::string released_last;
  Eigen::Isometry3d receiver_from_object = Eigen::Isometry3d::Identity();
  std::deque<std::pair<int64_t, Eigen::Vector3d>> recent;  // receiver positions for the speed
  int64_t last_t = std::numeric_limits<int64_t>::min();
  for (size_t i = 0; i < frames.size(); ++i) {
    const HandFrame& f = frames[i];
    if (f.t_ns < last_t)
      Fail("hand frames: time goes backwards at frame {} (t = {} ns)", i, f.t_ns);
    last_t = f.t_ns;
    recent.emplace_back(f.t_ns, f.world_from_receiver.translation());
    while (recent.size() > 2 &&
           f.t_ns - recent.front().first > static_cast<int64_t>(options.speed_window_s * 1e9)) {
      recent.pop_front();
    }
    const hand::HandPose hand = model.Pose(f.joints, f.world_from_receiver);
    if (!held.empty()) poses[held] = f.world_from_receiver * receiver_from_object;
    const auto contacts = finder.Find(hand, poses, contact_options);
    for (const auto& c : contacts) {
      if (c.distance_m <= options.grasp_epsilon_m) {
        result.contacts.push_back({f.t_ns, c.object, c.hand_part, c.point_world, c.normal_world});
      }
    }
    if (!held.empty()) {
      const GraspCheck hold = EvaluateGrasp(contacts, held, options, options.release_epsilon_m);
      if (hold.grasped) {
        result.poses.push_back({f.t_ns, held, poses[held]});
        continue;
      }
      double speed = 0.0;
      if (recent.size() >= 2 && recent.back().first > recent.front().first) {
        speed = (recent.back().second - recent.front().second).norm() /
                ((recent.back().first - recent.front().first) * 1e-9);
      }
      Json data = {{"hand_speed_m_s", speed}, {"reason", hold.reason}};
      Eigen::Isometry3d released = poses[held];
      if (options.snap_fixture) {
        std::string on;
        released = SnapOnTop(options, scene, poses, held, released, &on);
        if (!on.empty()) {
          data["snapped_on"] = on;
          ++result.snaps;
        }
      }
      poses[held] = released;
      result.poses.push_back({f.t_ns, held, released});
      result.events.push_back({f.t_ns, "release", held, data.dump()});
      released_last = held;
      held.clear();
      continue;
    }
    if (!released_last.empty() &&
        std::none_of(contacts.begin(), contacts.end(),
                     [&](const HandContact& c) { return c.object == released_last; })) {
      released_last.clear();
    }
    // Not holding: the object whose contacts pass the grasp test with the most fingers.
    std::string best;
    GraspCheck best_check;
    for (const auto& o : scene.objects) {
      if (!o.movable() || o.name == released_last) continue;
      GraspCheck g = EvaluateGrasp(contacts, o.name, options, options.grasp_epsilon_m);
      if (g.grasped && g.parts.size() > best_check.parts.size()) best = o.name, best_check = g;
    }
    if (best.empty()) continue;
    held = best;
    receiver_from_object = f.world_from_receiver.inverse() * poses[held];
    ++result.grasps;
    result.events.push_back({f.t_ns, "grasp", held, Json({{"parts", best_check.parts}}).dump()});
    result.poses.push_back({f.t_ns, held, poses[held]});
  }
  result.final_poses = poses;
  if (result.grasps == 0) {
    result.status = GraspingResult::Status::kNoGrasps;
    result.message = "no object was grasped";
  }
  int releases = 0;
  for (const auto& e : result.events) releases += e.kind == "release" ? 1 : 0;
  result.summary =
      fmt::format("{} frames, {} grasps, {} releases{}{}", frames.size(), result.grasps, releases,
                  held.empty() ? "" : fmt::format(", '{}' still held at the end", held),
                  result.snaps ? fmt::format(", {} snapped", result.snaps) : "");
  return result;
}

}  // namespace pbdvr::scene

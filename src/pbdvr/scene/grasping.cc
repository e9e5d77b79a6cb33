#include "pbdvr/scene/grasping.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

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
  if (!(grasp_confirm_s >= 0.0 && grasp_confirm_s < 10.0)) {
    return "grasp.grasp_confirm_s must be in [0, 10)";
  }
  if (!(release_confirm_s >= 0.0 && release_confirm_s < 10.0)) {
    return "grasp.release_confirm_s must be in [0, 10)";
  }
  if (!(return_after_release_s >= 0.0 && return_after_release_s < 3600.0)) {
    return "grasp.return_after_release_s must be in [0, 3600)";
  }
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
  r.Add(section, "grasp_confirm_s", &grasp_confirm_s,
        "the grasp condition must hold this long to start a grasp (s, debounce)");
  r.Add(section, "release_confirm_s", &release_confirm_s,
        "it must fail this long to release (s, debounce)");
  r.Add(section, "return_after_release_s", &return_after_release_s,
        "a released object goes back to its initial pose this long after (s, 0: never; the "
        "peg-in-hole workspace reset)");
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

namespace {

// The grasp state machine of RunVirtualGrasping, one frame at a time. Grasp and release are
// debounced: a grasp starts when the condition has held for grasp_confirm_s and a release
// happens when it has failed for release_confirm_s; both are dated at the first frame of that
// run, as if the decision had been taken then. While a grasp is being confirmed the object
// follows the hand tentatively (a hand that closes and lifts at once keeps its contacts), and
// goes back where it was if the run ends too soon; while a release is being confirmed it stays
// in the hand, and goes to where it was at the release's first frame once confirmed.
class GraspTracker {
 public:
  GraspTracker(const GraspOptions& options, const Scene& scene,
               const std::vector<HandFrame>& frames, GraspingResult* result)
      : o_(options), scene_(scene), frames_(frames), r_(*result) {}

  PoseMap& poses() { return poses_; }
  const PoseMap& poses() const { return poses_; }
  const std::string& held() const { return held_; }
  // Poses of r_.poses that no later frame takes back (a release being confirmed may).
  size_t settled() const { return failing_ ? fail_.poses_size : r_.poses.size(); }

  // The held object's pose at frame i (before its contacts are computed); an object whose
  // grasp is being confirmed follows the hand too.
  void Follow(size_t i) {
    ReturnReleased(i);
    if (!held_.empty()) {
      poses_[held_] = frames_[i].world_from_receiver * receiver_from_object_;
    } else if (!candidate_.empty()) {
      poses_[candidate_] = frames_[i].world_from_receiver * candidate_rfo_;
    }
  }

  // Frame i with its contacts (computed with the poses of poses()).
  void Step(size_t i, const std::vector<HandContact>& contacts, double hand_speed_m_s) {
    if (!held_.empty()) {
      Hold(i, contacts, hand_speed_m_s);
    } else {
      Seek(i, contacts);
    }
  }

  // End of the frames: a release waiting for confirmation happens (nothing regrasped).
  void Finish() {
    if (!held_.empty() && failing_) Release();
    if (!candidate_.empty()) poses_[candidate_] = candidate_pose_;  // never confirmed
  }

 private:
  int64_t T(size_t i) const { return frames_[i].t_ns; }
  bool Lasted(size_t first, size_t now, double seconds) const {
    return static_cast<double>(T(now) - T(first)) * 1e-9 >= seconds - 1e-12;
  }

  void Hold(size_t i, const std::vector<HandContact>& contacts, double speed) {
    const GraspCheck hold = EvaluateGrasp(contacts, held_, o_, o_.release_epsilon_m);
    if (hold.grasped) {
      failing_ = false;  // a flicker shorter than release_confirm_s: still held
    } else if (!failing_) {
      failing_ = true;
      fail_ = {i, poses_[held_], speed, hold.reason, r_.poses.size()};
    }
    if (failing_ && Lasted(fail_.frame, i, o_.release_confirm_s)) {
      Release();
      return;
    }
    r_.poses.push_back({T(i), held_, poses_[held_]});
  }

  void Release() {
    r_.poses.resize(fail_.poses_size);  // the frames after the hand let go were tentative
    Json data = {{"hand_speed_m_s", fail_.speed}, {"reason", fail_.reason}};
    Eigen::Isometry3d released = fail_.pose;
    if (o_.snap_fixture) {
      std::string on;
      released = SnapOnTop(o_, scene_, poses_, held_, released, &on);
      if (!on.empty()) {
        data["snapped_on"] = on;
        ++r_.snaps;
      }
    }
    poses_[held_] = released;
    r_.poses.push_back({T(fail_.frame), held_, released});
    r_.events.push_back({T(fail_.frame), "release", held_, data.dump()});
    released_last_ = held_;
    if (o_.return_after_release_s > 0) returning_[held_] = T(fail_.frame);
    held_.clear();
    failing_ = false;
  }

  // The workspace reset: objects released return_after_release_s ago go back where they began
  // (not one being grasped or confirmed as a candidate).
  void ReturnReleased(size_t i) {
    for (auto it = returning_.begin(); it != returning_.end();) {
      const bool busy = it->first == held_ || it->first == candidate_;
      if (busy) {
        it = returning_.erase(it);
        continue;
      }
      if (static_cast<double>(T(i) - it->second) * 1e-9 < o_.return_after_release_s - 1e-12) {
        ++it;
        continue;
      }
      const Eigen::Isometry3d start = scene_.Require(it->first, "return").world_from_object;
      poses_[it->first] = start;
      r_.poses.push_back({T(i), it->first, start});
      it = returning_.erase(it);
    }
  }

  void Seek(size_t i, const std::vector<HandContact>& contacts) {
    if (!released_last_.empty() &&
        std::none_of(contacts.begin(), contacts.end(),
                     [&](const HandContact& c) { return c.object == released_last_; })) {
      released_last_.clear();
    }
    if (!candidate_.empty()) {
      // Tentatively held since candidate_frame_ (it followed the hand): confirmed or dropped.
      if (EvaluateGrasp(contacts, candidate_, o_, o_.grasp_epsilon_m).grasped) {
        if (Lasted(candidate_frame_, i, o_.grasp_confirm_s)) Grasp(i);
        return;
      }
      poses_[candidate_] = candidate_pose_;  // too short: the object never moved
      candidate_.clear();
      return;
    }
    // The object whose contacts pass the grasp test with the most fingers.
    std::string best;
    GraspCheck best_check;
    for (const auto& o : scene_.objects) {
      if (!o.movable() || o.name == released_last_) continue;
      GraspCheck g = EvaluateGrasp(contacts, o.name, o_, o_.grasp_epsilon_m);
      if (g.grasped && g.parts.size() > best_check.parts.size()) best = o.name, best_check = g;
    }
    if (best.empty()) return;
    candidate_ = best;
    candidate_frame_ = i;
    candidate_parts_ = best_check.parts;
    candidate_pose_ = poses_[best];
    candidate_rfo_ = frames_[i].world_from_receiver.inverse() * candidate_pose_;
    if (Lasted(i, i, o_.grasp_confirm_s)) Grasp(i);
  }

  void Grasp(size_t now) {
    const size_t first = candidate_frame_;
    held_ = candidate_;
    candidate_.clear();
    receiver_from_object_ = candidate_rfo_;
    ++r_.grasps;
    r_.events.push_back({T(first), "grasp", held_, Json({{"parts", candidate_parts_}}).dump()});
    r_.poses.push_back({T(first), held_, candidate_pose_});
    // The frames while the grasp was being confirmed: the object moved with the hand.
    for (size_t k = first + 1; k <= now; ++k) {
      r_.poses.push_back({T(k), held_, frames_[k].world_from_receiver * receiver_from_object_});
    }
  }

  struct Failing {
    size_t frame = 0;  // first frame without the grasp condition
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the object's pose then
    double speed = 0;                                        // hand speed then (m/s)
    std::string reason;
    size_t poses_size = 0;  // result poses before that frame's
  };
  const GraspOptions& o_;
  const Scene& scene_;
  const std::vector<HandFrame>& frames_;
  GraspingResult& r_;
  PoseMap poses_;
  std::string held_;
  Eigen::Isometry3d receiver_from_object_ = Eigen::Isometry3d::Identity();
  bool failing_ = false;
  Failing fail_;
  std::string candidate_;  // object passing the grasp test since candidate_frame_
  size_t candidate_frame_ = 0;
  std::vector<std::string> candidate_parts_;
  Eigen::Isometry3d candidate_pose_ = Eigen::Isometry3d::Identity();  // its pose before
  Eigen::Isometry3d candidate_rfo_ = Eigen::Isometry3d::Identity();   // receiver_from_object
  // A released object cannot be grasped again until the fingers have left it: the snap
  // fixture moves it under the opening hand, which must not count as a new grasp.
  std::string released_last_;
  std::map<std::string, int64_t> returning_;  // released object -> release time (ns)
};

// Hand speed over the last speed_window_s (m/s), from the receiver positions.
class SpeedWindow {
 public:
  explicit SpeedWindow(double window_s) : window_ns_(static_cast<int64_t>(window_s * 1e9)) {}
  double Add(int64_t t_ns, const Eigen::Vector3d& p) {
    recent_.emplace_back(t_ns, p);
    while (recent_.size() > 2 && t_ns - recent_.front().first > window_ns_) recent_.pop_front();
    if (recent_.size() < 2 || recent_.back().first <= recent_.front().first) return 0.0;
    return (recent_.back().second - recent_.front().second).norm() /
           (static_cast<double>(recent_.back().first - recent_.front().first) * 1e-9);
  }

 private:
  int64_t window_ns_;
  std::deque<std::pair<int64_t, Eigen::Vector3d>> recent_;
};

}  // namespace

struct IncrementalGrasping::Impl {
  Impl(const GraspOptions& options, const Scene& scene, const hand::HandModel& model)
      : options(options),
        scene(scene),
        model(model),
        tracker(this->options, scene, frames, &result),
        finder(scene),
        speed(options.speed_window_s) {}
  GraspOptions options;
  const Scene& scene;
  const hand::HandModel& model;
  std::vector<HandFrame> frames;
  GraspingResult result;
  GraspTracker tracker;
  ContactFinder finder;
  ContactOptions contact_options;
  SpeedWindow speed;
  hand::HandPose hand_pose;
  std::vector<HandContact> contacts;
  int64_t last_t = std::numeric_limits<int64_t>::min();
  bool finished = false;
};

IncrementalGrasping::IncrementalGrasping(const GraspOptions& options, const Scene& scene,
                                         const hand::HandModel& model) {
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  impl_ = std::make_unique<Impl>(options, scene, model);
  impl_->contact_options.collision_epsilon_m = options.release_epsilon_m;
  for (const auto& o : scene.objects) {
    if (o.role == Role::kTable) continue;
    impl_->tracker.poses()[o.name] = o.world_from_object;
  }
}

IncrementalGrasping::~IncrementalGrasping() = default;

const hand::HandPose& IncrementalGrasping::Add(const HandFrame& f) {
  Impl& im = *impl_;
  if (im.finished) Fail("virtual grasping: a frame after the end");
  const size_t i = im.frames.size();
  if (f.t_ns < im.last_t)
    Fail("hand frames: time goes backwards at frame {} (t = {} ns)", i, f.t_ns);
  im.last_t = f.t_ns;
  if (i == 0) {
    for (const auto& o : im.scene.objects) {
      if (o.role != Role::kTable) im.result.poses.push_back({f.t_ns, o.name, o.world_from_object});
    }
  }
  im.frames.push_back(f);
  const double hand_speed = im.speed.Add(f.t_ns, f.world_from_receiver.translation());
  im.tracker.Follow(i);
  im.hand_pose = im.model.Pose(f.joints, f.world_from_receiver);
  im.contacts = im.finder.Find(im.hand_pose, im.tracker.poses(), im.contact_options);
  const auto& contacts = im.contacts;
  for (const auto& c : contacts) {
    if (c.distance_m <= im.options.grasp_epsilon_m) {
      im.result.contacts.push_back({f.t_ns, c.object, c.hand_part, c.point_world, c.normal_world});
    }
  }
  im.tracker.Step(i, contacts, hand_speed);
  return im.hand_pose;
}

const PoseMap& IncrementalGrasping::poses() const { return impl_->tracker.poses(); }
const std::string& IncrementalGrasping::held() const { return impl_->tracker.held(); }
const std::vector<session::Event>& IncrementalGrasping::events() const {
  return impl_->result.events;
}
const std::vector<HandContact>& IncrementalGrasping::contacts() const { return impl_->contacts; }
size_t IncrementalGrasping::settled_poses() const {
  return impl_->finished ? impl_->result.poses.size() : impl_->tracker.settled();
}
std::vector<session::ObjectPose> IncrementalGrasping::SettledPoses(size_t from) const {
  const auto& all = impl_->result.poses;
  const size_t end = settled_poses();
  if (from >= end) return {};
  return {all.begin() + static_cast<std::ptrdiff_t>(from),
          all.begin() + static_cast<std::ptrdiff_t>(end)};
}
size_t IncrementalGrasping::frames() const { return impl_->frames.size(); }

GraspingResult IncrementalGrasping::Finish() {
  Impl& im = *impl_;
  if (!im.finished) {
    im.tracker.Finish();
    im.finished = true;
  }
  GraspingResult result = im.result;
  result.final_poses = im.tracker.poses();
  if (result.grasps == 0) {
    result.status = GraspingResult::Status::kNoGrasps;
    result.message = "no object was grasped";
  }
  int releases = 0;
  for (const auto& e : result.events) releases += e.kind == "release" ? 1 : 0;
  const std::string& held = im.tracker.held();
  result.summary =
      fmt::format("{} frames, {} grasps, {} releases{}{}", im.frames.size(), result.grasps,
                  releases, held.empty() ? "" : fmt::format(", '{}' still held at the end", held),
                  result.snaps ? fmt::format(", {} snapped", result.snaps) : "");
  return result;
}

GraspingResult RunVirtualGrasping(const GraspOptions& options, const Scene& scene,
                                  const hand::HandModel& model,
                                  const std::vector<HandFrame>& frames) {
  IncrementalGrasping grasping(options, scene, model);
  for (const auto& f : frames) grasping.Add(f);
  return grasping.Finish();
}

std::string_view ToString(GraspingResult::Status status) {
  switch (status) {
    case GraspingResult::Status::kOk:
      return "ok";
    case GraspingResult::Status::kNoGrasps:
      return "no_grasps";
  }
  return {};
}

}  // namespace pbdvr::scene

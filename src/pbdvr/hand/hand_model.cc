#include "pbdvr/hand/hand_model.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/options.h"

namespace pbdvr::hand {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d Translation(const Vector3d& t) {
  Isometry3d m = Isometry3d::Identity();
  m.translation() = t;
  return m;
}
Isometry3d RotX(double a) { return Isometry3d(AngleAxisd(a, Vector3d::UnitX())); }
Isometry3d RotY(double a) { return Isometry3d(AngleAxisd(a, Vector3d::UnitY())); }
Isometry3d RotZ(double a) { return Isometry3d(AngleAxisd(a, Vector3d::UnitZ())); }

double CoupledDistal(double pip, DistalCoupling coupling) {
  // PROTOCOLS.md: DIP = 0.32 PIP^2 + 0.17 PIP (rad); "linear" is the classic DIP = 2/3 PIP.
  if (coupling == DistalCoupling::kLinear) return 2.0 / 3.0 * pip;
  return 0.32 * pip * pip + 0.17 * pip;
}

}  // namespace

std::string_view FingerName(Finger finger) {
  static constexpr std::string_view kNames[] = {"thumb", "index", "middle", "ring", "pinky"};
  return kNames[static_cast<int>(finger)];
}

std::string PartName(Finger finger, int phalanx) {
  static constexpr std::string_view kPhalanx[] = {"proximal", "middle", "distal"};
  return fmt::format("{}_{}", FingerName(finger), kPhalanx[phalanx]);
}

std::string HandModelOptions::Check() const {
  if (!(scale > 0.2 && scale < 5.0)) return "hand.scale must be in (0.2, 5)";
  if (ToString(distal_coupling).empty()) {
    return "hand.distal_coupling must be 'quadratic' or 'linear'";
  }
  if (!std::isfinite(receiver_x_m) || !std::isfinite(receiver_y_m) ||
      !std::isfinite(receiver_z_m)) {
    return "hand.receiver_* must be finite";
  }
  return {};
}

void HandModelOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "scale", &scale, "per-subject scale of every hand length (1 = reference hand)");
  r.AddEnum(section, "distal_coupling", &distal_coupling, kDistalCouplingNames,
            "18-sensor gloves: distal joint from the PIP angle");
  r.Add(section, "receiver_x_m", &receiver_x_m,
        "tracker receiver position in the palm frame, x (m)");
  r.Add(section, "receiver_y_m", &receiver_y_m,
        "tracker receiver position in the palm frame, y (m)");
  r.Add(section, "receiver_z_m", &receiver_z_m,
        "tracker receiver position in the palm frame, z (m)");
}

HandJoints JointsFromGlove(const std::vector<double>& a, const HandModelOptions& options,
                           std::string_view where) {
  if (a.size() != 22 && a.size() != 18) {
    Fail("{}: expected 22 or 18 glove angles, got {}", where, a.size());
  }
  for (size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i])) Fail("{}: glove angle {} is not finite", where, i);
  }
  HandJoints j;
  j.thumb_rotation = a[0];
  j.thumb_mcp = a[1];
  j.thumb_ip = a[2];
  j.thumb_abduction = a[3];
  if (a.size() == 22) {
    for (int k = 0; k < 3; ++k) {
      j.flexion[0][k] = a[4 + k];
      j.flexion[1][k] = a[7 + k];
      j.flexion[2][k] = a[11 + k];
      j.flexion[3][k] = a[15 + k];
    }
    j.middle_index_abduction = a[10];
    j.ring_middle_abduction = a[14];
    j.pinky_ring_abduction = a[18];
    j.palm_arch = a[19];
    j.wrist_pitch = a[20];
    j.wrist_yaw = a[21];
  } else {
    const int mcp[4] = {4, 6, 9, 12};
    for (int f = 0; f < 4; ++f) {
      j.flexion[f][0] = a[mcp[f]];
      j.flexion[f][1] = a[mcp[f] + 1];
      j.flexion[f][2] = CoupledDistal(a[mcp[f] + 1], options.distal_coupling);
    }
    j.middle_index_abduction = a[8];
    j.ring_middle_abduction = a[11];
    j.pinky_ring_abduction = a[14];
    j.palm_arch = a[15];
    j.wrist_pitch = a[16];
    j.wrist_yaw = a[17];
  }
  return j;
}

std::vector<double> GloveFromJoints(const HandJoints& j) {
  std::vector<double> a(22, 0.0);
  a[0] = j.thumb_rotation;
  a[1] = j.thumb_mcp;
  a[2] = j.thumb_ip;
  a[3] = j.thumb_abduction;
  for (int k = 0; k < 3; ++k) {
    a[4 + k] = j.flexion[0][k];
    a[7 + k] = j.flexion[1][k];
    a[11 + k] = j.flexion[2][k];
    a[15 + k] = j.flexion[3][k];
  }
  a[10] = j.middle_index_abduction;
  a[14] = j.ring_middle_abduction;
  a[18] = j.pinky_ring_abduction;
  a[19] = j.palm_arch;
  a[20] = j.wrist_pitch;
  a[21] = j.wrist_yaw;
  return a;
}

const HandSegment* HandPose::Find(std::string_view name) const {
  for (const auto& s : segments) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

HandModel::HandModel(HandModelOptions options) : options_(std::move(options)) {
  if (auto why = options_.Check(); !why.empty()) throw Error(why);
}

Isometry3d HandModel::receiver_from_palm() const {
  // The receiver sits on the back of the palm; its offset scales with the hand.
  return Translation(-options_.scale *
                     Vector3d(options_.receiver_x_m, options_.receiver_y_m, options_.receiver_z_m));
}

HandPose HandModel::PoseInPalm(const HandJoints& j) const {
  const double s = options_.scale;
  HandPose pose;
  HandSegment palm;
  palm.name = "palm";
  palm.box_size_m = s * dims_.palm_size_m;
  palm.length_m = palm.box_size_m.x();
  palm.world_from_segment = Translation(Vector3d(0.5 * palm.box_size_m.x(), 0.0, 0.0));
  pose.segments.push_back(palm);

  for (int f = 0; f < kNumFingers; ++f) {
    Isometry3d chain = Translation(s * dims_.base_m[f]);
    // Joint angles of the three phalanges: flexion about the phalanx's own y axis.
    double flex[3];
    if (f == 0) {
      // CMC: yaw in the palm plane (rest + abduction), then the opposition roll about the
      // metacarpal axis, which turns the flexion axis of the MCP and IP joints across the palm.
      chain = chain * RotZ(dims_.thumb_rest_yaw_rad + j.thumb_abduction) * RotX(-j.thumb_rotation);
      flex[0] = 0.0;
      flex[1] = j.thumb_mcp;
      flex[2] = j.thumb_ip;
    } else {
      double spread = 0.0;  // positive towards the thumb (+y)
      double roll = 0.0;
      if (f == 1) spread = j.middle_index_abduction;
      if (f == 3) spread = -j.ring_middle_abduction, roll = -0.5 * j.palm_arch;
      if (f == 4) spread = -(j.ring_middle_abduction + j.pinky_ring_abduction), roll = -j.palm_arch;
      chain = chain * RotX(roll) * RotZ(spread);
      for (int k = 0; k < 3; ++k) flex[k] = j.flexion[f - 1][k];
    }
    for (int k = 0; k < kNumPhalanges; ++k) {
      chain = chain * RotY(flex[k]);
      HandSegment seg;
      seg.finger = f;
      seg.phalanx = k;
      seg.name = PartName(static_cast<Finger>(f), k);
      seg.length_m = s * dims_.phalanx_length_m[f][k];
      seg.radius_m = s * dims_.radius_m[f];
      seg.world_from_segment = chain;
      pose.segments.push_back(seg);
      chain = chain * Translation(Vector3d(seg.length_m, 0.0, 0.0));
    }
    pose.world_from_fingertip[f] = chain;
  }
  return pose;
}

HandPose HandModel::Pose(const HandJoints& joints, const Isometry3d& world_from_receiver) const {
  HandPose pose = PoseInPalm(joints);
  const Isometry3d world_from_palm = world_from_receiver * receiver_from_palm();
  pose.world_from_palm = world_from_palm;
  for (auto& seg : pose.segments) seg.world_from_segment = world_from_palm * seg.world_from_segment;
  for (auto& tip : pose.world_from_fingertip) tip = world_from_palm * tip;
  return pose;
}

}  // namespace pbdvr::hand

#pragma once
// Kinematic hand model (thesis section 2.2.1): a palm and five fingers of three phalanges each,
// driven by the CyberGlove joint angles (22 sensors, or 18 with the distal joints of the four
// fingers coupled to the proximal interphalangeal ones). Segment lengths, the palm layout and the
// receiver mount are documented in datasets/README.md ("Hand model").
//
// Frames: the palm frame has its origin at the wrist centre on the palm mid-plane, x towards the
// middle finger, y towards the thumb (right hand) and z out of the back of the hand, so finger
// flexion (a positive rotation about a phalanx's y axis) curls the finger towards -z, the palmar
// side. Each phalanx frame sits at its proximal joint with x along the phalanx. A phalanx pose in
// the world follows eq. 2.4:
//   world_from_segment(t) = world_from_transmitter * transmitter_from_receiver(t)
//                           * receiver_from_palm * palm_from_1(t) * 1_from_2(t) * ...

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/core/enum_names.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::hand {

enum class Finger { kThumb = 0, kIndex, kMiddle, kRing, kPinky };
inline constexpr int kNumFingers = 5;
inline constexpr int kNumPhalanges =
    3;  // proximal, middle, distal (thumb: metacarpal, proximal, distal)

std::string_view FingerName(Finger finger);  // "thumb", "index", ...
// Part names used in contacts: "palm", "thumb_proximal", "index_middle", "pinky_distal"...
std::string PartName(Finger finger, int phalanx);

// Joint angles of the model (rad), decoded from one glove record.
struct HandJoints {
  double thumb_rotation = 0.0;   // opposition roll of the thumb metacarpal about its own axis
  double thumb_abduction = 0.0;  // thumb metacarpal yaw in the palm plane, away from the index
  double thumb_mcp = 0.0;        // flexion of the thumb proximal phalanx
  double thumb_ip = 0.0;         // flexion of the thumb distal phalanx
  // Flexion [finger-1][joint] for index, middle, ring, pinky: MCP, PIP, DIP.
  std::array<std::array<double, 3>, 4> flexion{};
  double middle_index_abduction = 0.0;  // spread between index and middle
  double ring_middle_abduction = 0.0;
  double pinky_ring_abduction = 0.0;
  double palm_arch = 0.0;    // cupping of the palm: rolls the ring (half) and pinky (full) bases
  double wrist_pitch = 0.0;  // kept, not used: the receiver is mounted on the back of the palm
  double wrist_yaw = 0.0;
};

// 18-sensor gloves: the DIP angle from the PIP angle (PROTOCOLS.md): DIP = 0.32 PIP^2 + 0.17 PIP
// (rad), or the classic DIP = 2/3 PIP.
enum class DistalCoupling { kQuadratic, kLinear };
inline constexpr EnumName<DistalCoupling> kDistalCouplingNames[] = {
    {DistalCoupling::kQuadratic, "quadratic"}, {DistalCoupling::kLinear, "linear"}};
// The coupling's option name ("quadratic", "linear"); empty for a value outside the enum.
inline std::string_view ToString(DistalCoupling c) { return NameOf(c, kDistalCouplingNames); }

struct HandModelOptions {
  double scale = 1.0;  // per-subject scale of every length (1 = reference hand)
  DistalCoupling distal_coupling = DistalCoupling::kQuadratic;
  // Receiver mount: position of the tracker receiver in the palm frame (axes aligned with it).
  double receiver_x_m = 0.05;
  double receiver_y_m = 0.0;
  double receiver_z_m = 0.025;

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// One glove record -> joint angles. Accepts 22 or 18 angles (sensor order of PROTOCOLS.md);
// throws pbdvr::Error on another count or a non-finite angle (`where` names the record).
HandJoints JointsFromGlove(const std::vector<double>& angles_rad, const HandModelOptions& options,
                           std::string_view where = "glove sample");
// The inverse for a 22-sensor glove (synthetic data): joint angles -> sensor values.
std::vector<double> GloveFromJoints(const HandJoints& joints);

// A capsule along a phalanx (segment frame x from 0 to length_m) or the palm box.
struct HandSegment {
  std::string name;
  int finger = -1;   // Finger as int, -1 for the palm
  int phalanx = -1;  // 0 proximal, 1 middle, 2 distal; -1 for the palm
  Eigen::Isometry3d world_from_segment = Eigen::Isometry3d::Identity();
  double length_m = 0.0;  // capsule: segment length; palm: box size along x
  double radius_m = 0.0;  // capsule radius; palm: unused
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // palm only: box centred in its frame
  bool is_capsule() const { return finger >= 0; }
};

struct HandPose {
  Eigen::Isometry3d world_from_palm = Eigen::Isometry3d::Identity();
  std::vector<HandSegment> segments;  // palm first, then finger by finger, proximal to distal
  std::array<Eigen::Isometry3d, kNumFingers> world_from_fingertip;
  const HandSegment* Find(std::string_view name) const;
};

// Reference dimensions (scale 1), metres; documented in datasets/README.md.
struct HandDimensions {
  Eigen::Vector3d palm_size_m{0.095, 0.085, 0.03};
  std::array<std::array<double, 3>, kNumFingers> phalanx_length_m{{{0.046, 0.033, 0.026},
                                                                   {0.045, 0.026, 0.020},
                                                                   {0.049, 0.031, 0.022},
                                                                   {0.045, 0.029, 0.021},
                                                                   {0.035, 0.020, 0.019}}};
  std::array<double, kNumFingers> radius_m{0.010, 0.009, 0.009, 0.0085, 0.008};
  // Base joint of each finger in the palm frame (thumb: CMC; others: MCP).
  std::array<Eigen::Vector3d, kNumFingers> base_m{
      Eigen::Vector3d(0.025, 0.025, -0.010), Eigen::Vector3d(0.090, 0.030, 0.0),
      Eigen::Vector3d(0.095, 0.010, 0.0), Eigen::Vector3d(0.090, -0.010, 0.0),
      Eigen::Vector3d(0.082, -0.030, 0.0)};
  double thumb_rest_yaw_rad = 0.7853981633974483;  // thumb metacarpal 45 deg from the palm x axis
};

class HandModel {
 public:
  explicit HandModel(HandModelOptions options = {});
  const HandModelOptions& options() const { return options_; }
  const HandDimensions& reference() const { return dims_; }

  Eigen::Isometry3d receiver_from_palm() const;
  // Segment poses in the world for a receiver pose world_from_receiver
  // (= world_from_transmitter * transmitter_from_receiver(t)).
  HandPose Pose(const HandJoints& joints, const Eigen::Isometry3d& world_from_receiver) const;
  // Same in the palm frame (world_from_receiver * receiver_from_palm = identity).
  HandPose PoseInPalm(const HandJoints& joints) const;

 private:
  HandModelOptions options_;
  HandDimensions dims_;
};

}  // namespace pbdvr::hand

#pragma once
// Contacts between the hand and the scene objects (thesis 2.2.4.4): a hand segment and an object
// are in contact when their distance is within a collision epsilon; each contact carries the
// witness point on the object, the outward surface normal of the object there and the signed
// distance (negative when penetrating).

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "pbdvr/hand/hand_model.h"
#include "pbdvr/scene/geometry.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::scene {

struct ContactOptions {
  double collision_epsilon_m = 0.004;  // a hand segment this close to an object touches it

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct HandContact {
  std::string object;
  std::string hand_part;  // "thumb_distal", "palm", ...
  int finger = -1;        // hand::Finger as int, -1 for the palm
  int phalanx = -1;
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();       // witness point on the object
  Eigen::Vector3d hand_point_world = Eigen::Vector3d::Zero();  // witness point on the hand
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();     // outward normal of the object
  double distance_m = 0.0;
};

// Object poses by name (world_from_object); objects missing from the map are at their initial
// pose.
using PoseMap = std::map<std::string, Eigen::Isometry3d>;

// Contacts of every hand segment with every object of the scene except the table, sorted by
// object then hand part. The scene's parts are built once.
class ContactFinder {
 public:
  explicit ContactFinder(const Scene& scene);
  std::vector<HandContact> Find(const hand::HandPose& hand, const PoseMap& poses,
                                const ContactOptions& options,
                                std::string_view only_object = {}) const;

 private:
  struct ObjectParts {
    const SceneObject* object;
    std::vector<ConvexPart> parts;
  };
  std::vector<ObjectParts> objects_;
};

}  // namespace pbdvr::scene

#include "pbdvr/scene/contacts.h"

#include <algorithm>
#include <cmath>

#include "pbdvr/core/options.h"

namespace pbdvr::scene {

std::string ContactOptions::Check() const {
  if (!(collision_epsilon_m >= 0.0 && collision_epsilon_m < 0.1)) {
    return "contact.collision_epsilon_m must be in [0, 0.1)";
  }
  return {};
}

void ContactOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "collision_epsilon_m", &collision_epsilon_m,
        "a hand segment this close to an object touches it (m)");
}

ContactFinder::ContactFinder(const Scene& scene) {
  for (const auto& o : scene.objects) {
    if (o.role == Role::kTable) continue;
    objects_.push_back({&o, ConvexParts(o)});
  }
}

std::vector<HandContact> ContactFinder::Find(const hand::HandPose& hand, const PoseMap& poses,
                                             const ContactOptions& options,
                                             std::string_view only_object) const {
  std::vector<HandContact> out;
  std::vector<ConvexPart> segments;
  for (const auto& s : hand.segments) segments.push_back(HandSegmentPart(s));
  for (const auto& op : objects_) {
    if (!only_object.empty() && op.object->name != only_object) continue;
    auto it = poses.find(op.object->name);
    const Eigen::Isometry3d world_from_object =
        it != poses.end() ? it->second : op.object->world_from_object;
    for (size_t si = 0; si < segments.size(); ++si) {
      // The nearest part of the object to this segment.
      bool found = false;
      HandContact best;
      for (const auto& part : op.parts) {
        const Eigen::Isometry3d world_from_part = world_from_object * part.object_from_part;
        if (BoundingDistance(segments[si], segments[si].object_from_part, part, world_from_part) >
            options.collision_epsilon_m) {
          continue;
        }
        const PartDistance d =
            Distance(part, world_from_part, segments[si], segments[si].object_from_part);
        if (d.distance_m > options.collision_epsilon_m) continue;
        if (found && d.distance_m >= best.distance_m) continue;
        found = true;
        best.distance_m = d.distance_m;
        best.point_world = d.point_a;
        best.hand_point_world = d.point_b;
        const Eigen::Vector3d local = world_from_part.inverse() * d.point_a;
        best.normal_world = world_from_part.linear() * SurfaceNormal(part, local);
      }
      if (!found) continue;
      const auto& seg = hand.segments[si];
      best.object = op.object->name;
      best.hand_part = seg.name;
      best.finger = seg.finger;
      best.phalanx = seg.phalanx;
      out.push_back(best);
    }
  }
  return out;
}

}  // namespace pbdvr::scene

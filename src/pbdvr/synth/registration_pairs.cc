// `pbdvr synth registration-pairs --from SESSION`: the point pairs an experimenter would take to
// register the tracker of that session (thesis 3.1: the Polhemus frame matched with the virtual
// environment): the receiver held on 8 marked points around the scene's objects, each read by
// the FASTRAK with its static accuracy. `pbdvr calibrate registration` on the pairs recovers
// the session's world_from_transmitter to about a millimetre, which is what a rehearsal of the
// capture flow with the emulators needs (the replayed tracker keeps the session's transmitter
// frame).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::synth {
namespace {

// FASTRAK static accuracy: 0.03 in (0.76 mm) RMS position (Polhemus specification).
constexpr double kFastrakPositionSigmaM = 0.00076;
// Margin around the objects' bounding box where the points are marked (m).
constexpr double kMarginM = 0.10;

// The 8 corners of the objects' bounding box grown by kMarginM, raised off the table by at
// least 0.1 m so that the box is never flat (points must not be coplanar for a good fit).
std::vector<Eigen::Vector3d> MarkedPoints(const std::vector<session::ObjectInfo>& objects) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& o : objects) {
    lo = lo.cwiseMin(o.initial_pose.translation());
    hi = hi.cwiseMax(o.initial_pose.translation());
  }
  if (objects.empty()) lo = hi = Eigen::Vector3d::Zero();
  lo.array() -= kMarginM;
  hi.array() += kMarginM;
  hi.z() = std::max(hi.z(), lo.z() + 0.2);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 8; ++k) {
    points.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  return points;
}

std::string CheckRegistrationFrom(const GeneratorRequest& request) {
  return request.from.empty() ? "synth registration-pairs: --from SESSION is needed" : "";
}

std::string RegistrationPairs(const GeneratorRequest& request) {
  if (const std::string why = CheckRegistrationFrom(request); !why.empty()) throw Error(why);
  const session::SessionReader reader(request.from);
  const auto world_from_transmitter = reader.Transform("world", "transmitter");
  if (!world_from_transmitter) {
    Fail("{}: the session has no world_from_transmitter frame to measure", request.from);
  }
  const Eigen::Isometry3d transmitter_from_world = world_from_transmitter->inverse();
  Rng rng(request.random_seed);
  std::string csv = "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n";
  const auto points = MarkedPoints(reader.Objects());
  for (const auto& world : points) {
    Eigen::Vector3d reading = transmitter_from_world * world;
    for (int a = 0; a < 3; ++a) reading[a] += rng.Normal(0.0, kFastrakPositionSigmaM);
    csv += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", reading.x(), reading.y(),
                       reading.z(), world.x(), world.y(), world.z());
  }
  WriteFileAtomic(request.out, csv);
  return fmt::format("{} point pairs of {}'s tracker registration -> {}", points.size(),
                     request.from, request.out);
}

}  // namespace

std::vector<Generator> RegistrationGenerators() {
  Generator g;
  g.name = "registration-pairs";
  g.output_kind = "csv";
  g.description =
      "point pairs (tracker reading, known world point) that register --from SESSION's tracker "
      "(for pbdvr calibrate registration)";
  g.run = RegistrationPairs;
  g.check = CheckRegistrationFrom;
  g.needs_session = true;
  return {g};
}

}  // namespace pbdvr::synth

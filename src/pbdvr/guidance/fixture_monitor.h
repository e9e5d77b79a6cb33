#pragma once
// The virtual fixtures of thesis 6.3 as the demonstration environment runs them (`pbdvr capture
// --fixtures`, `pbdvr synth ch6-devices`): from the grasp/release events and object poses that
// virtual grasping decides, the events of a peg-in-hole task in the form `pbdvr fixtures
// trials` reads (datasets/README.md, "Fixture trials in a session"):
//   - one `trial_start` at the start, data {"experiment", "fixture", "alpha", "hole_radius_m"};
//   - `fixture_on` / `fixture_off` ({"type": fixture}) when the held peg's centre enters / leaves
//     the acceptability zone ||O - o|| < alpha (R_h - r) (horizontal plane, thesis 6.3.1), and a
//     `fixture_off` at the release when it was on; none for fixture "none";
// and, for the live page, each attempt (grasp to release of the peg) with its outcome. The rule
// is a function of the time-ordered records only (the peg is held from its grasp to its release,
// inclusive; at equal times a grasp comes before a pose and a pose before a release), so feeding
// them in any batches gives the same events as FixtureEvents over the whole result.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/guidance/peg_in_hole.h"
#include "pbdvr/session/session.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::guidance {

struct FixtureTaskOptions {
  std::string fixture = "none";  // the aid of this task: none, vibration, color, sound, a+b
  int experiment = 1;            // thesis experiment 1, 2 or 3
  double alpha = 0.0;            // zone factor; 0: 1 in experiment 1, 2 otherwise
  double hole_radius_m = 0.0;    // R_h; 0: the container's inner radius
  std::string peg_object;        // empty: the scene's only graspable object
  std::string container_object;  // empty: the scene's only container
  std::string Check() const;     // empty when valid
  // Every field but `fixture` (the command names it: `capture --fixtures FIXTURE`).
  void Describe(OptionRegistry& registry, std::string_view section);
  double Alpha() const { return alpha > 0 ? alpha : experiment == 1 ? 1.0 : 2.0; }
};

// What the monitor needs of the scene, resolved by the caller (the viewer from a scene).
struct FixtureTask {
  std::string fixture;  // canonical
  int experiment = 1;
  std::string peg;
  Eigen::Vector3d container_centre_m = Eigen::Vector3d::Zero();  // O
  PegInHoleGeometry geometry;
};

struct FixtureAttempt {
  int number = 0;          // 1, 2, ... in the task
  int64_t grasp_t_ns = 0;  // timer start (the virtual grasp)
  int64_t release_t_ns = 0;
  bool success = false;
  double time_s = 0.0;      // release - grasp
  double distance_m = 0.0;  // ||O - o|| in the horizontal plane at the release
};

// `task.fixture` must be canonical and the geometry valid (throws pbdvr::Error naming them).
FixtureTask MakeFixtureTask(const FixtureTaskOptions& options, std::string peg,
                            const Eigen::Vector3d& container_centre_m, double peg_radius_m,
                            double container_radius_m);

class FixtureMonitor {
 public:
  // start_t_ns dates the trial_start event.
  FixtureMonitor(FixtureTask task, int64_t start_t_ns);
  // The next settled records (each list in time order, all of them after the previous call's).
  void Add(const std::vector<session::Event>& events,
           const std::vector<session::ObjectPose>& poses);
  // Events decided so far (trial_start first); attempts finished so far.
  const std::vector<session::Event>& events() const { return events_; }
  const std::vector<FixtureAttempt>& attempts() const { return attempts_; }
  bool held() const { return grasp_t_ns_.has_value(); }
  bool in_zone() const { return on_; }               // the aid is on now
  double distance_m() const { return distance_m_; }  // of the peg's last pose, horizontal
  const FixtureTask& task() const { return task_; }

 private:
  void Pose(const session::ObjectPose& p);
  FixtureTask task_;
  std::vector<session::Event> events_;
  std::vector<FixtureAttempt> attempts_;
  std::optional<int64_t> grasp_t_ns_;
  bool on_ = false;
  double distance_m_ = 0.0;
  Eigen::Vector3d last_peg_m_ = Eigen::Vector3d::Zero();
};

// The same over a whole grasping result (the offline side).
std::vector<session::Event> FixtureEvents(const FixtureTask& task, int64_t start_t_ns,
                                          const std::vector<session::Event>& events,
                                          const std::vector<session::ObjectPose>& poses);

}  // namespace pbdvr::guidance

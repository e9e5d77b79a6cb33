#include "pbdvr/guidance/fixture_monitor.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"

namespace pbdvr::guidance {

std::string FixtureTaskOptions::Check() const {
  if (experiment < 1 || experiment > 3) return "fixtures.experiment must be 1, 2 or 3";
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) return "fixtures.alpha must be >= 0";
  if (!(hole_radius_m >= 0.0) || !std::isfinite(hole_radius_m))
    return "fixtures.hole_radius_m must be >= 0";
  try {
    (void)CanonicalFixture(fixture, "fixtures.fixture");
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

void FixtureTaskOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "experiment", &experiment, "thesis chapter 6 experiment (1, 2, 3)");
  r.Add(section, "alpha", &alpha, "acceptability zone factor (0: 1 in experiment 1, else 2)");
  r.Add(section, "hole_radius_m", &hole_radius_m,
        "inner radius R_h of the container (m, 0: the scene's)");
  r.Add(section, "peg_object", &peg_object, "peg object (empty: the only graspable one)");
  r.Add(section, "container_object", &container_object,
        "container object (empty: the only container)");
}

FixtureTask MakeFixtureTask(const FixtureTaskOptions& options, std::string peg,
                            const Eigen::Vector3d& container_centre_m, double peg_radius_m,
                            double container_radius_m) {
  if (const std::string why = options.Check(); !why.empty()) Fail("{}", why);
  FixtureTask t;
  t.fixture = CanonicalFixture(options.fixture, "fixtures.fixture");
  t.experiment = options.experiment;
  t.peg = std::move(peg);
  t.container_centre_m = container_centre_m;
  t.geometry = {peg_radius_m,
                options.hole_radius_m > 0 ? options.hole_radius_m : container_radius_m,
                options.Alpha()};
  if (const std::string why = t.geometry.Check(); !why.empty()) Fail("fixture task: {}", why);
  return t;
}

FixtureMonitor::FixtureMonitor(FixtureTask task, int64_t start_t_ns) : task_(std::move(task)) {
  const Json data = {{"experiment", task_.experiment},
                     {"fixture", task_.fixture},
                     {"alpha", task_.geometry.alpha},
                     {"hole_radius_m", task_.geometry.hole_radius_m}};
  events_.push_back({start_t_ns, "trial_start", "", data.dump()});
}

void FixtureMonitor::Pose(const session::ObjectPose& p) {
  if (p.object != task_.peg) return;
  last_peg_m_ = p.world_from_object.translation();
  distance_m_ = (last_peg_m_ - task_.container_centre_m).head<2>().norm();
  if (!grasp_t_ns_ || task_.fixture == "none") return;
  const bool inside = InsertionSucceeds(task_.geometry, task_.container_centre_m,
                                        p.world_from_object.translation());
  if (inside == on_) return;
  on_ = inside;
  events_.push_back(
      {p.t_ns, inside ? "fixture_on" : "fixture_off", "", Json({{"type", task_.fixture}}).dump()});
}

void FixtureMonitor::Add(const std::vector<session::Event>& events,
                         const std::vector<session::ObjectPose>& poses) {
  // Merged by (time, rank): grasp 0, pose 1, release 2.
  struct Item {
    int64_t t;
    int rank;
    const session::Event* e;
    const session::ObjectPose* p;
  };
  std::vector<Item> items;
  for (const auto& e : events) {
    if (e.object != task_.peg || (e.kind != "grasp" && e.kind != "release")) continue;
    items.push_back({e.t_ns, e.kind == "grasp" ? 0 : 2, &e, nullptr});
  }
  for (const auto& p : poses) items.push_back({p.t_ns, 1, nullptr, &p});
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return std::tie(a.t, a.rank) < std::tie(b.t, b.rank);
  });
  for (const Item& it : items) {
    if (it.p) {
      Pose(*it.p);
    } else if (it.e->kind == "grasp") {
      grasp_t_ns_ = it.t;
    } else if (grasp_t_ns_) {
      FixtureAttempt a;
      a.number = static_cast<int>(attempts_.size()) + 1;
      a.grasp_t_ns = *grasp_t_ns_;
      a.release_t_ns = it.t;
      a.time_s = static_cast<double>(it.t - *grasp_t_ns_) * 1e-9;
      a.distance_m = distance_m_;
      a.success = InsertionSucceeds(task_.geometry, task_.container_centre_m, last_peg_m_);
      attempts_.push_back(a);
      if (on_) {
        events_.push_back({it.t, "fixture_off", "", Json({{"type", task_.fixture}}).dump()});
        on_ = false;
      }
      grasp_t_ns_.reset();
    }
  }
}

std::vector<session::Event> FixtureEvents(const FixtureTask& task, int64_t start_t_ns,
                                          const std::vector<session::Event>& events,
                                          const std::vector<session::ObjectPose>& poses) {
  FixtureMonitor m(task, start_t_ns);
  m.Add(events, poses);
  return m.events();
}

}  // namespace pbdvr::guidance

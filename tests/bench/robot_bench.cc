// Speed of robot kinematics: FK, capsules, IK per waypoint warm-started from its neighbour, and
// IK along a whole 500-waypoint trajectory, for each arm.

#include <cmath>

#include <benchmark/benchmark.h>

#include "pbdvr/robot/arm/capsules.h"
#include "pbdvr/robot/arm/ik_trajectory.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/sim/simulate.h"

namespace {

using namespace pbdvr::robot;

const char* const kArms[] = {"puma560", "manus", "spider"};

// A tool-down circle each arm follows without flips (see tests/robot/arm/ik_test.cc).
std::vector<Eigen::Isometry3d> Circle(int arm, int n) {
  const Eigen::Vector3d centres[] = {{0.5, 0.0, 0.3}, {0.5, 0.0, 0.0}, {1.0, 0.0, 0.6}};
  const double radii[] = {0.15, 0.12, 0.3};
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / (n - 1);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = ToolDown().toRotationMatrix();
    t.translation() = centres[arm] + radii[arm] * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    poses.push_back(t);
  }
  return poses;
}

Eigen::VectorXd StartFor(const RobotModel& m, const Eigen::Isometry3d& pose) {
  IkOptions o;
  o.restarts = 30;
  return SolveIk(m, pose, m.Home(), o).q;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const RobotModel m = LoadRobotModel(kArms[state.range(0)]);
  const Eigen::VectorXd q = m.Home();
  for (auto _ : state) benchmark::DoNotOptimize(ForwardKinematics(m, q).translation().x());
  state.SetLabel(m.name);
}
BENCHMARK(BM_ForwardKinematics)->DenseRange(0, 2);

void BM_Jacobian(benchmark::State& state) {
  const RobotModel m = LoadRobotModel(kArms[state.range(0)]);
  const Eigen::VectorXd q = m.Home();
  for (auto _ : state) benchmark::DoNotOptimize(Jacobian(m, q)(0, 0));
  state.SetLabel(m.name);
}
BENCHMARK(BM_Jacobian)->DenseRange(0, 2);

void BM_RobotCapsules(benchmark::State& state) {
  const RobotModel m = LoadRobotModel(state.range(0) ? "puma560+barrett" : "puma560");
  const Eigen::VectorXd q = m.Home();
  for (auto _ : state) benchmark::DoNotOptimize(RobotCapsules(m, q, 0.5, 0.0).size());
  state.SetLabel(m.name);
}
BENCHMARK(BM_RobotCapsules)->Arg(0)->Arg(1);

// One waypoint of a 500-point circle, warm-started from the previous waypoint's solution.
void BM_IkPerWaypointWarm(benchmark::State& state) {
  const int arm = static_cast<int>(state.range(0));
  const RobotModel m = LoadRobotModel(kArms[arm]);
  const auto poses = Circle(arm, 500);
  IkTrajectoryOptions o;
  const auto solved = SolveIkTrajectory(m, poses, StartFor(m, poses[0]), o);
  IkOptions ik;
  ik.restarts = 0;
  size_t k = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SolveIk(m, poses[k], solved.q[k - 1], ik).iterations);
    k = k + 1 < poses.size() ? k + 1 : 1;
  }
  state.SetLabel(m.name);
}
BENCHMARK(BM_IkPerWaypointWarm)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// One pose from mid-range with the default restarts (a cold solve).
void BM_IkCold(benchmark::State& state) {
  const int arm = static_cast<int>(state.range(0));
  const RobotModel m = LoadRobotModel(kArms[arm]);
  const auto poses = Circle(arm, 50);
  IkOptions ik;
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SolveIk(m, poses[k], m.Home(), ik).iterations);
    k = (k + 1) % poses.size();
  }
  state.SetLabel(m.name);
}
BENCHMARK(BM_IkCold)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_IkTrajectory500(benchmark::State& state) {
  const int arm = static_cast<int>(state.range(0));
  const RobotModel m = LoadRobotModel(kArms[arm]);
  const auto poses = Circle(arm, 500);
  const Eigen::VectorXd start = StartFor(m, poses[0]);
  IkTrajectoryOptions o;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SolveIkTrajectory(m, poses, start, o).max_joint_step_rad);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(poses.size()));
  state.SetLabel(m.name);
}
BENCHMARK(BM_IkTrajectory500)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

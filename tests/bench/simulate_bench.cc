// Speed of the preview before execution: a 500-waypoint trajectory on the Puma 560 (with and
// without a scene), a hand-built ch3-like task program, and the collision repair.

#include <benchmark/benchmark.h>

#include "pbdvr/nurbs/fit.h"
#include "pbdvr/robot/repair/repair.h"
#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/robot/sim/simulate.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/synth/ch3_assembly.h"
#include "pbdvr/task/program.h"
#include "testing/repair_case.h"

namespace pbdvr::robot {
namespace {

using testing::BoxScene;

// A tool-down circle of 500 waypoints (centre (0.5, 0, 0.3) m, radius 0.15 m, 10 s).
std::vector<TimedPose> Circle() {
  std::vector<TimedPose> w;
  for (int k = 0; k < 500; ++k) {
    const double a = 2 * M_PI * k / 500;
    w.push_back({0.02 * k, Eigen::Vector3d(0.5 + 0.15 * std::cos(a), 0.15 * std::sin(a), 0.3),
                 std::nullopt});
  }
  return w;
}

void BM_SimulateTrajectory500(benchmark::State& state) {
  const RobotModel puma = LoadRobotModel("puma560");
  const auto w = Circle();
  const scene::Scene s = BoxScene();
  for (auto _ : state) {
    benchmark::DoNotOptimize(SimulateTrajectory({}, puma, w, state.range(0) ? &s : nullptr));
  }
  state.SetLabel(state.range(0) ? "with scene (table + box)" : "no scene");
}
BENCHMARK(BM_SimulateTrajectory500)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The ch3-exp1 layout with four pick-and-place tasks (red onto green, ... as the thesis's).
void BM_SimulateProgramCh3Exp1(benchmark::State& state) {
  const scene::Scene s = synth::Ch3Scene(1);
  std::vector<task::HighLevelTask> tasks;
  const char* names[] = {"red_box", "green_box", "blue_box", "yellow_box"};
  for (int i = 0; i < 3; ++i) {
    task::HighLevelTask t;
    t.type = task::TaskType::kPickAndPlaceOnObj;
    t.object = names[i];
    t.target = names[i + 1];
    t.target_from_object.translation() = Eigen::Vector3d(0, 0, 0.05 * (i + 1));
    tasks.push_back(t);
  }
  const TaskProgram p =
      ReadTaskProgram(task::ProgramToJson(task::GenerateProgram({}, tasks, {}, s)), "bench");
  const RobotModel puma = LoadRobotModel("puma560");
  size_t waypoints = 0;
  for (auto _ : state) {
    const auto r = SimulateProgram({}, {}, puma, p, s);
    waypoints = r.waypoints.size();
    benchmark::DoNotOptimize(r.passed);
  }
  state.SetLabel(std::to_string(p.tasks.size()) + " tasks, " + std::to_string(waypoints) +
                 " waypoints");
}
BENCHMARK(BM_SimulateProgramCh3Exp1)->Unit(benchmark::kMillisecond);

void BM_RepairThroughABox(benchmark::State& state) {
  const nurbs::Curve c = testing::PathThroughBox();
  const traj::TrajectoryExportOptions timing = testing::RepairTiming();
  const RobotModel puma = LoadRobotModel("puma560");
  const scene::Scene s = BoxScene();
  for (auto _ : state) {
    benchmark::DoNotOptimize(RepairTrajectory({}, {}, puma, c, timing, s));
  }
}
BENCHMARK(BM_RepairThroughABox)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pbdvr::robot

// Speed of mobile manipulation planning on datasets/maps/two_rooms.json (README "Benchmarks:
// mobile manipulation"): the whole Algorithm 2 plan for the ch3-mobile clicks (one replanned
// section per phase), navigation alone with and without a colliding section, and the map's
// base-pose validity check.

#include <benchmark/benchmark.h>

#include <string>

#include "pbdvr/robot/mobile/floor_map.h"
#include "pbdvr/robot/mobile/mobile_plan.h"

namespace {

using namespace pbdvr::robot;

MobilePlanInput TwoRooms() {
  MobilePlanInput in;
  in.map = ReadFloorMap("two_rooms");
  in.base = LoadMobileBase("nomad200");
  in.arm = LoadRobotModel("manus");
  // pbdvr synth ch3-mobile, seed 1.
  in.approach_via = {{1.0, 3.0}, {3.0, 2.6}, {4.4, 2.0}, {5.6, 2.0}, {7.0, 2.2}, {8.2, 2.2}};
  in.object = "blue_cube";
  in.release_via = {{7.371, 1.897}, {5.999, 2.874}, {3.87, 2.888}, {2.621, 1.795}, {1.797, 1.64}};
  in.release_table = "table_a1";
  return in;
}

void BM_PlanAlgorithm2(benchmark::State& state) {
  const MobilePlanInput in = TwoRooms();
  const MobilePlanOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(PlanMobileManipulation(o, in).passed);
}
BENCHMARK(BM_PlanAlgorithm2)->Unit(benchmark::kMillisecond);

// One phase: collision-free NURBS (range 0) or through the dividing wall (range 1: replanned).
void BM_Navigation(benchmark::State& state) {
  const MobilePlanInput in = TwoRooms();
  const MobilePlanOptions o;
  const std::vector<Eigen::Vector2d> via =
      state.range(0) ? std::vector<Eigen::Vector2d>{{3.0, 2.8}, {4.0, 3.0}, {6.0, 3.0}}
                     : std::vector<Eigen::Vector2d>{{3.0, 2.6}, {4.4, 2.0}, {5.6, 2.0}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        PlanNavigation(o, in.map, in.base, via, {7.0, 2.2, 0.0}, nullptr, 0.0, "n").poses.size());
  }
}
BENCHMARK(BM_Navigation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BasePositionFree(benchmark::State& state) {
  const FloorMap map = ReadFloorMap("two_rooms");
  double x = 0.5;
  for (auto _ : state) {
    x = x > 9.5 ? 0.5 : x + 0.01;
    benchmark::DoNotOptimize(IsBasePositionFree(map, {x, 2.0}, 0.25, 0.05));
  }
}
BENCHMARK(BM_BasePositionFree);

}  // namespace

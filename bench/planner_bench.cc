// The grid planner (navigation/grid_planner.h) on a building floor's occupancy grid: a ring
// corridor 2 m wide round a 40 m x 20 m block, seen all round, the goal on the far side.
#include <benchmark/benchmark.h>

#include <cmath>

#include "navigation/grid_planner.h"

namespace omninav {
namespace {

void wall(GridEvidence* e, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * e->cell_m())));
  for (int k = 0; k <= n; ++k) e->occupied(a + (b - a) * (double(k) / n));
}

// The ring corridor between the rectangles [0, 44] x [0, 24] and [2, 42] x [2, 22].
OccupancyGrid ring_floor() {
  OccupancyGrid grid;
  GridEvidence e(grid.cell_m());
  for (double s = 0.05; s < 2.0; s += 0.025) {
    e.free_ray({0.05, s}, {43.95, s});
    e.free_ray({0.05, 24 - s}, {43.95, 24 - s});
    e.free_ray({s, 0.05}, {s, 23.95});
    e.free_ray({44 - s, 0.05}, {44 - s, 23.95});
  }
  const Eigen::Vector2d outer[] = {{0, 0}, {44, 0}, {44, 24}, {0, 24}};
  const Eigen::Vector2d inner[] = {{2, 2}, {42, 2}, {42, 22}, {2, 22}};
  for (int i = 0; i < 4; ++i) {
    wall(&e, outer[i], outer[(i + 1) % 4]);
    wall(&e, inner[i], inner[(i + 1) % 4]);
  }
  for (int k = 0; k < 3; ++k) grid.add(e);  // seen three times
  return grid;
}

void BM_PlanAcrossABuildingFloor(benchmark::State& state) {
  const OccupancyGrid grid = ring_floor();
  PlannerWorkspace ws;
  for (auto _ : state) {
    auto plan = plan_on_grid(grid, {1, 1}, {43, 20}, 0.65, 0.25, GridPlannerOptions{}, &ws);
    state.counters["expanded"] = plan ? plan->expanded : -1;
    state.counters["length_m"] = plan ? plan->length_m : -1;
  }
}
BENCHMARK(BM_PlanAcrossABuildingFloor)->Unit(benchmark::kMillisecond);

void BM_PlanIntoTheUnknown(benchmark::State& state) {
  const OccupancyGrid grid = ring_floor();
  PlannerWorkspace ws;
  for (auto _ : state) {
    auto plan = plan_on_grid(grid, {1, 1}, {80, -30}, 0.65, 0.25, GridPlannerOptions{}, &ws);
    state.counters["expanded"] = plan ? plan->expanded : -1;
    state.counters["length_m"] = plan ? plan->length_m : -1;
  }
}
BENCHMARK(BM_PlanIntoTheUnknown)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace omninav

BENCHMARK_MAIN();

// Speed of plane reconstruction and the heading decision (target: at most 100 ms for one
// leg on the 2-core reference machine), and how the cost grows with the number of edge points
// (1k, 10k, 100k: synthetic points on the walls, floor boundaries and door frames of a corridor,
// seen from ten cameras along a 1.25 m leg).
//   ./build/release/bench/planes_bench
#include <benchmark/benchmark.h>

#include <random>

#include "navigation/heading_decision.h"
#include "planes/plane_reconstruction.h"

namespace {

struct Scene {
  std::vector<Eigen::Vector3d> points;  // first camera frame: x forward, z up, camera 1 m high
  std::vector<omninav::Rigid3d> cameras;
};

Scene make_scene(int n) {
  Scene s;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> along(-6.0, 8.0), height(-1.0, 1.0), pick(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < n; ++i) {
    const double side = pick(rng) < 0.5 ? -0.9 : 0.9;
    const double kind = pick(rng);
    Eigen::Vector3d p;
    if (kind < 0.6) {
      p = {along(rng), side, -1.0};  // floor-wall boundary
    } else {
      p = {std::round(along(rng) / 2.0) * 2.0, side, height(rng)};  // door-frame verticals
    }
    s.points.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  for (int k = 0; k < 10; ++k) {
    s.cameras.push_back({Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.25 * k / 9.0, 0.0, 0.0)});
  }
  return s;
}

void BM_ReconstructPlanes(benchmark::State& state) {
  const Scene scene = make_scene(static_cast<int>(state.range(0)));
  size_t kept = 0;
  for (auto _ : state) {
    const auto result = omninav::reconstruct_planes(scene.points, scene.cameras, {});
    kept = result.kept.size();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_ReconstructPlanes)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DecideHeading(benchmark::State& state) {
  const Scene scene = make_scene(static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector2d> floor;
  for (const auto& p : scene.points) floor.push_back(p.head<2>());
  for (auto _ : state)
    benchmark::DoNotOptimize(omninav::decide_heading(floor, {}, {}).heading_change_rad);
}
BENCHMARK(BM_DecideHeading)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

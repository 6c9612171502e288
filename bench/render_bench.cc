// Rendering speed: the default 800x800 image of corridor_20m at 4 samples per pixel, both cores.
// Target: at most 40 ms per image on the 2-core reference machine.
//   ./build/release/bench/render_bench
#include <benchmark/benchmark.h>

#include "camera/calibration.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace {

using omninav::Pose2;

void BM_RenderCorridor(benchmark::State& state) {
  const auto world = omninav::sim::load_world("corridor_20m");
  const auto calib = omninav::load_calibration("default");
  omninav::sim::RenderOptions options;
  options.samples_per_pixel = static_cast<int>(state.range(0));
  const omninav::sim::Renderer renderer(world, calib, options);
  Pose2 pose;
  pose.position_m = {0.0, 2.0};
  pose.heading_rad = M_PI / 2;
  uint64_t seed = 0;
  for (auto _ : state) {
    cv::Mat image = renderer.render(pose, seed++);
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["pixels"] = calib.camera.width_px() * calib.camera.height_px();
}
BENCHMARK(BM_RenderCorridor)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildRenderer(benchmark::State& state) {
  const auto world = omninav::sim::load_world("corridor_20m");
  const auto calib = omninav::load_calibration("default");
  for (auto _ : state) {
    omninav::sim::Renderer renderer(world, calib);
    benchmark::DoNotOptimize(&renderer);
  }
}
BENCHMARK(BM_BuildRenderer)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

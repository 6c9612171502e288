// Speed of the edge stage (target: at most 150 ms for a 10-image 800x800 leg on the
// 2-core reference machine), of planes plus decision on that leg (at most 100 ms), of the
// whole per-stop pipeline for reference, and a stop's latency with the leg streamed
// (BM_StopLatency; issue 15's target: 100 ms median, 150 ms worst).
//   ./build/release/bench/edges_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <string>

#include "edges/edge_points.h"
#include "motion/leg_motion.h"
#include "pipeline/process_leg.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace {

struct LegData {
  omninav::Calibration calib;
  std::vector<cv::Mat> images;
  std::vector<std::optional<omninav::Rigid3d>> poses;
};

const LegData& leg() {
  static const LegData data = [] {
    LegData d;
    d.calib = omninav::load_calibration("default");
    const auto world = omninav::sim::load_world("corridor_20m");
    const omninav::sim::Renderer renderer(world, d.calib);
    for (int k = 0; k < 10; ++k) {
      omninav::Pose2 pose;
      pose.position_m = {0.1, 6.0 + 1.25 * k / 9.0};
      pose.heading_rad = (90.0 + 0.05 * k) * M_PI / 180.0;
      d.images.push_back(renderer.render(pose, k));
    }
    const auto motion = omninav::estimate_leg_motion(d.images, d.calib.camera, 1.25, {});
    for (const auto& f : motion.frames) d.poses.push_back(f.cam0_from_camk);
    return d;
  }();
  return data;
}

void BM_MeasureEdges(benchmark::State& state) {
  const LegData& d = leg();
  size_t points = 0;
  for (auto _ : state) {
    const auto result = omninav::measure_edges(d.images, d.calib.camera, d.poses, {});
    points = result.points.size();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_MeasureEdges)->Unit(benchmark::kMillisecond)->UseRealTime();

// Issue 5 target: planes plus decision for one leg at most 100 ms.
void BM_PlanesAndDecision(benchmark::State& state) {
  const LegData& d = leg();
  const auto edges = omninav::measure_edges(d.images, d.calib.camera, d.poses, {});
  const omninav::PipelineOptions options;
  const auto points = omninav::plane_input_points(edges, d.calib, options);
  std::vector<omninav::Rigid3d> cameras;
  for (const auto& p : d.poses) {
    if (p) cameras.push_back(*p);
  }
  const omninav::Rigid3d robot_from_cam0 =
      d.calib.mount.robot_from_cam() * cameras.back().inverse();
  for (auto _ : state) {
    const auto planes = omninav::reconstruct_planes(points, cameras, options.planes);
    std::vector<Eigen::Vector2d> floor;
    for (int i : planes.support) floor.push_back((robot_from_cam0 * points[i]).head<2>());
    for (const auto& p : planes.samples) floor.push_back((robot_from_cam0 * p).head<2>());
    benchmark::DoNotOptimize(
        omninav::decide_heading(floor, {}, options.decision).heading_change_rad);
  }
  state.counters["points"] = static_cast<double>(points.size());
}
BENCHMARK(BM_PlanesAndDecision)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ProcessLeg(benchmark::State& state) {
  const LegData& d = leg();
  omninav::Leg input;
  input.images = d.images;
  input.odometry_m = omninav::equally_spaced_odometry(1.25, static_cast<int>(input.images.size()));
  for (auto _ : state) {
    const auto result = omninav::process_leg(input, d.calib, {}, {});
    benchmark::DoNotOptimize(result.edges.points.size());
  }
}
BENCHMARK(BM_ProcessLeg)->Unit(benchmark::kMillisecond)->UseRealTime();

// A stop's latency (issue 15): the first leg of a built-in world (ten images over 1.25 m from
// its start), fed to a LegStream image by image as the navigator does while driving; the time
// measured is finish(), from the last image to the decision. Counters: the work done during the
// leg (the images' checks, tracking and running motion, and the edges' following along it), the
// split of the latency by stage, and the edge pixels followed again after the leg.
void BM_StopLatency(benchmark::State& state, const char* world_name, const char* camera) {
  static std::map<std::string, omninav::Leg> legs;
  const omninav::Calibration calib = omninav::load_calibration(camera);
  omninav::Leg& input = legs[std::string(world_name) + " " + camera];
  if (input.images.empty()) {
    const auto world = omninav::sim::load_world(world_name);
    const omninav::sim::Renderer renderer(world, calib);
    for (int k = 0; k < 10; ++k) {
      omninav::Pose2 pose = world.start;
      pose.position_m += (1.25 * k / 9.0) * world.start.forward();
      input.images.push_back(renderer.render(pose, k));
    }
    input.odometry_m = omninav::equally_spaced_odometry(1.25, 10);
  }
  const omninav::RobotGeometry robot;
  const omninav::PipelineOptions options;
  omninav::LegResult result;
  for (auto _ : state) {
    omninav::LegStream stream(calib, robot, options);
    for (size_t k = 0; k < input.images.size(); ++k)
      stream.add(input.images[k], input.odometry_m[k]);
    const auto start = std::chrono::steady_clock::now();
    result = stream.finish(input);
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  state.counters["during_leg_ms"] = result.motion.tracking_ms + result.edges.during_leg_ms;
  state.counters["ransac_ms"] = result.motion.ransac_ms;
  state.counters["ba_ms"] = result.motion.bundle_adjustment_ms;
  state.counters["edges_ms"] = result.edges.ms;
  state.counters["refollowed"] = result.edges.refollowed;
  state.counters["planes_ms"] = result.planes_ms;
  state.counters["decision_ms"] = result.decision_ms;
  state.counters["motion_ok"] = result.motion.status == omninav::MotionStatus::kOk;
}
BENCHMARK_CAPTURE(BM_StopLatency, corridor_20m, "corridor_20m", "default")
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK_CAPTURE(BM_StopLatency, corner, "corner", "default")
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
// How the cost grows with the image: the default camera is 800 x 800.
BENCHMARK_CAPTURE(BM_StopLatency, corridor_20m_mei_1280x960, "corridor_20m", "mei_1280x960")
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

}  // namespace

BENCHMARK_MAIN();

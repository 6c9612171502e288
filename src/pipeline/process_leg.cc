#include "pipeline/process_leg.h"

#include <chrono>

#include "common/error.h"

namespace omninav {

void PipelineOptions::check() const {
  motion.check();
  edges.check();
  if (!(assumed_leg_length_m > 0.0)) {
    throw_input_error("pipeline options", 0, "assumed_leg_length_m", "must be > 0");
  }
}

LegResult process_leg(const Leg& leg, const Calibration& calib, const PipelineOptions& options) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  LegResult result;
  result.motion = estimate_leg_motion(leg.images, calib.camera, leg.distance_m, options.motion);
  if (result.motion.status == MotionStatus::kOk) {
    std::vector<std::optional<Rigid3d>> poses;
    for (const FrameMotion& f : result.motion.frames) poses.push_back(f.cam0_from_camk);
    // Without odometry the anchor frame is one unit from frame 0; assume a typical leg length for
    // the depth range searched.
    const double units_per_metre =
        result.motion.metric ? 1.0
                             : 1.0 / (options.assumed_leg_length_m * result.motion.anchor_frame /
                                      (leg.images.size() - 1));
    result.edges = measure_edges(leg.images, calib.camera, poses, options.edges, units_per_metre);
  }
  result.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace omninav

#include "pipeline/process_leg.h"

#include <chrono>

namespace omninav {

void PipelineOptions::check() const { motion.check(); }

LegResult process_leg(const Leg& leg, const Calibration& calib, const PipelineOptions& options) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  LegResult result;
  result.motion = estimate_leg_motion(leg.images, calib.camera, leg.distance_m, options.motion);
  result.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace omninav

#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "motion/leg_motion.h"

namespace omninav {

// One stop's worth of input: the images captured while advancing (in order), their names (for
// reports), and the odometry distance driven between the first and the last image, if known.
struct Leg {
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  std::optional<double> distance_m;
};

struct PipelineOptions {
  MotionOptions motion;

  void check() const;
};

struct LegResult {
  LegMotion motion;
  double total_ms = 0.0;
};

// The whole perception pipeline for one stop (camera motion now; edges, planes and the heading
// decision in later stages). `omninav process` and the closed loop both call this.
LegResult process_leg(const Leg& leg, const Calibration& calib, const PipelineOptions& options);

}  // namespace omninav

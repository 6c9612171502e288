#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "edges/edge_points.h"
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
  EdgeOptions edges;
  double assumed_leg_length_m = 1.25;  // scale of the depth search when no odometry is given

  void check() const;
};

struct LegResult {
  LegMotion motion;
  EdgeResult edges;  // empty unless the motion was estimated
  double total_ms = 0.0;
};

// The whole perception pipeline for one stop: camera motion, then 3-D edge points (planes and the
// heading decision join in later stages). `omninav process` and the closed loop both call this.
LegResult process_leg(const Leg& leg, const Calibration& calib, const PipelineOptions& options);

}  // namespace omninav

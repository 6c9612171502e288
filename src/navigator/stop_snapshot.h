#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/calibration.h"
#include "edges/floor_boundary.h"

namespace omninav {

struct LegResult;

// What a stop's last image showed, kept for the run's report
// (NavigatorOptions::keep_stop_snapshots): the image and, as pixels in it, what the stop measured
// there. Perception's own view, never truth.
struct StopSnapshot {
  cv::Mat image;  // grey: the leg's last image, or the last look's when the stop drove no leg
  std::vector<Eigen::Vector2d> tracks;          // the leg's feature tracks seen in it
  std::vector<Eigen::Vector2d> edge_points;     // the leg's 3-D edge points projected into it
  std::vector<Eigen::Vector2d> floor_boundary;  // the floor boundary's points (robot frame there)
};

// The view of `image` with its floor boundary `fb` (no leg's tracks or edge points).
StopSnapshot stop_snapshot(const cv::Mat& image, const FloorBoundary& fb, const Calibration& calib);

// Adds the leg's tracks seen in its last image and its edge points projected there (when the
// last frame's pose was estimated) to `snapshot`, the snapshot of that image.
void add_leg_to_snapshot(const LegResult& result, const Calibration& calib, StopSnapshot* snapshot);

}  // namespace omninav

#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/calibration.h"
#include "edges/floor_boundary.h"
#include "navigator/raised_edges.h"
#include "pipeline/process_leg.h"

namespace omninav {

// The early stop's watch over a leg's images (NavigatorOptions::early_stop), an extension to the
// papers: every image captured during the leg is looked at, and the leg ends early when the floor
// boundary seen in it (seen bins only: an obstacle's foot, not unseen floor) enters the swept path
// still ahead, or, with RaisedEdgeOptions::enabled, an edge above the floor that came nearer since
// the previous image where the pair before had put it too (raised_edges.h). One watch per leg.
class EarlyStopWatch {
 public:
  // `calib` and `pipeline` must outlive the watch.
  EarlyStopWatch(const Calibration& calib, const PipelineOptions& pipeline,
                 const RaisedEdgeOptions& raised, double half_width_m, double radius_m);

  // The leg's first image: the raised edges' first reference (nothing else is looked at).
  void start(const cv::Mat& first);
  // Whether `image`, `step_m` on from the previous one with `ahead_m` of the leg still ahead,
  // shows something in the path. `stopped_by()` is then the floor boundary's points in it (robot
  // frame), and by_raised_edge() whether an edge above the floor stopped it.
  bool entered(const cv::Mat& image, double ahead_m, double step_m);

  const std::vector<Eigen::Vector2d>& stopped_by() const { return stopped_by_; }
  bool by_raised_edge() const { return by_raised_edge_; }

 private:
  const Calibration& calib_;
  const PipelineOptions& pipeline_;
  RaisedEdgeOptions raised_options_;
  double half_width_m_, radius_m_;
  // The leg's images so far and the odometry since its first (the parallax's earlier images).
  std::vector<cv::Mat> images_;
  std::vector<double> odometry_m_;
  FloorBoundary previous_;                        // the last image's floor boundary
  std::vector<Eigen::Vector2d> previous_raised_;  // ... and the raised edges it showed
  std::vector<Eigen::Vector2d> stopped_by_;
  bool by_raised_edge_ = false;
};

}  // namespace omninav

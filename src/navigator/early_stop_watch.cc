#include "navigator/early_stop_watch.h"

#include <algorithm>

#include "navigator/path_check.h"

namespace omninav {

EarlyStopWatch::EarlyStopWatch(const Calibration& calib, const PipelineOptions& pipeline,
                               const RaisedEdgeOptions& raised, double half_width_m,
                               double radius_m)
    : calib_(calib),
      pipeline_(pipeline),
      raised_options_(raised),
      half_width_m_(half_width_m),
      radius_m_(radius_m) {}

void EarlyStopWatch::start(const cv::Mat& first) {
  images_ = {first};
  odometry_m_ = {0.0};
  if (raised_options_.enabled) previous_ = look_at_floor(first, calib_, pipeline_);
}

bool EarlyStopWatch::entered(const cv::Mat& image, double ahead_m, double step_m) {
  images_.push_back(image);
  odometry_m_.push_back((odometry_m_.empty() ? 0.0 : odometry_m_.back()) + step_m);
  const std::vector<EarlierView> earlier =
      earlier_in_leg(images_, odometry_m_, images_.size() - 1, pipeline_);
  FloorBoundary fb = look_at_floor(image, calib_, pipeline_, FloorLook{&earlier, nullptr});
  const double length = ahead_m + radius_m_;
  stopped_by_ = floor_in_path(fb, fb.seen_distance_m(kNoEvidence), 0.0, length, half_width_m_);
  bool entered = !stopped_by_.empty();
  if (!entered && raised_options_.enabled) {  // entered: the leg ends, no next image
    std::vector<Eigen::Vector2d> raised = raised_edges(previous_, fb, step_m, raised_options_);
    by_raised_edge_ = entered = raised_edge_stops_leg(
        confirmed_raised_edges(previous_raised_, raised, step_m, raised_options_), ahead_m,
        radius_m_, half_width_m_, raised_options_);
    previous_raised_ = std::move(raised);
  }
  previous_ = std::move(fb);
  return entered;
}

}  // namespace omninav

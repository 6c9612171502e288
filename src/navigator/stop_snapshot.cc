#include "navigator/stop_snapshot.h"

#include "pipeline/process_leg.h"

namespace omninav {

StopSnapshot stop_snapshot(const cv::Mat& image, const FloorBoundary& fb,
                           const Calibration& calib) {
  StopSnapshot view;
  view.image = image;  // shared, not copied: the navigator does not write captured images
  for (const Eigen::Vector2d& p : fb.points) {
    if (const auto pixel = floor_point_pixel(calib, p)) view.floor_boundary.push_back(*pixel);
  }
  return view;
}

void add_leg_to_snapshot(const LegResult& result, const Calibration& calib,
                         StopSnapshot* snapshot) {
  const LegMotion& motion = result.motion;
  if (motion.frames.empty()) return;
  const int last = static_cast<int>(motion.frames.size()) - 1;
  for (const Track& track : motion.tracking.tracks) {
    const int at = track.index_of(last);
    if (at >= 0) snapshot->tracks.push_back(track.pixels[at]);
  }
  const auto& cam0_from_last = motion.frames.back().cam0_from_camk;
  if (!cam0_from_last) return;
  const Rigid3d last_from_cam0 = cam0_from_last->inverse();
  for (const EdgePoint& point : result.edges.points) {
    const auto pixel = calib.camera.project(last_from_cam0 * point.position);
    if (pixel) snapshot->edge_points.push_back(*pixel);
  }
}

}  // namespace omninav

#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "common/options.h"
#include "edges/edge_points.h"
#include "geometry/rigid3.h"
#include "motion/leg_motion.h"

namespace omninav {

// The geometric verification of a loop-closure candidate (extension to the papers; docs/design/
// map.md, "Verifying a place"). A place match (places/place_descriptor.h) says "this image may
// have been taken where stop k's was, turned by yaw"; a corridor looks like itself a metre on,
// so that is never a pose. The verification measures the pose from what stop k's trusted leg
// measured in metres (the odometry's scale): its 3-D edge points, which plain walls have where
// they have no corners (the wall feet, door frames, the ceiling's lines), and its tracked
// corners with their pixels in its last image. The planar pose of the current robot in the earlier
// one is searched round the chain's guess (the yaw from the match) for the pose that lays the edge
// points on the current image's edges (a chamfer match on its distance transform) and, where
// corners are found again (pyramidal Lucas-Kanade in the current image turned back by the yaw,
// forward-backward checked), their rays through the points; then refined by iteratively
// reweighted Gauss-Newton. Accepted only when enough points agree all round the robot, the pose is
// well determined (its uncertainty from the residuals: a plain corridor leaves the position along
// it open), no second pose elsewhere agrees nearly as well (a corridor's repeated doors), and the
// yaw agrees with the match. Perception: images, the calibration and the legs' own estimates only.

// What a place keeps for its verification, in the robot frame at the place (metres, from a
// trusted leg): its tracked corners with their pixels in the place's image, and its edge points.
struct PlaceLandmarks {
  std::vector<Eigen::Vector3d> robot_xyz;
  std::vector<Eigen::Vector2f> pixels;
  std::vector<Eigen::Vector3d> edge_xyz;
  size_t size() const { return robot_xyz.size() + edge_xyz.size(); }
};

// The landmarks of a leg's last image: the motion's points seen in the last frame and the edge
// points within `max_range_m` (horizontally) whose depth is known to `max_relative_depth_sigma`,
// every n-th so that at most `max_edge_points` are kept, moved to the robot frame at the last
// pose. Empty unless the motion is ok and metric.
PlaceLandmarks place_landmarks(const LegMotion& motion, const EdgeResult& edges,
                               const CameraMount& mount, double max_range_m,
                               double max_relative_depth_sigma, int max_edge_points);

struct PlaceVerifyOptions {
  bool enabled = true;
  // The landmarks a place keeps (place_landmarks).
  double edge_max_range_m = 5.0;
  double edge_max_relative_depth_sigma = 0.05;
  int max_edge_points = 600;
  // The earlier place needs this many edge points or corners; corners count when this many are
  // found again.
  int min_edge_points = 80;
  int min_landmarks = 12;
  int min_tracked = 8;
  // The search round the chain's guess: the position over a square grid of this half width and
  // step, the yaw over the match's +- yaw_search_deg in yaw_step_deg.
  double search_m = 0.75;
  double search_step_m = 0.15;
  double yaw_search_deg = 2.0;
  double yaw_step_deg = 1.0;
  // Edges of the current image (edges/canny.h), hysteresis thresholds; an edge point agrees with
  // a pose when it lands within edge_inlier_px of one, and weighs nothing beyond
  // edge_truncation_px.
  double canny_low = 10.0;
  double canny_high = 30.0;
  double edge_inlier_px = 1.5;
  double edge_truncation_px = 6.0;
  // Lucas-Kanade between the earlier image and the current one turned back (at the reference
  // pixel scale, camera/pixel_scale.h): window, pyramid levels above the image, and the largest
  // forward-backward disagreement.
  int window_px = 21;
  int pyramid_levels = 4;
  double max_forward_backward_px = 1.0;
  // A landmark agrees with a pose when its ray is explained to within this angle.
  double inlier_angle_rad = 0.012;
  // Acceptance: agreeing edge points (count, and share of those the pose lays in the image; with
  // min_edge_points of them in view they must agree), or without them agreeing corners (count,
  // share of those found again; corners found again must agree by that share in any case), in how
  // many of the eight octants round the robot they lie, the corners' RMS angular residual, the
  // pose's 1-sigma uncertainty (from the residuals), no second pose at least min_second_distance_m
  // or min_second_yaw_deg away with max_second_share of the best one's agreeing points, and the
  // pose's yaw against the match's.
  int min_edge_inliers = 80;
  double min_edge_inlier_share = 0.6;
  int min_inliers = 12;
  double min_inlier_share = 0.5;
  int min_octants = 4;
  double max_rms_rad = 0.006;
  double min_second_distance_m = 0.2;
  double min_second_yaw_deg = 3.0;
  double max_second_share = 0.75;
  double max_position_sigma_m = 0.05;
  double max_heading_sigma_deg = 0.5;
  double max_yaw_disagreement_deg = 5.0;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, PlaceVerifyOptions& o);

enum class PlaceVerifyStatus {
  kAccepted,
  kNoLandmarks,       // the earlier place kept too few (its leg was not trusted, or bare)
  kTooFewInliers,     // no pose explains enough of them (count or share)
  kPoorSpread,        // those it explains lie on too few sides of the robot
  kResidualTooLarge,  // their rays are not explained to within the noise
  kUncertain,         // the pose is poorly determined by them
  kAmbiguous,         // another pose, elsewhere, explains them nearly as well
  kYawDisagrees,      // the pose's turn is not the place match's
};
std::string to_string(PlaceVerifyStatus status);

struct PlaceVerification {
  PlaceVerifyStatus status = PlaceVerifyStatus::kNoLandmarks;
  bool accepted() const { return status == PlaceVerifyStatus::kAccepted; }
  // The current robot pose in the earlier one's frame (set when a pose was solved, accepted or
  // not: the record says what was refused).
  Pose2 earlier_from_current;
  int landmarks = 0, tracked = 0, inliers = 0;              // corners
  int edge_points = 0, edge_visible = 0, edge_inliers = 0;  // the pose lays visible ones in view
  int octants = 0;
  double rms_rad = 0.0;       // corners' RMS angular residual
  double second_share = 0.0;  // the best distinct other pose's agreement, over the best's
  // The pose's 1-sigma uncertainty: the position's along its worst direction (0 with no pose, or
  // one the points do not determine at all: status kUncertain).
  double position_sigma_m = 0.0, heading_sigma_deg = 0.0;
  double ms = 0.0;  // the time the verification took
};

// Verifies that `current` (an image of the calibration's size) was taken near the earlier place
// of `earlier_image` (grey) and `landmarks`: searched round `guess` (the current pose in the
// earlier one by the chained estimates) turned to `yaw_rad` (PlaceMatch::yaw_rad from the earlier
// image to the current one). Expects checked options.
PlaceVerification verify_place(const cv::Mat& earlier_image, const PlaceLandmarks& landmarks,
                               const cv::Mat& current, const Pose2& guess, double yaw_rad,
                               const Calibration& calib, const PlaceVerifyOptions& options);

}  // namespace omninav

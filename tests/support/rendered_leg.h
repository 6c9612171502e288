#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "geometry/rigid3.h"
#include "sim/renderer.h"
#include "sim/world.h"

namespace omninav::testing {

// A rendered forward leg of the simulated robot, with its ground truth (test/evaluation side only).
struct RenderedLeg {
  Calibration calib;
  sim::World world;
  std::vector<Pose2> poses;  // true robot poses at the images
  std::vector<cv::Mat> images;
  std::vector<Rigid3d> cam0_from_camk;  // true camera motion
  double distance_m = 0.0;              // true path length from the first to the last image
  std::vector<double> odometry_m;       // per image, the true path length since the first
};

struct LegSpec {
  std::string world = "corridor_20m";  // a built-in name or a world file
  std::string calib = "default";       // a built-in name or a calibration file, as --calib
  Pose2 start;
  double length_m = 1.25;
  int num_images = 10;
  double drift_deg = 0.5;  // heading change spread evenly over the leg ("a little heading drift")
  // A robot pitching and rolling on an uneven floor: frame k (of n) pitches by
  // A sin(2.5 pi k / (n - 1)) and rolls by A/2 sin(1.5 pi k / (n - 1)), A this amplitude (the
  // last frame: pitch A, roll -A/2).
  double tilt_wobble_deg = 0.0;
  // The last image taken after this fraction of a regular step (a bump stopped the robot).
  double last_step_fraction = 1.0;
  sim::RenderOptions render;
  uint64_t seed = 1;
  // Where the world's people are: image k at this time plus the distance driven to it at the
  // world's robot speed (unset: every image at time 0, people standing where they start).
  std::optional<double> start_time_s;
};

LegSpec corridor_leg(double x, double y, double heading_deg, double drift_deg = 0.5);

RenderedLeg render_leg(const LegSpec& spec);
// The same with a calibration already loaded (or made in memory); spec.calib is not used.
RenderedLeg render_leg(const LegSpec& spec, const Calibration& calib);

double rotation_error_deg(const Rigid3d& estimate, const Rigid3d& truth);
double translation_direction_error_deg(const Rigid3d& estimate, const Rigid3d& truth);

}  // namespace omninav::testing

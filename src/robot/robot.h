#pragma once

#include <opencv2/core.hpp>

namespace omninav {

// A differential-drive robot carrying the calibrated omnidirectional camera, as the navigator
// sees it: images, odometry and two motions. Nothing here reveals where the robot really is.
class Robot {
 public:
  virtual ~Robot();

  // The camera's current image (8-bit grey or BGR).
  virtual cv::Mat capture() = 0;

  // Cumulative odometry since start: forward distance driven (metres) and in-place rotation
  // (radians, counter-clockwise positive).
  virtual double odometry_distance_m() const = 0;
  virtual double odometry_rotation_rad() const = 0;

  // Drive straight ahead; false when the robot had to stop (bumper contact).
  virtual bool advance(double distance_m) = 0;
  // Turn in place, counter-clockwise positive.
  virtual void rotate(double angle_rad) = 0;
};

}  // namespace omninav

#pragma once

#include <string>

#include "camera/hyperboloid_camera.h"
#include "geometry/rigid3.h"

namespace omninav {

// How the camera sits on the robot: z axis up, mirror focus `height_m` above the floor, camera +x
// at `yaw_rad` counter-clockwise from the robot's forward direction.
struct CameraMount {
  double height_m = 1.0;
  double yaw_rad = 0.0;

  Rigid3d robot_from_cam() const;
};

struct Calibration {
  HyperboloidCamera camera;
  CameraMount mount;
  std::string source;  // file path or "builtin:<name>", for messages and reports
};

// Loads a calibration YAML file (format in README.md, "Calibration file"), or a built-in one when
// `file_or_name` is a built-in name ("default"). Unknown or missing keys and impossible values are
// InputErrors naming the file, line and field.
Calibration load_calibration(const std::string& file_or_name);
Calibration parse_calibration(const std::string& yaml_text, const std::string& display_name);

// The YAML text of a built-in calibration, or empty if there is no such name.
std::string builtin_calibration_text(const std::string& name);

}  // namespace omninav

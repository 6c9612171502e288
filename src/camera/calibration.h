#pragma once

#include <optional>
#include <string>

#include "camera/camera.h"
#include "geometry/rigid3.h"

namespace omninav {

// The lowest and the highest camera a calibration or a flag may give (mount.height_m,
// `--mount-height`).
inline constexpr double kMaxMountHeightM = 100.0;
inline constexpr double kMinMountHeightM = 0.05;
// A calibration's model is usable when its median scale over the valid region lies in these
// (px/rad); a hyperboloid's b / a within kMinMirrorRatio of 1 either way.
inline constexpr double kMinPixelsPerRadian = 1.0;
inline constexpr double kMaxPixelsPerRadian = 1e5;
inline constexpr double kMinMirrorRatio = 1e-3;

// How the camera sits on the robot: z axis up, the camera frame's origin (the mirror focus, the
// model's single viewpoint) `height_m` above the floor, camera +x at `yaw_rad` counter-clockwise
// from the robot's forward direction.
struct CameraMount {
  double height_m = 1.0;
  double yaw_rad = 0.0;

  Rigid3d robot_from_cam() const;
  // The robot's forward (+x) and up (+z) axes in the camera frame.
  Eigen::Vector3d forward_in_cam() const;
  Eigen::Vector3d up_in_cam() const;
  // Where a ray from the camera (camera frame) meets the floor, in the camera frame; nullopt for
  // a ray less than `min_depression_rad` below the horizon (it meets the floor far away or never).
  std::optional<Eigen::Vector3d> floor_point_in_cam(const Eigen::Vector3d& ray_cam,
                                                    double min_depression_rad) const;
};

struct Calibration {
  Camera camera;
  CameraMount mount;
  std::string source;  // file path or "builtin:<name>", for messages and reports
};

// The pixel where the camera sees the floor point `robot_xy` (robot frame, on the floor), or
// nullopt when it has none.
std::optional<Eigen::Vector2d> floor_point_pixel(const Calibration& calib,
                                                 const Eigen::Vector2d& robot_xy);

// Loads a calibration (formats in docs/reference/calibration.md): a built-in name ("default"),
// omninav's YAML (model hyperboloid, mei or ocam), an OpenCV FileStorage file (YAML or XML) as
// cv::omnidir's calibration writes it, or OCamCalib's calib_results.txt. The kind is recognised
// from the content. Unknown or missing keys and impossible values are InputErrors naming the
// file, line (where known) and field.
Calibration load_calibration(const std::string& file_or_name);
// omninav's YAML from text; relative file references (opencv_file, ocam_file, mask) are resolved
// against `base_dir`.
Calibration parse_calibration(const std::string& yaml_text, const std::string& display_name,
                              const std::string& base_dir = ".");

// The YAML text of a built-in calibration, or empty if there is no such name.
std::string builtin_calibration_text(const std::string& name);

// omninav's YAML for a calibration with the model's parameters inline (no mask: a mask file is
// referenced by path, `mask_file` when not empty). parse_calibration of it gives the same camera.
std::string format_calibration_yaml(const Calibration& calib, const std::string& mask_file = "");

}  // namespace omninav

#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace omninav {

// The hyperboloid-mirror omnidirectional camera of the seeds (Eq. 1-2).
//
// Geometry. In mirror coordinates the mirror is the upper sheet (Z >= b) of
//     (X^2 + Y^2) / a^2 - Z^2 / b^2 = -1,   c = sqrt(a^2 + b^2),
// with the mirror focus at (0, 0, c) and the lens centre at (0, 0, -c). A perspective camera of
// focal length f (pixels) at the lens centre looks up the axis at the mirror.
//
// Camera frame (seed Eq. 1): origin at the mirror focus, x along increasing image column u, y
// along increasing image row v, z along the mirror axis from the lens toward the mirror. In it the
// lens centre is (0, 0, -2c). A pixel's "ray vector" is the unit vector from the focus to the
// point where the pixel's line of sight meets the mirror; by the focal property of the
// hyperboloid every scene point seen at that pixel lies on that ray.
//
// Pixels: OpenCV convention, the centre of pixel (col, row) is at (col, row). (u, v) of Eq. 1-2
// are measured from the principal point. Optional radial distortion acts on the ideal (u, v):
//     (u, v)_observed = (u, v) * (1 + k1 rho^2 + k2 rho^4),   rho = |(u, v)| / f.
//
// Valid domain. A pixel is valid when its distance from the principal point is within
// [min_radius_px, max_radius_px] (the annulus where the mirror is seen) and it is inside the image.
// A ray is valid when it meets the mirror (z / |r| < b / c, the asymptote) and its image is valid.
struct HyperboloidCamera {
  int width_px = 800;
  int height_px = 800;
  double a_m = 0.030;
  double b_m = 0.020;
  double focal_px = 450.0;
  Eigen::Vector2d principal_point_px = {399.5, 399.5};
  double min_radius_px = 45.0;
  double max_radius_px = 390.0;
  double k1 = 0.0;
  double k2 = 0.0;

  double c_m() const;

  // pixel -> unit ray vector in the camera frame, or nullopt outside the valid annulus.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;

  // point (any non-zero vector along the ray, camera frame) -> pixel, or nullopt when the ray
  // misses the mirror or lands outside the valid annulus. When `d_pixel_d_point` is given it
  // receives the 2x3 Jacobian of the pixel with respect to the point (ignored on failure).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point,
                                         Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr) const;

  bool in_valid_region(const Eigen::Vector2d& pixel) const;

  // Ideal <-> observed (distorted) offsets from the principal point, in pixels.
  Eigen::Vector2d distort(const Eigen::Vector2d& ideal_uv) const;
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& observed_uv) const;

  // The elevation (radians above the plane z = 0 of the camera frame) of the rays seen at a given
  // distance from the principal point; handy for reasoning about the field of view.
  double elevation_at_radius(double radius_px) const;

  // Empty when the parameters are physically possible; otherwise the offending calibration field
  // ("mirror.a", "valid_radius_px", ...) and the reason.
  struct Problem {
    std::string field;
    std::string reason;
  };
  std::optional<Problem> find_problem() const;
};

}  // namespace omninav

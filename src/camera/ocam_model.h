#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "camera/model_problem.h"

namespace omninav {

// Scaramuzza's omnidirectional model exactly as OCamCalib's C functions `cam2world` and
// `world2cam` (ocam_functions.cpp, the toolbox's `calib_results.txt`) define it. OCamCalib's
// pixels are (row, col) with the centre (xc, yc) = (row, col), and A = [c d; e 1]:
//     (xp, yp) = A^-1 ((row, col) - (xc, yc)),   r = |(xp, yp)|
//     cam2world:  ray = (xp, yp, ss0 + ss1 r + ss2 r^2 + ...) / norm          (direct polynomial)
//     world2cam:  theta = atan(z / |(x, y)|),  rho = invpol(theta),
//                 (row, col) = A (x, y) rho / |(x, y)| + (xc, yc)                (inverse
//                 polynomial)
//
// Frame. OCamCalib's vector (x, y, z) has x along the row and y along the column; our camera
// frame (x along the column, y along the row, the centre looking down, -z) takes it as (y, x, z).
// Our pixels are (col, row).
//
// project inverts the direct polynomial exactly (safeguarded Newton on the ray's elevation,
// started from invpol), so project(unproject(p)) = p to 1e-9 px; invpol is only the toolbox's
// fitted approximation of that inverse (`project_invpol` gives it, for comparison: on the toolbox's
// sample file the two differ by up to 0.021 px over the whole image, tests/camera/
// camera_models_test.cc).
//
// Domain: radii r in [0, max_radius], the largest radius (up to the image's farthest corner)
// over which the elevation atan2(ss(r), r) increases strictly, so each ray has one pixel.
// Coefficients of either polynomial at most (find_problem).
inline constexpr size_t kMaxOcamCoefficients = 32;

struct OcamModel {
  std::vector<double> ss;      // direct polynomial, ss[0] + ss[1] r + ... (ss[1] is 0 by design)
  std::vector<double> invpol;  // inverse polynomial in theta (may be empty: project needs only ss)
  double xc_row = 0.0;
  double yc_col = 0.0;
  double c = 1.0;
  double d = 0.0;
  double e = 0.0;
  double max_radius = 0.0;  // set by `set_domain`

  Eigen::Vector2d center_px() const { return {yc_col, xc_row}; }

  // Computes max_radius for an image of this size (call once after setting the parameters).
  void set_domain(int width_px, int height_px);

  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;
  std::optional<Eigen::Vector2d> project(
      const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr) const;
  // world2cam as the toolbox computes it, through invpol (our frame and pixels).
  std::optional<Eigen::Vector2d> project_invpol(const Eigen::Vector3d& point) const;

  std::optional<ModelProblem> find_problem() const;

  // The ray's elevation angle at radius r (atan2(ss(r), r)) and its derivative.
  double elevation(double r, double* d_elevation_d_r = nullptr) const;
};

}  // namespace omninav

#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "camera/model_problem.h"
#include "camera/radial_fold.h"

namespace omninav {

// The hyperboloid-mirror omnidirectional camera of the papers (Eq. 1-2).
//
// Geometry. In mirror coordinates the mirror is the upper sheet (Z >= b) of
//     (X^2 + Y^2) / a^2 - Z^2 / b^2 = -1,   c = sqrt(a^2 + b^2),
// with the mirror focus at (0, 0, c) and the lens centre at (0, 0, -c). A perspective camera of
// focal length f (pixels) at the lens centre looks up the axis at the mirror.
//
// Camera frame (the papers' Eq. 1): origin at the mirror focus, x along increasing image column u,
// y along increasing image row v, z along the mirror axis from the lens toward the mirror. In it
// the lens centre is (0, 0, -2c). A pixel's "ray vector" is the unit vector from the focus to the
// point where the pixel's line of sight meets the mirror; by the focal property of the
// hyperboloid every scene point seen at that pixel lies on that ray.
//
// Pixels: OpenCV convention, the centre of pixel (col, row) is at (col, row). (u, v) of Eq. 1-2
// are measured from the principal point. Optional radial distortion acts on the ideal (u, v):
//     (u, v)_observed = (u, v) * (1 + k1 rho^2 + k2 rho^4),   rho = |(u, v)| / f.
//
// Domain. This is the model alone; the image's valid region (the annulus where the mirror is
// seen, the image bounds, a mask) belongs to `Camera`. unproject is defined inside the asymptote
// radius a f / b (where the distortion is invertible); project is defined for rays that meet the
// mirror (z / |X| < b / c, below the asymptote); both stop where the distortion folds over
// (camera/radial_fold.h), so that no two rays share a pixel.
//
// Scalar type. project is written once, as `project_with` on any scalar type over the parameter
// array `params()`: project() runs it on doubles, and the calibration's cost functions
// (calibrate/board_fit.cc) autodiff it on ceres::Jet, so the fit minimises the runtime's own
// reprojection error.
struct HyperboloidModel {
  double a_m = 0.030;
  double b_m = 0.020;
  double focal_px = 450.0;
  Eigen::Vector2d principal_point_px = {399.5, 399.5};
  double k1 = 0.0;
  double k2 = 0.0;

  // The parameters as one array, in this order, for code generic over the scalar type.
  enum Param { kA, kB, kFocal, kCx, kCy, kK1, kK2, kNumParams };
  std::array<double, kNumParams> params() const;
  static HyperboloidModel from_params(const double* params);

  double c_m() const;
  Eigen::Vector2d center_px() const { return principal_point_px; }

  // pixel -> unit ray vector in the camera frame, or nullopt outside the model's domain.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;

  // point (any non-zero vector along the ray, camera frame) -> pixel, or nullopt when the ray
  // misses the mirror. When `d_pixel_d_point` is given it receives the 2x3 Jacobian of the pixel
  // with respect to the point (ignored on failure).
  std::optional<Eigen::Vector2d> project(
      const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr) const;

  // project() and distort() on any scalar type T (double, ceres::Jet), the parameters as
  // params(); the Jacobian costs nothing when not asked for.
  template <typename T>
  static std::optional<Eigen::Matrix<T, 2, 1>> project_with(
      const T* params, const Eigen::Matrix<T, 3, 1>& point,
      Eigen::Matrix<T, 2, 3>* d_pixel_d_point = nullptr);
  template <typename T>
  static Eigen::Matrix<T, 2, 1> distort_with(const T* params,
                                             const Eigen::Matrix<T, 2, 1>& ideal_uv);

  // Ideal <-> observed (distorted) offsets from the principal point, in pixels.
  Eigen::Vector2d distort(const Eigen::Vector2d& ideal_uv) const;
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& observed_uv) const;

  // The elevation (radians above the plane z = 0 of the camera frame) of the rays seen at a given
  // distance from the principal point; handy for reasoning about the field of view.
  double elevation_at_radius(double radius_px) const;

  // the papers' Eq. (1-2) as the unified (Mei) model: the same pixels and rays, up to the frame
  // flip of camera/mei_model.h. xi = 2bc / sqrt(4b^2c^2 + a^4), gamma = f a^2 / sqrt(4b^2c^2 +
  // a^4).
  double mei_xi() const;
  double mei_gamma_px() const;

  // Empty when the parameters are physically possible and the distortion is one-to-one out to
  // `outer_radius_px` (which must stay inside the asymptote); otherwise the offending field.
  std::optional<ModelProblem> find_problem(double outer_radius_px) const;
};

template <typename T>
Eigen::Matrix<T, 2, 1> HyperboloidModel::distort_with(const T* params,
                                                      const Eigen::Matrix<T, 2, 1>& ideal_uv) {
  const T& f = params[kFocal];
  const T rho2 = ideal_uv.squaredNorm() / (f * f);
  return ideal_uv * (T(1.0) + rho2 * (params[kK1] + params[kK2] * rho2));
}

template <typename T>
std::optional<Eigen::Matrix<T, 2, 1>> HyperboloidModel::project_with(
    const T* params, const Eigen::Matrix<T, 3, 1>& point, Eigen::Matrix<T, 2, 3>* d_pixel_d_point) {
  using std::sqrt;
  using Vector2 = Eigen::Matrix<T, 2, 1>;
  const T& a = params[kA];
  const T& b = params[kB];
  const T& f = params[kFocal];
  const T& k1 = params[kK1];
  const T& k2 = params[kK2];
  const T n = point.norm();
  if (!(n > T(0.0))) return std::nullopt;
  const T a2 = a * a;
  const T b2 = b * b;
  const T c = sqrt(a2 + b2);
  // The mirror point on the ray is P = a^2 X / (b |X| - c z) (the positive root of the mirror
  // equation along the ray); it exists while z/|X| < b/c, i.e. below the asymptote.
  if (!(b * n - c * point.z() > T(0.0))) return std::nullopt;
  // Perspective projection of P from the lens centre (0,0,-2c), simplified:
  //   (u, v) = f a^2 (x, y) / (2 b c |X| - (a^2 + 2 b^2) z).
  const T den = T(2.0) * b * c * n - (a2 + T(2.0) * b2) * point.z();
  const T k = f * a2;
  const Vector2 ideal(k * point.x() / den, k * point.y() / den);
  // Past the distortion's fold the ray would land on a pixel of another ray.
  if (!(ideal.squaredNorm() / (f * f) < radial_fold_q(k1, k2))) return std::nullopt;
  const Vector2 observed = distort_with(params, ideal);
  const Vector2 pixel = Vector2(params[kCx], params[kCy]) + observed;

  if (d_pixel_d_point != nullptr) {
    // d ideal / d X
    Eigen::Matrix<T, 3, 1> d_den = (T(2.0) * b * c / n) * point;
    d_den.z() -= a2 + T(2.0) * b2;
    Eigen::Matrix<T, 2, 3> d_ideal;
    d_ideal.row(0) = -(ideal.x() / den) * d_den.transpose();
    d_ideal.row(1) = -(ideal.y() / den) * d_den.transpose();
    d_ideal(0, 0) += k / den;
    d_ideal(1, 1) += k / den;
    // d observed / d ideal
    const T inv_f2 = T(1.0) / (f * f);
    const T rho2 = ideal.squaredNorm() * inv_f2;
    const T factor = T(1.0) + rho2 * (k1 + k2 * rho2);
    const T d_factor_d_rho2 = k1 + T(2.0) * k2 * rho2;
    const Eigen::Matrix<T, 2, 2> d_obs =
        factor * Eigen::Matrix<T, 2, 2>::Identity() +
        (T(2.0) * inv_f2 * d_factor_d_rho2) * ideal * ideal.transpose();
    *d_pixel_d_point = d_obs * d_ideal;
  }
  return pixel;
}

}  // namespace omninav

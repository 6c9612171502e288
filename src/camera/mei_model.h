#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <optional>

#include "camera/model_problem.h"
#include "camera/radial_fold.h"

namespace omninav {

// The unified camera model of Mei and Rives (2007) exactly as OpenCV's ccalib module defines it
// (cv::omnidir::projectPoints / undistortPoints), parameters as cv::omnidir::calibrate returns
// them: K = [fx s cx; 0 fy cy; 0 0 1], xi, D = (k1, k2, p1, p2).
//
// OpenCV's projection of a point P = (X, Y, Z) in its camera frame:
//     Xs = P / |P|                                     (onto the unit sphere)
//     (x, y) = (Xs.x, Xs.y) / (Xs.z + xi)              (perspective from (0, 0, -xi))
//     r2 = x^2 + y^2
//     xd = x (1 + k1 r2 + k2 r2^2) + 2 p1 x y + p2 (r2 + 2 x^2)
//     yd = y (1 + k1 r2 + k2 r2^2) + p1 (r2 + 2 y^2) + 2 p2 x y
//     (u, v) = (fx xd + s yd + cx, fy yd + cy)
// and its inverse lifts the undistorted (x, y) back to the sphere:
//     Zs = (-xi r2 + sqrt(1 + (1 - xi^2) r2)) / (r2 + 1),  Xs = ((Zs + xi) x, (Zs + xi) y, Zs).
//
// Frame. OpenCV's sphere looks along +Z through the image centre. Our camera frame (the same as
// the hyperboloid's, camera/hyperboloid_model.h) has x along the image column, y along the row
// and the image centre looking down, -z: a ray of ours is (X, Y, -Z) of OpenCV's. (The flip is a
// reflection: a catadioptric image is a mirror image, and OpenCV's board poses absorb it.)
//
// Domain: unproject where 1 + (1 - xi^2) r2 >= 0 and the distortion can be undone (Newton on the
// 2-D map converges to a pixel that projects back); project where the sphere point is on the side
// the model maps one-to-one, Zs > -min(xi, 1/xi) (for xi <= 1 this is Zs + xi > 0). Both also
// stop where the distortion folds over: they keep inside its first radial turning point
// (camera/radial_fold.h) and where its Jacobian is positive, so that rays beyond the fold do not
// land back on pixels that belong to other rays.
//
// Scalar type. project is written once, as `project_with` on any scalar type over the parameter
// array `params()`: project() runs it on doubles, and the calibration's board-pose cost
// (calibrate/board_fit.cc) autodiffs it on ceres::Jet.
struct MeiModel {
  double xi = 1.0;
  double fx = 300.0;
  double fy = 300.0;
  double skew = 0.0;
  double cx = 400.0;
  double cy = 400.0;
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;

  // The parameters as one array, in this order (OpenCV's xi, K, D), for code generic over the
  // scalar type.
  enum Param { kXi, kFx, kFy, kSkew, kCx, kCy, kK1, kK2, kP1, kP2, kNumParams };
  std::array<double, kNumParams> params() const;
  static MeiModel from_params(const double* params);

  Eigen::Vector2d center_px() const { return {cx, cy}; }

  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;
  std::optional<Eigen::Vector2d> project(
      const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr) const;

  // project(), distort() and the distortion's one-to-one test (Domain) on any scalar type T
  // (double, ceres::Jet), the parameters as params().
  template <typename T>
  static std::optional<Eigen::Matrix<T, 2, 1>> project_with(
      const T* params, const Eigen::Matrix<T, 3, 1>& point,
      Eigen::Matrix<T, 2, 3>* d_pixel_d_point = nullptr);
  template <typename T>
  static Eigen::Matrix<T, 2, 1> distort_with(
      const T* params, const Eigen::Matrix<T, 2, 1>& undistorted,
      Eigen::Matrix<T, 2, 2>* d_distorted_d_undistorted = nullptr);
  template <typename T>
  static bool one_to_one_with(const T* params, const Eigen::Matrix<T, 2, 1>& undistorted);

  // OpenCV's distortion on the normalised plane, and its inverse (Newton, nullopt when it does
  // not converge: the distortion folds over there).
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted,
                          Eigen::Matrix2d* d_distorted_d_undistorted = nullptr) const;
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& distorted) const;

  std::optional<ModelProblem> find_problem() const;
};

template <typename T>
Eigen::Matrix<T, 2, 1> MeiModel::distort_with(const T* params, const Eigen::Matrix<T, 2, 1>& xu,
                                              Eigen::Matrix<T, 2, 2>* d_xd_d_xu) {
  const T& k1 = params[kK1];
  const T& k2 = params[kK2];
  const T& p1 = params[kP1];
  const T& p2 = params[kP2];
  const T x = xu.x(), y = xu.y();
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (k1 + k2 * r2);
  const Eigen::Matrix<T, 2, 1> xd(x * radial + T(2.0) * p1 * x * y + p2 * (r2 + T(2.0) * x * x),
                                  y * radial + p1 * (r2 + T(2.0) * y * y) + T(2.0) * p2 * x * y);
  if (d_xd_d_xu != nullptr) {
    const T d_radial_d_r2 = k1 + T(2.0) * k2 * r2;
    // d r2 / dx = 2x, d r2 / dy = 2y.
    Eigen::Matrix<T, 2, 2>& J = *d_xd_d_xu;
    J(0, 0) = radial + x * d_radial_d_r2 * T(2.0) * x + T(2.0) * p1 * y + p2 * T(6.0) * x;
    J(0, 1) = x * d_radial_d_r2 * T(2.0) * y + T(2.0) * p1 * x + p2 * T(2.0) * y;
    J(1, 0) = y * d_radial_d_r2 * T(2.0) * x + p1 * T(2.0) * x + T(2.0) * p2 * y;
    J(1, 1) = radial + y * d_radial_d_r2 * T(2.0) * y + p1 * T(6.0) * y + T(2.0) * p2 * x;
  }
  return xd;
}

// Whether an undistorted point lies where the distortion is one-to-one: inside its first radial
// turning point, with a positive Jacobian (Domain).
template <typename T>
bool MeiModel::one_to_one_with(const T* params, const Eigen::Matrix<T, 2, 1>& undistorted) {
  if (!(undistorted.squaredNorm() < radial_fold_q(params[kK1], params[kK2]))) return false;
  Eigen::Matrix<T, 2, 2> J;
  distort_with(params, undistorted, &J);
  return J.determinant() > T(0.0);
}

template <typename T>
std::optional<Eigen::Matrix<T, 2, 1>> MeiModel::project_with(
    const T* params, const Eigen::Matrix<T, 3, 1>& point, Eigen::Matrix<T, 2, 3>* d_pixel_d_point) {
  using Vector2 = Eigen::Matrix<T, 2, 1>;
  const T& xi = params[kXi];
  const T& fx = params[kFx];
  const T& fy = params[kFy];
  const T& skew = params[kSkew];
  const Eigen::Matrix<T, 3, 1> p(point.x(), point.y(), -point.z());  // OpenCV's frame (Frame)
  const T n = p.norm();
  if (!(n > T(0.0))) return std::nullopt;
  if (!(p.z() / n > -std::min(xi, T(1.0) / xi))) return std::nullopt;
  const T m = p.z() + xi * n;  // (Xs.z + xi) |P|
  const Vector2 xu(p.x() / m, p.y() / m);
  if (!one_to_one_with(params, xu)) return std::nullopt;  // past the distortion's fold
  Eigen::Matrix<T, 2, 2> d_xd;
  const Vector2 xd = distort_with(params, xu, d_pixel_d_point != nullptr ? &d_xd : nullptr);
  const Vector2 pixel(fx * xd.x() + skew * xd.y() + params[kCx], fy * xd.y() + params[kCy]);
  if (d_pixel_d_point != nullptr) {
    Eigen::Matrix<T, 3, 1> d_m = (xi / n) * p;
    d_m.z() += T(1.0);
    Eigen::Matrix<T, 2, 3> d_xu;
    d_xu.row(0) = -(xu.x() / m) * d_m.transpose();
    d_xu.row(1) = -(xu.y() / m) * d_m.transpose();
    d_xu(0, 0) += T(1.0) / m;
    d_xu(1, 1) += T(1.0) / m;
    Eigen::Matrix<T, 2, 2> K;
    K << fx, skew, T(0.0), fy;
    Eigen::Matrix<T, 2, 3> J = K * d_xd * d_xu;
    J.col(2) = -J.col(2);  // d p / d point = diag(1, 1, -1)
    *d_pixel_d_point = J;
  }
  return pixel;
}

}  // namespace omninav

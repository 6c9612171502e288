#include "camera/mei_model.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace omninav {

std::array<double, MeiModel::kNumParams> MeiModel::params() const {
  return {xi, fx, fy, skew, cx, cy, k1, k2, p1, p2};
}

MeiModel MeiModel::from_params(const double* params) {
  MeiModel m;
  m.xi = params[kXi];
  m.fx = params[kFx];
  m.fy = params[kFy];
  m.skew = params[kSkew];
  m.cx = params[kCx];
  m.cy = params[kCy];
  m.k1 = params[kK1];
  m.k2 = params[kK2];
  m.p1 = params[kP1];
  m.p2 = params[kP2];
  return m;
}

Eigen::Vector2d MeiModel::distort(const Eigen::Vector2d& xu, Eigen::Matrix2d* d_xd_d_xu) const {
  return distort_with(params().data(), xu, d_xd_d_xu);
}

std::optional<Eigen::Vector2d> MeiModel::undistort(const Eigen::Vector2d& xd) const {
  if (k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0) return xd;
  // Newton on distort(xu) = xd from xu = xd; OpenCV iterates a fixed point 20 times instead,
  // which converges to the same root where it converges at all.
  Eigen::Vector2d xu = xd;
  for (int iter = 0; iter < 30; ++iter) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d residual = distort(xu, &J) - xd;
    if (residual.norm() <= 1e-14 * (1.0 + xd.norm())) return xu;
    const double det = J.determinant();
    if (!(det > 0.0)) return std::nullopt;  // folded over: no unique inverse here
    xu -= J.inverse() * residual;
    if (!xu.allFinite()) return std::nullopt;
  }
  if ((distort(xu) - xd).norm() > 1e-10 * (1.0 + xd.norm())) return std::nullopt;
  return xu;
}

std::optional<Eigen::Vector3d> MeiModel::unproject(const Eigen::Vector2d& pixel) const {
  // Inverse of K (with skew): v = fy yd + cy, u = fx xd + s yd + cx.
  const double yd = (pixel.y() - cy) / fy;
  const double xd = (pixel.x() - cx - skew * yd) / fx;
  const std::optional<Eigen::Vector2d> xu = undistort({xd, yd});
  if (!xu || !one_to_one_with(params().data(), *xu)) return std::nullopt;
  const double r2 = xu->squaredNorm();
  const double disc = 1.0 + (1.0 - xi * xi) * r2;
  if (!(disc >= 0.0)) return std::nullopt;
  const double zs = (-xi * r2 + std::sqrt(disc)) / (r2 + 1.0);
  const Eigen::Vector3d xs((zs + xi) * xu->x(), (zs + xi) * xu->y(), zs);
  const Eigen::Vector3d ray = xs.normalized();
  return Eigen::Vector3d(ray.x(), ray.y(), -ray.z());  // our frame (camera/mei_model.h)
}

std::optional<Eigen::Vector2d> MeiModel::project(
    const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  return project_with(params().data(), point, d_pixel_d_point);
}

std::optional<ModelProblem> MeiModel::find_problem() const {
  const auto problem = [](const char* field, const char* reason) {
    return std::optional<ModelProblem>(ModelProblem{field, reason});
  };
  if (!(xi >= 0.0) || !std::isfinite(xi)) return problem("mei.xi", "must be >= 0");
  if (!(fx > 0.0) || !std::isfinite(fx)) return problem("mei.fx", "must be > 0");
  if (!(fy > 0.0) || !std::isfinite(fy)) return problem("mei.fy", "must be > 0");
  for (const double v : {skew, cx, cy, k1, k2, p1, p2}) {
    if (!std::isfinite(v)) return problem("mei", "parameters must be finite");
  }
  return std::nullopt;
}

}  // namespace omninav

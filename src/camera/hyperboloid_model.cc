#include "camera/hyperboloid_model.h"

#include <cmath>

#include "camera/radial_fold.h"

namespace omninav {

std::array<double, HyperboloidModel::kNumParams> HyperboloidModel::params() const {
  return {a_m, b_m, focal_px, principal_point_px.x(), principal_point_px.y(), k1, k2};
}

HyperboloidModel HyperboloidModel::from_params(const double* params) {
  HyperboloidModel m;
  m.a_m = params[kA];
  m.b_m = params[kB];
  m.focal_px = params[kFocal];
  m.principal_point_px = {params[kCx], params[kCy]};
  m.k1 = params[kK1];
  m.k2 = params[kK2];
  return m;
}

double HyperboloidModel::c_m() const {
  return std::sqrt(a_m * a_m + b_m * b_m);
}

Eigen::Vector2d HyperboloidModel::distort(const Eigen::Vector2d& ideal_uv) const {
  return distort_with(params().data(), ideal_uv);
}

std::optional<Eigen::Vector2d> HyperboloidModel::undistort(
    const Eigen::Vector2d& observed_uv) const {
  if (k1 == 0.0 && k2 == 0.0) return observed_uv;
  const double r_obs = observed_uv.norm();
  if (r_obs == 0.0) return observed_uv;
  // Newton on the radius: h(r) = r (1 + k1 (r/f)^2 + k2 (r/f)^4) = r_obs.
  const double inv_f2 = 1.0 / (focal_px * focal_px);
  double r = r_obs;
  for (int iter = 0; iter < 50; ++iter) {
    const double q = r * r * inv_f2;
    const double h = r * (1.0 + q * (k1 + k2 * q)) - r_obs;
    const double dh = 1.0 + q * (3.0 * k1 + 5.0 * k2 * q);
    if (!(dh > 0.0)) return std::nullopt;  // distortion folds over here: no unique inverse
    const double step = h / dh;
    r -= step;
    if (std::abs(step) <= 1e-15 * r_obs) break;
  }
  if (!(r > 0.0) ||
      std::abs(r * (1.0 + r * r * inv_f2 * (k1 + k2 * r * r * inv_f2)) - r_obs) > 1e-10 * r_obs) {
    return std::nullopt;
  }
  if (!(r * r * inv_f2 < radial_fold_q(k1, k2))) return std::nullopt;  // a root past the fold
  return observed_uv * (r / r_obs);
}

std::optional<Eigen::Vector3d> HyperboloidModel::unproject(const Eigen::Vector2d& pixel) const {
  const std::optional<Eigen::Vector2d> uv = undistort(pixel - principal_point_px);
  if (!uv) return std::nullopt;
  const double a2 = a_m * a_m;
  const double b2 = b_m * b_m;
  const double c = c_m();
  const double f = focal_px;
  const double rho2 = uv->squaredNorm();
  // The line of sight from the lens centre (0,0,-2c) along (u, v, f) meets the mirror at
  // (s u, s v, s f - 2c). Substituting into the mirror equation gives
  //   (a^2 f^2 - b^2 rho^2) s^2 - 2 a^2 f c s + a^4 = 0,
  // whose roots are s = a^2 (f c +- b sqrt(rho^2 + f^2)) / (a^2 f^2 - b^2 rho^2).
  // the papers' Eq. (2): the '+' root is the upper sheet (the mirror; at rho = 0 it gives the
  // vertex Z = b), and the radical is b sqrt(u^2 + v^2 + f^2). (The f sqrt(...) printed in one seed
  // text does not satisfy the mirror equation; tests/camera prove this.)
  const double denom = a2 * f * f - b2 * rho2;
  if (!(denom > 0.0)) return std::nullopt;  // beyond the asymptote: no mirror there
  const double s = a2 * (f * c + b_m * std::sqrt(rho2 + f * f)) / denom;
  // the papers' Eq. (1): r = [s u, s v, s f - 2c], normalised.
  const Eigen::Vector3d r(s * uv->x(), s * uv->y(), s * f - 2.0 * c);
  return r.normalized();
}

std::optional<Eigen::Vector2d> HyperboloidModel::project(
    const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  return project_with(params().data(), point, d_pixel_d_point);
}

double HyperboloidModel::elevation_at_radius(double radius_px) const {
  const std::optional<Eigen::Vector2d> uv = undistort(Eigen::Vector2d(radius_px, 0.0));
  const double rho = uv ? uv->x() : radius_px;
  const double a2 = a_m * a_m;
  const double f = focal_px;
  const double c = c_m();
  const double denom = a2 * f * f - b_m * b_m * rho * rho;
  if (!(denom > 0.0)) return std::atan2(b_m, a_m);  // the asymptote
  const double s = a2 * (f * c + b_m * std::sqrt(rho * rho + f * f)) / denom;
  return std::atan2(s * f - 2.0 * c, s * rho);
}

double HyperboloidModel::mei_xi() const {
  const double c = c_m();
  return 2.0 * b_m * c / std::sqrt(4.0 * b_m * b_m * c * c + a_m * a_m * a_m * a_m);
}

double HyperboloidModel::mei_gamma_px() const {
  const double c = c_m();
  return focal_px * a_m * a_m / std::sqrt(4.0 * b_m * b_m * c * c + a_m * a_m * a_m * a_m);
}

std::optional<ModelProblem> HyperboloidModel::find_problem(double outer_radius_px) const {
  const auto problem = [](std::string field, std::string reason) {
    return std::optional<ModelProblem>(ModelProblem{std::move(field), std::move(reason)});
  };
  if (!(a_m > 0.0) || !std::isfinite(a_m)) return problem("mirror.a", "must be > 0");
  if (!(b_m > 0.0) || !std::isfinite(b_m)) return problem("mirror.b", "must be > 0");
  if (!(focal_px > 0.0) || !std::isfinite(focal_px)) return problem("focal_px", "must be > 0");
  if (!principal_point_px.allFinite()) return problem("principal_point", "must be finite");
  // Radial distortion must be one-to-one over the annulus, or pixels would have two rays.
  const double inv_f2 = 1.0 / (focal_px * focal_px);
  const std::optional<Eigen::Vector2d> outer = undistort(Eigen::Vector2d(outer_radius_px, 0.0));
  if (!outer) return problem("distortion", "not invertible within the valid radius");
  for (int i = 0; i <= 200; ++i) {
    const double r = outer->x() * i / 200.0;
    const double q = r * r * inv_f2;
    if (!(1.0 + q * (3.0 * k1 + 5.0 * k2 * q) > 0.0)) {
      return problem("distortion", "not monotonic within the valid radius");
    }
  }
  const double asymptote_px = a_m * focal_px / b_m;
  if (!(outer->x() < asymptote_px)) {
    return problem("valid_radius_px", "outer radius reaches the mirror's asymptote (a f / b = " +
                                          std::to_string(asymptote_px) +
                                          " px): no mirror is seen there");
  }
  return std::nullopt;
}

}  // namespace omninav

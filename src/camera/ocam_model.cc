#include "camera/ocam_model.h"

#include <algorithm>
#include <cmath>

namespace omninav {
namespace {

double polyval(const std::vector<double>& coeffs, double x, double* derivative = nullptr) {
  double value = 0.0, slope = 0.0;
  for (size_t i = coeffs.size(); i-- > 0;) {
    slope = slope * x + value;
    value = value * x + coeffs[i];
  }
  if (derivative != nullptr) *derivative = slope;
  return value;
}

// d (row, col) / d OCamCalib's (x, y, z) -> d our pixel (col, row) / d our point: rows swapped,
// and our point (x, y, z) is OCamCalib's (y, x, z).
void store_jacobian(const Eigen::Matrix<double, 2, 3>& d_rowcol, Eigen::Matrix<double, 2, 3>* J) {
  for (int i = 0; i < 2; ++i) {
    (*J)(1 - i, 0) = d_rowcol(i, 1);
    (*J)(1 - i, 1) = d_rowcol(i, 0);
    (*J)(1 - i, 2) = d_rowcol(i, 2);
  }
}

}  // namespace

double OcamModel::elevation(double r, double* d_elevation_d_r) const {
  double d_ss = 0.0;
  const double z = polyval(ss, r, &d_ss);
  if (d_elevation_d_r != nullptr) *d_elevation_d_r = (r * d_ss - z) / (r * r + z * z);
  return std::atan2(z, r);
}

void OcamModel::set_domain(int width_px, int height_px) {
  // The farthest image corner from the centre, in the affine-corrected (xp, yp) plane.
  double far = 0.0;
  const double invdet = 1.0 / (c - d * e);
  for (const double row : {-0.5, height_px - 0.5}) {
    for (const double col : {-0.5, width_px - 0.5}) {
      const double xp = invdet * ((row - xc_row) - d * (col - yc_col));
      const double yp = invdet * (-e * (row - xc_row) + c * (col - yc_col));
      far = std::max(far, std::hypot(xp, yp));
    }
  }
  // Walk out until the elevation stops increasing (the polynomial turns over).
  const int steps = 2000;
  max_radius = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double r = far * i / steps;
    double slope = 0.0;
    elevation(r, &slope);
    if (!(slope > 0.0)) break;
    max_radius = r;
  }
}

std::optional<Eigen::Vector3d> OcamModel::unproject(const Eigen::Vector2d& pixel) const {
  const double row = pixel.y(), col = pixel.x();
  const double invdet = 1.0 / (c - d * e);
  const double xp = invdet * ((row - xc_row) - d * (col - yc_col));
  const double yp = invdet * (-e * (row - xc_row) + c * (col - yc_col));
  const double r = std::hypot(xp, yp);
  if (!(r <= max_radius)) return std::nullopt;
  const double zp = polyval(ss, r);
  // OCamCalib's (xp, yp, zp) as ours: (yp, xp, zp).
  return Eigen::Vector3d(yp, xp, zp).normalized();
}

std::optional<Eigen::Vector2d> OcamModel::project(
    const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  // OCamCalib's vector: (x, y, z) = (point.y, point.x, point.z).
  const Eigen::Vector2d q(point.y(), point.x());
  const double z = point.z();
  const double nq = q.norm();
  const double theta = std::atan2(z, nq);
  if (!(nq > 0.0) && !(z < 0.0)) return std::nullopt;
  Eigen::Matrix2d A;
  A << c, d, e, 1.0;
  if (!(nq > 0.0)) {
    // Straight down the axis: the centre. Near it theta + pi/2 = |q| / |z| and r = (theta + pi/2)
    // / elevation'(0), so (x, y) = q / (|z| elevation'(0)).
    if (d_pixel_d_point != nullptr) {
      double slope0 = 0.0;
      elevation(0.0, &slope0);
      Eigen::Matrix<double, 2, 3> d_xy = Eigen::Matrix<double, 2, 3>::Zero();
      d_xy.leftCols<2>() = Eigen::Matrix2d::Identity() / (-z * slope0);
      store_jacobian(A * d_xy, d_pixel_d_point);
    }
    return center_px();
  }
  double lo = 0.0, hi = max_radius;
  if (!(theta >= elevation(lo) && theta <= elevation(hi))) return std::nullopt;
  // Safeguarded Newton on elevation(r) = theta (elevation increases strictly on [0, max_radius]).
  double r = invpol.empty() ? 0.5 * hi : std::clamp(polyval(invpol, theta), lo, hi);
  double slope = 0.0;
  for (int iter = 0; iter < 100; ++iter) {
    const double f = elevation(r, &slope) - theta;
    if (f > 0.0)
      hi = r;
    else
      lo = r;
    if (std::abs(f) < 1e-15) break;
    double next = r - f / slope;
    if (!(slope > 0.0) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - r) < 1e-13 * (1.0 + r)) {
      r = next;
      break;
    }
    r = next;
  }
  elevation(r, &slope);
  const Eigen::Vector2d unit = q / nq;
  const Eigen::Vector2d xy = unit * r;
  const Eigen::Vector2d rowcol = A * xy + Eigen::Vector2d(xc_row, yc_col);
  if (d_pixel_d_point != nullptr) {
    // d theta / d(q, z), d r = d theta / elevation'(r), d unit / d q = (I - u u^T) / |q|.
    const double s2 = nq * nq + z * z;
    Eigen::Matrix<double, 1, 3> d_theta;
    d_theta << -z / s2 * unit.x(), -z / s2 * unit.y(), nq / s2;
    Eigen::Matrix<double, 2, 3> d_xy = unit * (d_theta / slope);
    d_xy.leftCols<2>() += r * (Eigen::Matrix2d::Identity() - unit * unit.transpose()) / nq;
    store_jacobian(A * d_xy, d_pixel_d_point);
  }
  return Eigen::Vector2d(rowcol.y(), rowcol.x());
}

std::optional<Eigen::Vector2d> OcamModel::project_invpol(const Eigen::Vector3d& point) const {
  if (invpol.empty()) return std::nullopt;
  const double x = point.y(), y = point.x(), z = point.z();
  const double norm = std::hypot(x, y);
  if (norm == 0.0) return center_px();
  const double rho = polyval(invpol, std::atan(z / norm));
  const double xs = x / norm * rho, ys = y / norm * rho;
  return Eigen::Vector2d(xs * e + ys + yc_col, xs * c + ys * d + xc_row);
}

std::optional<ModelProblem> OcamModel::find_problem() const {
  const auto problem = [](const char* field, const char* reason) {
    return std::optional<ModelProblem>(ModelProblem{field, reason});
  };
  if (ss.size() < 2) return problem("ocam.ss", "needs at least 2 coefficients");
  // The toolbox fits ss of degree 4 or so and invpol of some 10-20 terms; a polynomial far longer
  // is not a calibration, and evaluating one over the image would not end in reasonable time.
  if (ss.size() > kMaxOcamCoefficients)
    return problem("ocam.ss", "more than 32 coefficients (OCamCalib fits degree 4 or so)");
  if (invpol.size() > kMaxOcamCoefficients)
    return problem("ocam.invpol", "more than 32 coefficients (OCamCalib fits some 10-20)");
  for (const double v : ss) {
    if (!std::isfinite(v)) return problem("ocam.ss", "coefficients must be finite");
  }
  if (!(ss[0] < 0.0)) {
    return problem(
        "ocam.ss",
        "ss[0] must be < 0 (the image centre looks along -z, toward the mirror's vertex)");
  }
  for (const double v : invpol) {
    if (!std::isfinite(v)) return problem("ocam.invpol", "coefficients must be finite");
  }
  if (!std::isfinite(xc_row) || !std::isfinite(yc_col))
    return problem("ocam.center", "must be finite");
  if (!std::isfinite(c) || !std::isfinite(d) || !std::isfinite(e) ||
      !(std::abs(c - d * e) > 1e-9)) {
    return problem("ocam.affine", "c, d, e must be finite with c - d e != 0");
  }
  return std::nullopt;
}

}  // namespace omninav

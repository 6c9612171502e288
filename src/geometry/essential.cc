#include "geometry/essential.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

namespace omninav {
namespace {

template <typename F>
void for_each_index(const std::vector<int>& subset, size_t n, F&& f) {
  if (subset.empty()) {
    for (size_t i = 0; i < n; ++i) f(static_cast<int>(i));
  } else {
    for (int i : subset) f(i);
  }
}

}  // namespace

int essential_8pt(const Bearings& r0, const Bearings& r1, const std::vector<int>& subset,
                  Eigen::Matrix3d* E) {
  const size_t n = subset.empty() ? r0.size() : subset.size();
  if (n < 8 || r0.size() != r1.size()) return 0;
  // U^T U accumulated directly (9x9), from rows
  // u = [x x', y x', z x', x y', y y', z y', x z', y z', z z'] (the papers' Eq. (4)), r = r0, r' =
  // r1.
  Eigen::Matrix<double, 9, 9> utu = Eigen::Matrix<double, 9, 9>::Zero();
  for_each_index(subset, r0.size(), [&](int i) {
    const Eigen::Vector3d& a = r0[i];
    const Eigen::Vector3d& b = r1[i];
    Eigen::Matrix<double, 9, 1> u;
    u << a.x() * b.x(), a.y() * b.x(), a.z() * b.x(), a.x() * b.y(), a.y() * b.y(), a.z() * b.y(),
        a.x() * b.z(), a.y() * b.z(), a.z() * b.z();
    utu.selfadjointView<Eigen::Lower>().rankUpdate(u);
  });
  // the papers' Eq. (5): e = argmin |U e|, |e| = 1: the eigenvector of the smallest eigenvalue of
  // U^T U.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(
      utu.selfadjointView<Eigen::Lower>());
  if (eig.info() != Eigen::Success) return 0;
  // A second (near-)zero eigenvalue means the pairs do not determine E (degenerate sample).
  const double scale = std::max(eig.eigenvalues()(8), 1e-300);
  if (eig.eigenvalues()(1) < 1e-14 * scale) return 0;
  const Eigen::Matrix<double, 9, 1> e = eig.eigenvectors().col(0);
  Eigen::Matrix3d m;
  m << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  *E = closest_essential(m);
  return 1;
}

Eigen::Matrix3d closest_essential(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal() * svd.matrixV().transpose();
}

std::array<Rigid3d, 4> decompose_essential(const Eigen::Matrix3d& E) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  Eigen::Matrix3d V = svd.matrixV();
  // The third singular value is zero, so flipping the last singular vectors keeps E and makes
  // both U and V proper rotations.
  if (U.determinant() < 0) U.col(2) *= -1.0;
  if (V.determinant() < 0) V.col(2) *= -1.0;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d Ra = U * W * V.transpose();
  const Eigen::Matrix3d Rb = U * W.transpose() * V.transpose();
  const Eigen::Vector3d t = U.col(2);
  return {Rigid3d{Ra, t}, Rigid3d{Ra, -t}, Rigid3d{Rb, t}, Rigid3d{Rb, -t}};
}

bool triangulate_depths(const Rigid3d& cam1_from_cam0, const Eigen::Vector3d& r0,
                        const Eigen::Vector3d& r1, double* d0, double* d1) {
  // Midpoint: minimise |d1 r1 - (d0 a + t)|^2 with a = R r0 (both unit):
  //   d0 - c d1 = -a.t,  -c d0 + d1 = b.t,  c = a.b.
  const Eigen::Vector3d a = cam1_from_cam0.rotation * r0;
  const Eigen::Vector3d& t = cam1_from_cam0.translation;
  const double c = a.dot(r1);
  const double det = 1.0 - c * c;
  if (!(det > 1e-14)) return false;
  const double at = a.dot(t), bt = r1.dot(t);
  *d0 = (-at + c * bt) / det;
  *d1 = (bt - c * at) / det;
  return true;
}

int count_in_front(const Rigid3d& cam1_from_cam0, const Bearings& r0, const Bearings& r1,
                   const std::vector<int>& subset) {
  int in_front = 0;
  for_each_index(subset, r0.size(), [&](int i) {
    double d0, d1;
    if (triangulate_depths(cam1_from_cam0, r0[i], r1[i], &d0, &d1) && d0 > 0.0 && d1 > 0.0) {
      ++in_front;
    }
  });
  return in_front;
}

int pose_from_essential(const Eigen::Matrix3d& E, const Bearings& r0, const Bearings& r1,
                        const std::vector<int>& subset, Rigid3d* cam1_from_cam0) {
  int best = -1;
  for (const Rigid3d& candidate : decompose_essential(E)) {
    const int in_front = count_in_front(candidate, r0, r1, subset);
    if (in_front > best) {
      best = in_front;
      *cam1_from_cam0 = candidate;
    }
  }
  return best;
}

double algebraic_residual(const Eigen::Matrix3d& E, const Eigen::Vector3d& r0,
                          const Eigen::Vector3d& r1) {
  return std::abs(r1.dot(E * r0));
}

double angular_residual(const Eigen::Matrix3d& E, const Eigen::Vector3d& r0,
                        const Eigen::Vector3d& r1) {
  // Sine of the angle between a ray and the other ray's epipolar plane (~ the angle itself at
  // the sizes that matter for inlier tests); zero when a ray sits on the epipole.
  const Eigen::Vector3d n1 = E * r0;
  const Eigen::Vector3d n0 = E.transpose() * r1;
  const double l1 = n1.norm(), l0 = n0.norm();
  const double s = r1.dot(n1);  // = r0 . n0
  const double e1 = l1 > 1e-12 ? std::abs(s) / l1 : 0.0;
  const double e0 = l0 > 1e-12 ? std::abs(s) / l0 : 0.0;
  return 0.5 * (e0 + e1);
}

Eigen::Matrix3d rotation_from_bearings(const Bearings& r0, const Bearings& r1,
                                       const std::vector<int>& subset) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for_each_index(subset, r0.size(), [&](int i) { m += r1[i] * r0[i].transpose(); });
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d d(1.0, 1.0, (svd.matrixU() * svd.matrixV().transpose()).determinant());
  return svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
}

}  // namespace omninav

#include "geometry/planar_motion.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "common/error.h"
#include "geometry/essential.h"
#include "geometry/ransac_impl.h"

namespace omninav {

namespace {

// The four unknowns e = (e1, e2, e3, e4) of a level-frame planar essential matrix.
using PlanarEntries = Eigen::Vector4d;

// One pair's row u of u^T e = r1^T E r0 = 0.
PlanarEntries planar_row(const Eigen::Vector3d& r0, const Eigen::Vector3d& r1) {
  return {r1.x() * r0.z(), r1.y() * r0.z(), r1.z() * r0.x(), r1.z() * r0.y()};
}

// The constraint's quadratic form: q(e, e) = e1^2 + e2^2 - e3^2 - e4^2 = 0 on planar motions.
double planar_form(const PlanarEntries& u, const PlanarEntries& v) {
  return u(0) * v(0) + u(1) * v(1) - u(2) * v(2) - u(3) * v(3);
}

// E from its entries, scaled to |(e1, e2)| = |(e3, e4)| = 1 (||E||_F^2 = 2); false when either
// half vanishes (no motion fits).
bool planar_matrix(const PlanarEntries& e, Eigen::Matrix3d* E) {
  const double na = e.head<2>().norm(), nb = e.tail<2>().norm();
  if (!(na > 1e-12 && nb > 1e-12)) return false;
  E->setZero();
  (*E)(0, 2) = e(0) / na;
  (*E)(1, 2) = e(1) / na;
  (*E)(2, 0) = e(2) / nb;
  (*E)(2, 1) = e(3) / nb;
  return true;
}

int planar_minimal(const PlanarEntries& u0, const PlanarEntries& u1,
                   std::vector<Eigen::Matrix3d>* Es) {
  // The two rows padded to a square matrix: the same right singular vectors, and a square
  // JacobiSVD needs no QR preconditioner (a 2 x 4 one costs seconds of compile time).
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.row(0) = u0.transpose();
  A.row(1) = u1.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix4d, Eigen::NoQRPreconditioner> svd(A, Eigen::ComputeFullV);
  const PlanarEntries n1 = svd.matrixV().col(2), n2 = svd.matrixV().col(3);
  // e = alpha n1 + beta n2 on the constraint: q11 alpha^2 + 2 q12 alpha beta + q22 beta^2 = 0.
  const double q11 = planar_form(n1, n1), q12 = planar_form(n1, n2), q22 = planar_form(n2, n2);
  if (std::max(std::abs(q11), std::abs(q22)) < 1e-15) return 0;  // degenerate pairs
  const double disc = q12 * q12 - q11 * q22;
  if (disc < 0.0) return 0;  // noise moved the pairs off every planar motion
  const double root = std::sqrt(disc);
  int written = 0;
  for (const double sign : {1.0, -1.0}) {
    const PlanarEntries e = std::abs(q22) >= std::abs(q11)
                                ? PlanarEntries(n1 + ((-q12 + sign * root) / q22) * n2)
                                : PlanarEntries(((-q12 + sign * root) / q11) * n1 + n2);
    Eigen::Matrix3d E;
    if (planar_matrix(e, &E)) {
      Es->push_back(E);
      ++written;
    }
    if (root == 0.0) break;  // a double root: one solution
  }
  return written;
}

// Least squares: min e^T M e over e = (cos a, sin a, cos b, sin b) (the constraint with the scale
// fixed), from the smallest eigenvector of M = sum u u^T with each half normalised, by Newton on
// (a, b).
int planar_least_squares(const Eigen::Matrix4d& M, std::vector<Eigen::Matrix3d>* Es) {
  // M is symmetric positive semi-definite: its singular vectors are its eigenvectors, the last
  // one the smallest's (the same square JacobiSVD as planar_minimal's: compiled once).
  const Eigen::JacobiSVD<Eigen::Matrix4d, Eigen::NoQRPreconditioner> svd(M, Eigen::ComputeFullV);
  const PlanarEntries e0 = svd.matrixV().col(3);
  if (!(e0.head<2>().norm() > 1e-12 && e0.tail<2>().norm() > 1e-12)) return 0;
  Eigen::Vector2d angles(std::atan2(e0(1), e0(0)), std::atan2(e0(3), e0(2)));
  const auto entries = [](const Eigen::Vector2d& x) {
    return PlanarEntries(std::cos(x(0)), std::sin(x(0)), std::cos(x(1)), std::sin(x(1)));
  };
  constexpr int kNewtonSteps = 8;  // from the eigenvector start it converges in 2-4
  for (int step = 0; step < kNewtonSteps; ++step) {
    const PlanarEntries e = entries(angles);
    const PlanarEntries da(-e(1), e(0), 0.0, 0.0), db(0.0, 0.0, -e(3), e(2));
    const PlanarEntries daa(-e(0), -e(1), 0.0, 0.0), dbb(0.0, 0.0, -e(2), -e(3));
    const Eigen::Vector2d g(da.dot(M * e), db.dot(M * e));
    Eigen::Matrix2d H;
    H << daa.dot(M * e) + da.dot(M * da), da.dot(M * db), da.dot(M * db),
        dbb.dot(M * e) + db.dot(M * db);
    if (!(H.determinant() > 0.0 && H.trace() > 0.0)) break;  // not a minimum's basin: stop
    const Eigen::Vector2d delta = H.ldlt().solve(g);
    angles -= delta;
    if (delta.norm() < 1e-12) break;
  }
  Eigen::Matrix3d E;
  if (!planar_matrix(entries(angles), &E)) return 0;
  Es->push_back(E);
  return 1;
}

// RANSAC estimator for the planar essential matrix (level-frame bearings).
class PlanarEstimator : public EpipolarEstimatorBase {
 public:
  static constexpr int kSampleSize = 2;
  using EpipolarEstimatorBase::EpipolarEstimatorBase;

  void fit_minimal(const std::vector<int>& sample, std::vector<Model>* models) const {
    essential_planar(r0_, r1_, sample, models);
  }

  bool fit_nonminimal(const std::vector<int>& inliers, Model* model) const {
    if (inliers.size() < 3) return false;
    std::vector<Model> fits;
    if (essential_planar(r0_, r1_, inliers, &fits) != 1) return false;
    *model = fits.front();
    return true;
  }
};

}  // namespace

// The shortest rotation taking up_cam to +z, about their cross product (Quaternion::
// FromTwoVectors instantiates a 2 x 3 SVD for the opposite case: seconds of compile time).
Eigen::Matrix3d level_from_cam(const Eigen::Vector3d& up_cam) {
  const Eigen::Vector3d u = up_cam.normalized();
  const Eigen::Vector3d axis = u.cross(Eigen::Vector3d::UnitZ());
  const double sin_angle = axis.norm(), cos_angle = u.z();
  if (sin_angle < 1e-12) {  // already up, or upside down: half a turn about x
    return cos_angle > 0.0 ? Eigen::Matrix3d::Identity()
                           : Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  }
  return Eigen::AngleAxisd(std::atan2(sin_angle, cos_angle), axis / sin_angle).toRotationMatrix();
}

int essential_planar(const Bearings& r0, const Bearings& r1, const std::vector<int>& subset,
                     std::vector<Eigen::Matrix3d>* Es) {
  const size_t count = subset.empty() ? r0.size() : subset.size();
  const auto index = [&](size_t j) { return subset.empty() ? static_cast<int>(j) : subset[j]; };
  if (count < 2 || r0.size() != r1.size()) return 0;
  if (count == 2) {
    return planar_minimal(planar_row(r0[index(0)], r1[index(0)]),
                          planar_row(r0[index(1)], r1[index(1)]), Es);
  }
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  for (size_t j = 0; j < count; ++j) {
    const PlanarEntries u = planar_row(r0[index(j)], r1[index(j)]);
    M += u * u.transpose();
  }
  return planar_least_squares(M, Es);
}

int pose_from_planar_essential(const Eigen::Matrix3d& E, const Bearings& r0, const Bearings& r1,
                               const std::vector<int>& subset, Rigid3d* cam1_from_cam0) {
  const double na = std::hypot(E(0, 2), E(1, 2));
  if (!(na > 0.0)) return -1;
  const double tx = -E(1, 2) / na, ty = E(0, 2) / na;
  const double e3 = E(2, 0) / na, e4 = E(2, 1) / na;
  // (e3, e4) = [[-ty, tx], [tx, ty]] (cos, sin); that matrix is its own inverse for |t| = 1.
  const double angle = std::atan2(tx * e3 + ty * e4, -ty * e3 + tx * e4);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  int best = -1;
  for (const double sign : {1.0, -1.0}) {
    const Rigid3d candidate{R, sign * Eigen::Vector3d(tx, ty, 0.0)};
    const int in_front = count_in_front(candidate, r0, r1, subset);
    if (in_front > best) {
      best = in_front;
      *cam1_from_cam0 = candidate;
    }
  }
  return best;
}

std::optional<RelativePose> ransac_planar_relative_pose(const Bearings& r0, const Bearings& r1,
                                                        const Eigen::Vector3d& up_cam,
                                                        const RansacOptions& options,
                                                        int min_inliers) {
  options.check();
  // A caller's bug, not input: the options that carry the vertical check it (RelativePoseOptions).
  if (!(up_cam.norm() > 0.0)) {
    throw std::invalid_argument("ransac_planar_relative_pose: up_cam must be non-zero");
  }
  min_inliers = std::max(min_inliers, 3);
  if (r0.size() != r1.size() || static_cast<int>(r0.size()) < min_inliers) return std::nullopt;
  const Eigen::Matrix3d L = level_from_cam(up_cam);
  Bearings l0(r0.size()), l1(r1.size());
  for (size_t i = 0; i < r0.size(); ++i) {
    l0[i] = L * r0[i];
    l1[i] = L * r1[i];
  }
  const PlanarEstimator estimator(l0, l1, options.residual);
  RelativePose result;
  Eigen::Matrix3d E_level;
  result.report = ransac(estimator, options, &E_level);
  if (result.report.num_inliers < min_inliers) return std::nullopt;
  Rigid3d level1_from_level0;
  if (pose_from_planar_essential(E_level, l0, l1, result.report.inliers(), &level1_from_level0) <
      1) {
    return std::nullopt;
  }
  // In the camera frame: cam1_from_cam0 = L^T level1_from_level0 L, and E likewise.
  result.E = L.transpose() * E_level * L;
  result.cam1_from_cam0 = {L.transpose() * level1_from_level0.rotation * L,
                           L.transpose() * level1_from_level0.translation};
  return result;
}

std::string to_string(RelativePoseSolver solver) {
  switch (solver) {
    case RelativePoseSolver::kEightPoint:
      return "8point";
    case RelativePoseSolver::kPlanar:
      return "planar";
    case RelativePoseSolver::kAuto:
      return "auto";
  }
  return "unknown";
}

std::optional<RelativePoseSolver> parse_relative_pose_solver(const std::string& name) {
  for (const RelativePoseSolver s :
       {RelativePoseSolver::kEightPoint, RelativePoseSolver::kPlanar, RelativePoseSolver::kAuto}) {
    if (to_string(s) == name) return s;
  }
  return std::nullopt;
}

void RelativePoseOptions::check() const {
  ransac.check();
  if (!(up_cam.norm() > 0.0) || !up_cam.allFinite()) {
    throw_input_error("relative pose options", 0, "up_cam", "must be a non-zero vector");
  }
  if (eight_point_min_inliers < 8) {
    throw_input_error("relative pose options", 0, "eight_point_min_inliers", "must be >= 8");
  }
  if (!(eight_point_min_gain >= 0.0)) {
    throw_input_error("relative pose options", 0, "eight_point_min_gain", "must be >= 0");
  }
}

std::optional<SolvedRelativePose> estimate_relative_pose(const Bearings& r0, const Bearings& r1,
                                                         const RelativePoseOptions& options) {
  options.check();
  if (options.solver == RelativePoseSolver::kEightPoint) {
    auto pose = ransac_relative_pose(r0, r1, options.ransac);
    if (!pose) return std::nullopt;
    return SolvedRelativePose{std::move(*pose), RelativePoseSolver::kEightPoint};
  }
  auto planar = ransac_planar_relative_pose(r0, r1, options.up_cam, options.ransac);
  if (options.solver == RelativePoseSolver::kAuto &&
      static_cast<int>(r0.size()) >= options.eight_point_min_inliers) {
    // Six degrees of freedom when the pairs are enough for them and they explain clearly more
    // pairs than the planar model: the motion was not planar about up_cam.
    auto general = ransac_relative_pose(r0, r1, options.ransac);
    if (general && (!planar || general->report.num_inliers >= (1.0 + options.eight_point_min_gain) *
                                                                  planar->report.num_inliers)) {
      return SolvedRelativePose{std::move(*general), RelativePoseSolver::kEightPoint};
    }
  }
  if (!planar) return std::nullopt;
  return SolvedRelativePose{std::move(*planar), RelativePoseSolver::kPlanar};
}

}  // namespace omninav

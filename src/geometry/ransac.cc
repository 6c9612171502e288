#include "geometry/ransac.h"

#include "common/error.h"
#include "geometry/essential.h"
#include "geometry/ransac_impl.h"

namespace omninav {

std::string to_string(EpipolarResidual residual) {
  return residual == EpipolarResidual::kAlgebraic ? "algebraic" : "angular";
}

void declare_options(OptionTable& t, RansacOptions& o) {
  t.add("max_iterations", &o.max_iterations, "RANSAC iterations at most", Bounds::in(1, 1000000));
  t.add("min_iterations", &o.min_iterations, "RANSAC iterations at least (<= max_iterations)",
        Bounds::in(0, 1000000));
  t.add("confidence", &o.confidence, "adaptive stop: P(an all-inlier sample was drawn)",
        Bounds::between(0, 1));
  t.add("adaptive", &o.adaptive,
        "stop at the confidence; false: always run max_iterations (like-for-like comparisons)");
  t.add_named(
      "residual", &o.residual, {EpipolarResidual::kAlgebraic, EpipolarResidual::kAngular},
      [](EpipolarResidual r) { return to_string(r); },
      "inlier measure: algebraic |r1^T E r0| (unitless) or angular (mean angle to the epipolar "
      "planes, rad)");
  t.add("threshold", &o.threshold, "inlier threshold, in the residual's unit",
        Bounds::above_to(0, 1));
  t.add("refine_rounds", &o.refine_rounds,
        "re-estimate on all inliers, re-select inliers, this many times", Bounds::in(0, 100));
  // not options: seed (the run's --seed sets it; a table holds no 64-bit integers)
}

void RansacOptions::check() const {
  check_declared(*this, "ransac options");
  if (min_iterations > max_iterations) {
    throw_input_error("ransac options", 0, "min_iterations", "must be in [0, max_iterations]");
  }
}

std::vector<int> RansacReport::inliers() const {
  std::vector<int> indices;
  for (size_t i = 0; i < inlier_mask.size(); ++i) {
    if (inlier_mask[i]) indices.push_back(static_cast<int>(i));
  }
  return indices;
}

double epipolar_residual(EpipolarResidual kind, const Eigen::Matrix3d& E, const Eigen::Vector3d& r0,
                         const Eigen::Vector3d& r1) {
  return kind == EpipolarResidual::kAngular ? angular_residual(E, r0, r1)
                                            : algebraic_residual(E, r0, r1);
}

namespace {

// RANSAC estimator for the essential matrix from bearing pairs (8-point, the papers' Eq. (3)-(5)).
class EssentialEstimator : public EpipolarEstimatorBase {
 public:
  static constexpr int kSampleSize = 8;
  using EpipolarEstimatorBase::EpipolarEstimatorBase;

  void fit_minimal(const std::vector<int>& sample, std::vector<Model>* models) const {
    Model E;
    if (essential_8pt(r0_, r1_, sample, &E) == 1) models->push_back(E);
  }

  bool fit_nonminimal(const std::vector<int>& inliers, Model* model) const {
    return essential_8pt(r0_, r1_, inliers, model) == 1;
  }
};

}  // namespace

std::optional<RelativePose> ransac_relative_pose(const Bearings& r0, const Bearings& r1,
                                                 const RansacOptions& options) {
  options.check();
  if (r0.size() != r1.size() || r0.size() < 8) return std::nullopt;
  const EssentialEstimator estimator(r0, r1, options.residual);
  RelativePose result;
  result.report = ransac(estimator, options, &result.E);
  if (result.report.num_inliers < 8) return std::nullopt;
  if (pose_from_essential(result.E, r0, r1, result.report.inliers(), &result.cam1_from_cam0) < 1) {
    return std::nullopt;
  }
  return result;
}

}  // namespace omninav

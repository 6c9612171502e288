#include "geometry/ransac.h"

#include "common/error.h"
#include "geometry/essential.h"
#include "geometry/ransac_impl.h"

namespace omninav {

void RansacOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw_input_error("ransac options", 0, field, why);
  };
  if (max_iterations < 1) bad("max_iterations", "must be >= 1");
  if (min_iterations < 0 || min_iterations > max_iterations) {
    bad("min_iterations", "must be in [0, max_iterations]");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) bad("confidence", "must be in (0, 1)");
  if (!(threshold > 0.0)) bad("threshold", "must be > 0");
  if (refine_rounds < 0) bad("refine_rounds", "must be >= 0");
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

// RANSAC estimator for the essential matrix from bearing pairs (8-point, seed Eq. (3)-(5)).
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

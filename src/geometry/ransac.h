#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/options.h"
#include "geometry/bearing.h"
#include "geometry/rigid3.h"

namespace omninav {

enum class EpipolarResidual {
  kAlgebraic,  // |r1^T E r0| < threshold ([IAS-12] Eq. (4)); threshold is unitless
  kAngular,    // mean angle to the epipolar planes < threshold; threshold in radians
};
std::string to_string(EpipolarResidual residual);  // "algebraic" or "angular"

// A pair's residual under E by the chosen measure (essential.h: algebraic_residual,
// angular_residual).
double epipolar_residual(EpipolarResidual kind, const Eigen::Matrix3d& E, const Eigen::Vector3d& r0,
                         const Eigen::Vector3d& r1);

struct RansacOptions {
  int max_iterations = 1000;
  int min_iterations = 20;
  double confidence = 0.999;  // adaptive stop: P(an all-inlier sample was drawn)
  bool adaptive = true;       // false: always run max_iterations (for like-for-like comparisons)
  EpipolarResidual residual = EpipolarResidual::kAngular;
  double threshold = 0.01;  // see EpipolarResidual; 0.01 rad is about 2 px of the default camera
  int refine_rounds = 2;    // re-estimate on all inliers, re-select inliers, this many times
  uint64_t seed = 0;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, RansacOptions& o);

struct RansacReport {
  int iterations = 0;
  int num_inliers = 0;
  std::vector<char> inlier_mask;  // one per correspondence

  std::vector<int> inliers() const;  // the indices where inlier_mask is set
};

struct RelativePose {
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();  // r1^T E r0 = 0
  Rigid3d cam1_from_cam0;                       // |t| = 1
  RansacReport report;
};

// [IAS-12] §3.2: repeated minimal 8-point fits on random samples, inliers by the residual under the
// threshold, the model with the most inliers re-estimated on all of them. Reproducible for a
// given options.seed. nullopt when fewer than 8 pairs or no model gathers 8 inliers.
std::optional<RelativePose> ransac_relative_pose(const Bearings& r0, const Bearings& r1,
                                                 const RansacOptions& options);

}  // namespace omninav

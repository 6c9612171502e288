#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "geometry/ransac.h"

namespace omninav {

// What every two-view epipolar estimator shares: the pairs and the residual (RansacOptions::
// residual). Estimators add kSampleSize, fit_minimal and fit_nonminimal.
class EpipolarEstimatorBase {
 public:
  using Model = Eigen::Matrix3d;

  EpipolarEstimatorBase(const Bearings& r0, const Bearings& r1, EpipolarResidual residual)
      : r0_(r0), r1_(r1), residual_(residual) {}

  int num_data() const { return static_cast<int>(r0_.size()); }
  double residual(const Model& E, int i) const {
    return epipolar_residual(residual_, E, r0_[i], r1_[i]);
  }

 protected:
  const Bearings& r0_;
  const Bearings& r1_;
  EpipolarResidual residual_;
};

// The one generic robust loop (after PoseLib's ransac_impl.h). An Estimator provides
//   using Model = ...;
//   static constexpr int kSampleSize;
//   int num_data() const;
//   void fit_minimal(const std::vector<int>& sample, std::vector<Model>* models) const;
//   bool fit_nonminimal(const std::vector<int>& inliers, Model* model) const;
//   double residual(const Model& model, int i) const;
// Score: the inlier count (residual < threshold), ties broken by the smaller sum of inlier
// residuals. The best model is re-estimated on all its inliers `refine_rounds` times ([IAS-12]
// §3.2), keeping a refit only when it does not lose inliers.
template <typename Estimator>
RansacReport ransac(const Estimator& estimator, const RansacOptions& options,
                    typename Estimator::Model* best_model) {
  using Model = typename Estimator::Model;
  constexpr int k = Estimator::kSampleSize;
  const int n = estimator.num_data();
  RansacReport report;
  report.inlier_mask.assign(n, 0);
  if (n < k) return report;

  const auto score = [&](const Model& model, int* inliers, double* cost) {
    *inliers = 0;
    *cost = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = estimator.residual(model, i);
      if (r < options.threshold) {
        ++*inliers;
        *cost += r;
      }
    }
  };

  std::mt19937_64 rng(options.seed);
  std::vector<int> pool(n);
  std::iota(pool.begin(), pool.end(), 0);
  std::vector<int> sample(k);
  std::vector<Model> models;
  int best_inliers = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  int needed = options.max_iterations;
  int iter = 0;
  for (; iter < options.max_iterations && iter < needed; ++iter) {
    // Partial Fisher-Yates: k distinct indices.
    for (int j = 0; j < k; ++j) {
      std::uniform_int_distribution<int> pick(j, n - 1);
      std::swap(pool[j], pool[pick(rng)]);
      sample[j] = pool[j];
    }
    models.clear();
    estimator.fit_minimal(sample, &models);
    for (const Model& model : models) {
      int inliers;
      double cost;
      score(model, &inliers, &cost);
      if (inliers > best_inliers || (inliers == best_inliers && cost < best_cost)) {
        best_inliers = inliers;
        best_cost = cost;
        *best_model = model;
        if (options.adaptive) {
          const double w = static_cast<double>(inliers) / n;
          const double p_good = std::pow(w, k);
          if (p_good >= 1.0 - 1e-12) {
            needed = options.min_iterations;
          } else if (p_good > 0.0) {
            const double iters = std::log(1.0 - options.confidence) / std::log(1.0 - p_good);
            needed = std::max(options.min_iterations,
                              static_cast<int>(std::min<double>(iters, options.max_iterations)));
          }
        }
      }
    }
  }
  report.iterations = iter;
  if (best_inliers < k) {
    report.num_inliers = std::max(best_inliers, 0);
    return report;
  }

  const auto collect = [&](const Model& model) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i) {
      if (estimator.residual(model, i) < options.threshold) idx.push_back(i);
    }
    return idx;
  };
  std::vector<int> inliers = collect(*best_model);
  for (int round = 0; round < options.refine_rounds; ++round) {
    Model refit;
    if (!estimator.fit_nonminimal(inliers, &refit)) break;
    std::vector<int> refit_inliers = collect(refit);
    if (refit_inliers.size() < inliers.size()) break;
    const bool same = refit_inliers == inliers;
    *best_model = refit;
    inliers = std::move(refit_inliers);
    if (same) break;
  }
  report.num_inliers = static_cast<int>(inliers.size());
  for (int i : inliers) report.inlier_mask[i] = 1;
  return report;
}

}  // namespace omninav

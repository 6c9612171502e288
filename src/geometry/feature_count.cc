#include "geometry/feature_count.h"

namespace omninav {

std::optional<double> outlier_slope(const std::vector<int>& feature_counts,
                                    const std::vector<int>& outlier_counts, int k, int a) {
  if (feature_counts.empty() || feature_counts.size() != outlier_counts.size() || a <= 0) {
    return std::nullopt;
  }
  if (k + a > feature_counts.back()) return std::nullopt;  // the window must be fully sampled
  double n = 0, si = 0, so = 0, sio = 0, sii = 0;
  for (size_t j = 0; j < feature_counts.size(); ++j) {
    const double i = feature_counts[j];
    if (i < k || i > k + a) continue;
    const double o = outlier_counts[j];
    n += 1;
    si += i;
    so += o;
    sio += i * o;
    sii += i * i;
  }
  const double denom = n * sii - si * si;
  if (n < 2 || denom <= 0) return std::nullopt;
  return (n * sio - si * so) / denom;
}

std::optional<int> choose_feature_count(const std::vector<int>& feature_counts,
                                        const std::vector<int>& outlier_counts, int a, double t) {
  std::optional<int> best;
  for (int k : feature_counts) {
    const auto slope = outlier_slope(feature_counts, outlier_counts, k, a);
    if (slope && *slope < t) best = k;
  }
  return best;
}

}  // namespace omninav

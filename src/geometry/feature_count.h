#pragma once

#include <optional>
#include <vector>

namespace omninav {

// [IAS-12] §3.3, Eq. (5): the least-squares slope of the outlier count O_i against the number of
// extracted features i over the window i in [k, k + a],
//   zeta(k) = ((a+1) sum i O_i - sum i sum O_i) / ((a+1) sum i^2 - (sum i)^2),
// evaluated on a sampled curve: `feature_counts` (increasing) and the `outlier_counts` measured
// with them; the sums run over the samples inside the window. nullopt when the window holds fewer
// than two samples or runs past the last sample.
std::optional<double> outlier_slope(const std::vector<int>& feature_counts,
                                    const std::vector<int>& outlier_counts, int k, int a);

// [IAS-12] Eq. (6): the largest sampled k with zeta(k) < t: the most features that still keep the
// outlier increase per extra feature below t. nullopt when no window qualifies.
std::optional<int> choose_feature_count(const std::vector<int>& feature_counts,
                                        const std::vector<int>& outlier_counts, int a, double t);

}  // namespace omninav

#pragma once

#include <cmath>
#include <limits>

namespace omninav {

// Where a radial distortion r -> r (1 + k1 r^2 + k2 r^4) stops being one-to-one: the smallest
// q = r^2 > 0 at which its slope 1 + 3 k1 q + 5 k2 q^2 reaches zero, or +infinity when it never
// does. Inside q < radial_fold_q the map is strictly increasing; beyond, rays would fold back onto
// pixels that belong to other rays, so the models (Mei, hyperboloid) end their domain there.
// On any scalar type (double, ceres::Jet): the models' templated projections compare against it.
template <typename T>
T radial_fold_q(const T& k1, const T& k2) {
  using std::sqrt;
  // Roots of 5 k2 q^2 + 3 k1 q + 1 = 0 as 2 / (-3 k1 -+ sqrt(9 k1^2 - 20 k2)) (no cancellation;
  // also right for k2 = 0); the smallest positive one has the largest positive denominator.
  const T infinity(std::numeric_limits<double>::infinity());
  const T disc = T(9.0) * k1 * k1 - T(20.0) * k2;
  if (disc < T(0.0)) return infinity;
  const T den = T(-3.0) * k1 + sqrt(disc);
  return den > T(0.0) ? T(2.0) / den : infinity;
}

}  // namespace omninav

#pragma once

#include <cmath>

namespace omninav {

// Angle units: the one conversion factor each way (angles are radians in code, degrees in files,
// flags and reports).
inline constexpr double kRadPerDeg = M_PI / 180.0;
inline constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace omninav

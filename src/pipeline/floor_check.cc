#include "pipeline/floor_check.h"

#include <cmath>

#include "common/error.h"
#include "common/units.h"

namespace omninav {

void FloorCheckOptions::check() const {
  if (!(tolerance > 0.0 && tolerance < 1.0))
    throw_input_error("floor check options", 0, "tolerance", "must be in (0, 1)");
  if (!(max_below_fraction >= 0.0 && max_below_fraction < 1.0))
    throw_input_error("floor check options", 0, "max_below_fraction", "must be in [0, 1)");
  if (min_points < 1) throw_input_error("floor check options", 0, "min_points", "must be >= 1");
  if (!(min_depression_deg >= 0.0 && min_depression_deg < 90.0))
    throw_input_error("floor check options", 0, "min_depression_deg", "must be in [0, 90)");
  if (!(max_relative_sigma > 0.0))
    throw_input_error("floor check options", 0, "max_relative_sigma", "must be > 0");
}

FloorCheck check_floor(const std::vector<EdgePoint>& points, double camera_height_m,
                       const FloorCheckOptions& options) {
  FloorCheck out;
  if (!options.enabled) return out;
  const double min_tan = std::tan(options.min_depression_deg * kRadPerDeg);
  const double floor_z = -camera_height_m * (1.0 + options.tolerance);
  for (const EdgePoint& p : points) {
    const Eigen::Vector3d& x = p.position;
    if (p.depth_sigma > options.max_relative_sigma * x.norm()) continue;
    if (-x.z() < min_tan * x.head<2>().norm()) continue;
    ++out.points;
    out.below += x.z() < floor_z;
  }
  out.checked = out.points >= options.min_points;
  out.passed = !out.checked || out.below <= options.max_below_fraction * out.points;
  return out;
}

}  // namespace omninav

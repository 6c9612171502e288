#include "pipeline/floor_check.h"

#include <cmath>

#include "common/error.h"
#include "common/units.h"

namespace omninav {

void declare_options(OptionTable& t, FloorCheckOptions& o) {
  t.add("enabled", &o.enabled, "reject a metric leg whose points lie below the floor");
  t.add("tolerance", &o.tolerance,
        "a point is below the floor when more than this fraction of the camera's height beneath it",
        Bounds::between(0, 1));
  t.add("max_below_fraction", &o.max_below_fraction,
        "the leg fails when more than this fraction of the points looking down is below the floor",
        Bounds::from_below(0, 1));
  t.add("min_points", &o.min_points, "fewer points looking down: the test cannot tell",
        Bounds::in(1, 1000000));
  t.add("mirror_depth_heights", &o.mirror_depth_heights,
        "points deeper than this many camera heights below the floor are mirror images",
        Bounds::above_to(0, 1000));
  t.add("floor_layer_tolerance", &o.floor_layer_tolerance,
        "the floor's layer: points within this fraction of the camera's height of the floor",
        Bounds::between(0, 1));
  t.add("mirror_floor_ratio", &o.mirror_floor_ratio,
        "over a mirroring floor a leg passes when its floor layer holds this many times the points "
        "below the floor",
        Bounds::above_to(0, 1000));
  t.add("min_depression_deg", &o.min_depression_deg,
        "points at least this far below the horizon are the ones that can reach the floor",
        Bounds::from_below(0, 90));
  t.add("max_relative_sigma", &o.max_relative_sigma,
        "only points whose depth sigma is at most this fraction of their distance count",
        Bounds::above_to(0, 10));
}

void FloorCheckOptions::check() const {
  check_declared(*this, "floor check options");
}

FloorCheck check_floor(const std::vector<EdgePoint>& points, double camera_height_m,
                       bool floor_mirrors, const FloorCheckOptions& options) {
  FloorCheck out;
  if (!options.enabled) return out;
  const double min_tan = std::tan(options.min_depression_deg * kRadPerDeg);
  const double floor_z = -camera_height_m * (1.0 + options.tolerance);
  const double mirror_z = -camera_height_m * (1.0 + options.mirror_depth_heights);
  const double layer_m = camera_height_m * options.floor_layer_tolerance;
  for (const EdgePoint& p : points) {
    const Eigen::Vector3d& x = p.position;
    if (p.depth_sigma > options.max_relative_sigma * x.norm()) continue;
    if (-x.z() < min_tan * x.head<2>().norm()) continue;
    if (x.z() < mirror_z) {  // a reflection, or a leg scaled far too large
      ++out.deep;
      continue;
    }
    ++out.points;
    out.below += x.z() < floor_z;
    out.on_floor += std::abs(x.z() + camera_height_m) <= layer_m;
  }
  // Reflections come beside the floor's own points, never instead of them: most points deeper
  // than a mirror image lies is a scale many times too large (odometry of 500 m for a 1.25 m leg
  // sank every point hundreds of metres).
  const bool sunk = out.deep >= options.min_points && out.deep > out.points;
  out.checked = out.points >= options.min_points || sunk;
  out.passed = !out.checked || (!sunk && out.below <= options.max_below_fraction * out.points);
  if (!out.passed && !sunk && floor_mirrors &&
      out.on_floor >= options.mirror_floor_ratio * out.below)
    out.passed = out.mirrored = true;
  return out;
}

}  // namespace omninav

#include "navigator/raised_edges.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/units.h"
#include "navigator/moving_obstacles.h"
#include "navigator/path_check.h"

namespace omninav {

void declare_options(OptionTable& t, RaisedEdgeOptions& o) {
  t.add("enabled", &o.enabled, "the early stop also watches edges above the floor ahead");
  t.add("max_bearing_deg", &o.max_bearing_deg, "bins this far either side of straight ahead",
        Bounds::between(0.0, 90.0));
  t.add("max_distance_m", &o.max_distance_m,
        "boundary farther than this in either image: too coarse", Bounds::above_to(0.0, 100.0));
  t.add("min_factor", &o.min_factor, "an edge coming nearer this many times as fast as the floor",
        Bounds::between(1.0, 1000.0));
  t.add("min_approach_m", &o.min_approach_m, "... and at least this much nearer",
        Bounds::in(0.0, 100.0));
  t.add("max_factor", &o.max_factor,
        "faster than this: not an edge that stands still (> min_factor)",
        Bounds::above_to(1.0, 1e6));
  t.add("min_width_deg", &o.min_width_deg, "in runs of raised bins at least this wide",
        Bounds::above_to(0.0, 180.0));
  t.add("stop_within_m", &o.stop_within_m,
        "stop when a confirmed raised edge is this near the robot's front (none: anywhere ahead)",
        Bounds::in(0.0, 10.0));
  t.add("confirm_m", &o.confirm_m, "two successive pairs put it within this of each other",
        Bounds::above_to(0.0, 100.0));
}

void RaisedEdgeOptions::check() const {
  check_declared(*this, "raised edge options");
  if (!(max_factor > min_factor))
    throw_input_error("raised edge options", 0, "max_factor", "must be > min_factor");
}

std::vector<Eigen::Vector2d> raised_edges(const FloorBoundary& before, const FloorBoundary& after,
                                          double step_m, const RaisedEdgeOptions& o) {
  std::vector<Eigen::Vector2d> out;
  if (before.distance_m.empty() || after.distance_m.empty() || !(step_m > 0.0)) return out;
  const int n = static_cast<int>(after.distance_m.size());
  const int min_bins = bins_spanning(after, o.min_width_deg);
  std::vector<Eigen::Vector2d> run;
  const auto close_run = [&] {
    if (static_cast<int>(run.size()) >= min_bins) out.insert(out.end(), run.begin(), run.end());
    run.clear();
  };
  for (int i = 0; i < n; ++i) {
    const double az = after.bin_centre_rad(i);
    const double is = after.distance_m[i];
    if (std::abs(az) > o.max_bearing_deg * kRadPerDeg || is < 0.0 || is > o.max_distance_m) {
      close_run();
      continue;
    }
    const Eigen::Vector2d p = is * Eigen::Vector2d(std::cos(az), std::sin(az));
    // Where a floor point would have been seen from the step behind, and what was seen there.
    const Eigen::Vector2d floor_before = p + Eigen::Vector2d(step_m, 0.0);
    const double was =
        before.distance_m[before.bin_of(std::atan2(floor_before.y(), floor_before.x()))];
    const double approach = was - is;
    const double factor = approach / (step_m * std::cos(az));
    if (was < 0.0 || was > o.max_distance_m || approach < o.min_approach_m ||
        factor < o.min_factor || factor > o.max_factor) {
      close_run();
      continue;
    }
    run.push_back(p / factor);
  }
  close_run();
  return out;
}

std::vector<Eigen::Vector2d> confirmed_raised_edges(const std::vector<Eigen::Vector2d>& earlier,
                                                    const std::vector<Eigen::Vector2d>& now,
                                                    double step_m, const RaisedEdgeOptions& o) {
  const Eigen::Vector2d behind(step_m, 0.0);  // the earlier frame's origin, seen from now
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : now) {
    const bool seen_before = std::any_of(earlier.begin(), earlier.end(), [&](const auto& e) {
      return (e - behind - p).norm() < o.confirm_m;
    });
    if (seen_before) out.push_back(p);
  }
  return out;
}

bool raised_edge_stops_leg(const std::vector<Eigen::Vector2d>& confirmed, double ahead_m,
                           double radius_m, double half_width_m, const RaisedEdgeOptions& options) {
  const double length = ahead_m + radius_m;
  const double reach =
      options.stop_within_m ? std::min(length, radius_m + *options.stop_within_m) : length;
  return std::any_of(confirmed.begin(), confirmed.end(), [&](const Eigen::Vector2d& p) {
    return in_swept_path(p, 0.0, reach, half_width_m);
  });
}

}  // namespace omninav

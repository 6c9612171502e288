#include "mapping/raised_edges.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/units.h"
#include "mapping/moving_obstacles.h"

namespace omninav {

void RaisedEdgeOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw_input_error("raised edge options", 0, field, why);
  };
  if (!(max_bearing_deg > 0.0 && max_bearing_deg < 90.0))
    bad("max_bearing_deg", "must be in (0, 90)");
  if (!(max_distance_m > 0.0)) bad("max_distance_m", "must be > 0");
  if (!(min_factor > 1.0)) bad("min_factor", "must be > 1");
  if (!(max_factor > min_factor)) bad("max_factor", "must be > min_factor");
  if (!(min_approach_m >= 0.0)) bad("min_approach_m", "must be >= 0");
  if (!(min_width_deg > 0.0)) bad("min_width_deg", "must be > 0");
  if (!(confirm_m > 0.0)) bad("confirm_m", "must be > 0");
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

}  // namespace omninav

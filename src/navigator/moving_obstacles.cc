#include "navigator/moving_obstacles.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "common/units.h"
#include "geometry/rigid3.h"

namespace omninav {

void declare_options(OptionTable& t, MovingObstacleOptions& o) {
  t.add("min_change_m", &o.min_change_m, "a bin's floor distance changed by at least this",
        Bounds::above_to(0.0, 100.0));
  t.add("min_relative_change", &o.min_relative_change, "... and by this fraction of it",
        Bounds::in(0.0, 100.0));
  t.add("min_width_deg", &o.min_width_deg, "runs of changed bins at least this wide count",
        Bounds::between(0.0, 360.0));
  t.add("max_range_m", &o.max_range_m, "changes farther than this are not looked at",
        Bounds::above_to(0.0, 1000.0));
  t.add("max_pair_distance_m", &o.max_pair_distance_m,
        "a place left and one arrived at at most this far apart are one mover",
        Bounds::in(0.0, 1000.0));
  t.add("way_spacing_m", &o.way_spacing_m, "points along a mover's way", Bounds::in(0.01, 10.0));
}

void MovingObstacleOptions::check() const {
  check_declared(*this, "moving obstacle options");
}

namespace {

enum class Change { kNone, kLeft, kArrived };

struct Run {
  Change change = Change::kNone;
  std::vector<Eigen::Vector2d> points;  // robot frame of `after`
  Eigen::Vector2d centroid() const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points) sum += p;
    return sum / static_cast<double>(points.size());
  }
};

Eigen::Vector2d at(double azimuth_rad, double distance_m) {
  return distance_m * Eigen::Vector2d(std::cos(azimuth_rad), std::sin(azimuth_rad));
}

// Per bin of `after`: how its boundary changed since `before`, and the point that moved (where
// it was, for kLeft; where it is, for kArrived).
std::vector<Change> bin_changes(const FloorBoundary& before, const FloorBoundary& after,
                                double turn_rad, const MovingObstacleOptions& o,
                                std::vector<Eigen::Vector2d>* moved) {
  const int n = static_cast<int>(after.distance_m.size());
  std::vector<Change> changes(n, Change::kNone);
  moved->assign(n, Eigen::Vector2d::Zero());
  for (int i = 0; i < n; ++i) {
    const double az = after.bin_centre_rad(i);
    const double was = before.distance_m[before.bin_of(wrap_angle(az + turn_rad))];
    const double is = after.distance_m[i];
    if (was < 0.0 || is < 0.0) continue;  // unseen in one of them: nothing to compare
    const double change = std::max(o.min_change_m, o.min_relative_change * std::min(was, is));
    if (was <= o.max_range_m && is - was >= change) {
      changes[i] = Change::kLeft;
      (*moved)[i] = at(az, was);
    } else if (is <= o.max_range_m && was - is >= change) {
      changes[i] = Change::kArrived;
      (*moved)[i] = at(az, is);
    }
  }
  return changes;
}

// Runs of equal changes around the circle, at least min_bins long.
std::vector<Run> change_runs(const std::vector<Change>& changes,
                             const std::vector<Eigen::Vector2d>& moved, int min_bins) {
  const int n = static_cast<int>(changes.size());
  int start = 0;  // a bin where a run begins (its predecessor differs), if any
  while (start < n && changes[start] == changes[(start + n - 1) % n]) ++start;
  std::vector<Run> runs;
  if (start == n) {  // one change all around
    if (n > 0 && changes[0] != Change::kNone && n >= min_bins) runs.push_back({changes[0], moved});
    return runs;
  }
  for (int k = 0; k < n;) {
    const int i = (start + k) % n;
    Run run{changes[i], {}};
    for (; k < n && changes[(start + k) % n] == run.change; ++k)
      run.points.push_back(moved[(start + k) % n]);
    if (run.change != Change::kNone && static_cast<int>(run.points.size()) >= min_bins)
      runs.push_back(std::move(run));
  }
  return runs;
}

// Points every `spacing_m` from a to b.
void add_way(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double spacing_m,
             std::vector<Eigen::Vector2d>* points) {
  const int steps = static_cast<int>(std::ceil((b - a).norm() / spacing_m));
  for (int s = 1; s < steps; ++s) points->push_back(a + (b - a) * s / steps);
}

}  // namespace

int bins_spanning(const FloorBoundary& fb, double width_deg) {
  return std::max(1, static_cast<int>(std::ceil(width_deg * kRadPerDeg / fb.bin_rad - 1e-9)));
}

MovingObstacles moving_obstacles(const FloorBoundary& before, const FloorBoundary& after,
                                 double turn_rad, const MovingObstacleOptions& options) {
  MovingObstacles out;
  if (before.distance_m.empty() || after.distance_m.empty()) return out;
  std::vector<Eigen::Vector2d> moved;
  const auto runs = change_runs(bin_changes(before, after, turn_rad, options, &moved), moved,
                                bins_spanning(after, options.min_width_deg));
  // Each run that left with the nearest run that arrived: the mover walked from one to the other.
  for (const Run& left : runs) {
    if (left.change != Change::kLeft) continue;
    const Eigen::Vector2d from = left.centroid();
    const Run* nearest = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const Run& arrived : runs) {
      if (arrived.change != Change::kArrived) continue;
      const double d = (arrived.centroid() - from).norm();
      if (d < best) best = d, nearest = &arrived;
    }
    if (!nearest || best > options.max_pair_distance_m) continue;
    ++out.movers;
    out.points.insert(out.points.end(), left.points.begin(), left.points.end());
    out.points.insert(out.points.end(), nearest->points.begin(), nearest->points.end());
    add_way(from, nearest->centroid(), options.way_spacing_m, &out.points);
  }
  return out;
}

}  // namespace omninav

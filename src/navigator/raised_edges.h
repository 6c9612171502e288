#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/options.h"
#include "edges/floor_boundary.h"

namespace omninav {

// What stands above the floor in the direction of travel, from the floor boundary of two images
// a forward step apart (an extension to the papers). The floor boundary puts every edge on the
// floor: an edge at height h seen by a camera at height H lands k = H / (H - h) times as far as
// it stands. Driving a step s toward it, a floor edge comes s nearer, that one k s: a table top's
// front edge 0.74 m high comes nearly four times as fast as the floor. The edges measured from
// the leg's motion cannot see it there (no parallax along the direction of travel), and the
// floor under the table is seen free.
struct RaisedEdgeOptions {
  // On by default since 2026-12-25: with the look's step aside and the rest of today's navigator,
  // on 16 cluttered worlds it lost no run and it stopped the robot before the table tops it drove
  // into (docs/experiments/2026-12-25-tables-and-option-ranges.md). It was off before: the floor
  // boundary's nearest edge changes between images for more reasons than height, and on the
  // worlds of `worlds generate --seed 9201 --clutter 2 --people 1` the navigator of 2026-12-24
  // reached 21 of 28 goals with it against 26 (docs/experiments/2026-12-24-clutter-and-people.md).
  bool enabled = true;
  double max_bearing_deg = 40.0;  // bins this far either side of straight ahead
  double max_distance_m = 6.0;    // boundary farther than this in either image: too coarse
  // A boundary point that came at least this many times the step nearer (and at least
  // min_approach_m) is raised: k = 1.6 is an edge 0.375 of the camera's height above the floor.
  double min_factor = 1.6;
  double min_approach_m = 0.1;
  // A point that seems to come faster than this is not one edge seen twice: at the end of a
  // raised edge the bin where the floor point would have been seen shows the floor past it.
  double max_factor = 8.0;
  double min_width_deg = 3.0;  // in runs of raised bins at least this wide
  // A raised edge counts once two successive pairs of images put it at the same true place
  // (within confirm_m): the nearest edge of one pair changes for other reasons (an occlusion's
  // end, an edge come into view), an edge above the floor stays where it stands.
  double confirm_m = 0.15;
  // The early stop ends the leg when a confirmed raised edge lies in the swept path within this
  // of the robot's front (unset: anywhere in the rest of the leg). Near, the floor boundary puts
  // the edge about the look's reach (k times as far), and a leg driven at it again ends within
  // its first images, where a stop far from it leaves the decision to choose the same way: with
  // the stop anywhere ahead, 9 of 100 runs on fresh cluttered worlds used up their stops turning
  // away from a table top and back (docs/experiments/2026-12-25-tables-and-option-ranges.md).
  // The leg's images are 0.14 m apart: 0.25 m leaves one image to spare.
  std::optional<double> stop_within_m = 0.25;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, RaisedEdgeOptions& o);

// The raised edges' true places (robot frame of `after`: the boundary point divided by its
// factor), where `after` was taken `step_m` straight ahead of `before`.
std::vector<Eigen::Vector2d> raised_edges(const FloorBoundary& before, const FloorBoundary& after,
                                          double step_m, const RaisedEdgeOptions& options);

// Of `now` (raised_edges' places, robot frame of the latest image), those within confirm_m of
// one of `earlier` (the previous pair's, robot frame of an image `step_m` behind).
std::vector<Eigen::Vector2d> confirmed_raised_edges(const std::vector<Eigen::Vector2d>& earlier,
                                                    const std::vector<Eigen::Vector2d>& now,
                                                    double step_m,
                                                    const RaisedEdgeOptions& options);

// Whether the confirmed raised edges `confirmed` (robot frame) end a leg with `ahead_m` of it
// still to drive: one lies in the swept path (`half_width_m` a side) within the rest of the leg
// plus the robot's radius, and within stop_within_m of the robot's front when that is set.
bool raised_edge_stops_leg(const std::vector<Eigen::Vector2d>& confirmed, double ahead_m,
                           double radius_m, double half_width_m, const RaisedEdgeOptions& options);

}  // namespace omninav

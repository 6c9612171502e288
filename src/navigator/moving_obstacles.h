#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/options.h"
#include "edges/floor_boundary.h"

namespace omninav {

// What moved between two images taken where the robot stood (it waited or turned in place
// between them): an extension to the papers, whose world stands still. Whatever stands still
// gives the same floor boundary in both images, table tops placed too far included (the place
// is the same, so the misplacement is too); a person walking by is at one place in the first
// image and at another in the second.
struct MovingObstacleOptions {
  // A bin whose boundary came nearer (something arrived) or went farther (something left) by at
  // least this much, and by this fraction of the nearer distance (the boundary's own scatter
  // grows with distance), changed; both images must have seen the bin.
  double min_change_m = 0.3;
  double min_relative_change = 0.25;
  // Runs of changed bins at least this wide count (a person 0.4 m wide at 3 m spans 8 deg; an
  // edge speck on the floor a degree or two).
  double min_width_deg = 4.0;
  double max_range_m = 3.5;  // changes farther than this are not looked at
  // A run that left and a run that arrived within this of each other are one mover, seen at both
  // places: the way between them is its way too (a person walks back and forth across the
  // corridor). A run with no partner is not taken for a mover (a wall's foot seen in one image
  // and not in the other is one).
  double max_pair_distance_m = 2.5;
  double way_spacing_m = 0.1;  // points along that way

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, MovingObstacleOptions& o);

struct MovingObstacles {
  std::vector<Eigen::Vector2d> points;  // robot frame of the second image
  int movers = 0;                       // pairs of runs (left, arrived)
};

// The bins of `fb` a run at least `width_deg` wide spans (at least 1): the runs of
// moving_obstacles and raised_edges.h.
int bins_spanning(const FloorBoundary& fb, double width_deg);

// The boundary points that moved between `before` and `after` (taken at one place, the robot
// turned by `turn_rad` counter-clockwise between them): each mover's place in both and the way
// between them, in the robot frame of `after`.
MovingObstacles moving_obstacles(const FloorBoundary& before, const FloorBoundary& after,
                                 double turn_rad, const MovingObstacleOptions& options);

}  // namespace omninav

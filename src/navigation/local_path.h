#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/options.h"

namespace omninav {

// A short path over the floor the robot sees (extension to the papers, whose robot only turns to
// an empty sector and drives straight): between clutter the way on is often an S, a step aside
// and on, which no straight leg from where the robot stands holds.
struct LocalPathOptions {
  double cell_m = 0.05;  // the grid's resolution
  // The path searched reaches this far from the robot (a ring): far enough to get past the
  // obstacle in front, near enough to lie inside what one image shows well.
  double reach_m = 1.8;
  // Of the places on the ring the path may end at (within max_offset_deg of the wanted bearing),
  // the one with the least cost: the detour (path length beyond the ring's radius) plus the
  // arc from the wanted bearing. The navigator asks when the alternative is to turn back: a way
  // on 130 deg off (an L's branch behind the corner) is still nearer than the way back.
  double max_offset_deg = 135.0;
  double min_leg_m = 0.3;  // a first straight stretch shorter than this is no leg

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, LocalPathOptions& o);

// The view the path is planned on, robot frame: per azimuth bin (bin i covers
// [-pi + i*bin, -pi + (i+1)*bin)), the distance out to which the floor is seen free, and the
// points standing in the way.
struct FloorView {
  double bin_rad = 0.0;
  std::vector<double> floor_m;
  std::vector<Eigen::Vector2d> obstacles;
};

struct LocalPath {
  std::vector<Eigen::Vector2d> points;  // robot frame, from the robot to the ring, every cell
  double heading_rad = 0.0;             // the first straight stretch's direction
  double leg_m = 0.0;                   // ... and its length
};

// The cheapest path from the robot (at the origin) to the ring `reach_m` away near
// `wanted_rad`, through cells inside the seen floor that keep `half_width_m` from its boundary
// and from every obstacle; its first straight stretch (toward the farthest path point the
// straight line reaches through free cells, at most `max_leg_m` of it). nullopt when no such
// path exists or its first stretch is shorter than min_leg_m.
std::optional<LocalPath> plan_local_path(const FloorView& view, double wanted_rad,
                                         double half_width_m, double max_leg_m,
                                         const LocalPathOptions& options);

}  // namespace omninav

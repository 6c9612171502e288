#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/options.h"
#include "edges/edge_points.h"
#include "geometry/rigid3.h"

namespace omninav {

// Extension to the papers: the robot's own body is a sensor. It drove the leg without bumping, so
// nothing that stands still occupied the space its body swept: an edge point measured inside it,
// above the floor and low enough to block the robot (process_leg: obstacle_edge_min_height_m to
// max_obstacle_height_m), is false or was on something that moved away. A
// person walking across the far end of a corridor moves sideways over the leg's first images as
// a point at the leg's end would by parallax; the edge following takes its outline for such a
// point and placed it where the robot then stood, and every heading but the way back looked
// blocked.
struct SweptBodyOptions {
  bool enabled = true;
  // The body carved is the robot's radius less this: a point beside the robot's path measured a
  // little inside it (a wall passed at a hand's width) stays.
  double margin_m = 0.03;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, SweptBodyOptions& o);

// The robot's body over the leg: the robot's centre at each image (floor plan of the robot frame
// at frame 0), the polyline between them, and the robot's radius less the margin.
struct SweptBody {
  std::vector<Eigen::Vector2d> path;
  double radius_m = 0.0;
  // Whether `p` (robot frame at frame 0) lies inside: within radius_m of the path on the floor
  // plan, and between `min_height_m` and `max_height_m` above the floor.
  bool contains(const Eigen::Vector3d& p, double min_height_m, double max_height_m) const;
};

// The body swept by the leg whose camera poses are `cam0_from_camk` (frames without one left
// out), the camera mounted by `robot_from_cam`.
SweptBody swept_body(const std::vector<Rigid3d>& cam0_from_camk, const Rigid3d& robot_from_cam,
                     double robot_radius_m, const SweptBodyOptions& options);

// Removes the points (frame 0 of the camera) the body contains, between the heights given;
// returns how many it removed.
int remove_swept_points(const SweptBody& body, const Rigid3d& robot_from_cam, double min_height_m,
                        double max_height_m, std::vector<EdgePoint>* points);

}  // namespace omninav

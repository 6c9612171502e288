#pragma once

#include <Eigen/Core>
#include <vector>

#include "edges/floor_boundary.h"
#include "geometry/rigid3.h"
#include "navigator/moving_obstacles.h"

namespace omninav {

// What the navigator remembers of what moves (NavigatorOptions::remember_moving_images), an
// extension to the papers, whose world stands still. Each look's floor boundary is compared with
// the last one seen from the same place (moving_obstacles.h); what moved, and the way between
// where it was and where it is, is remembered in the map frame for `keep_images` images, and so is
// the floor boundary that stopped a leg early. The path checks see these points.
class MovingMemory {
 public:
  MovingMemory() = default;
  MovingMemory(int keep_images, const MovingObstacleOptions& options);

  bool enabled() const { return keep_images_ > 0; }
  // The floor boundary `fb` of image `capture`, seen from `pose` (map frame): the points older
  // than keep_images forgotten, then, when the last look was from the same place (a turn in
  // place keeps the position), what moved since it is remembered and returned. Nothing when
  // disabled.
  MovingObstacles observe(const FloorBoundary& fb, int capture, const Pose2& pose);
  // Points seen from `pose` (robot frame) in image `capture`, remembered (when enabled).
  void remember(const std::vector<Eigen::Vector2d>& points_robot, const Pose2& pose, int capture);
  void forget();  // every point; the last look stays
  const std::vector<Eigen::Vector2d>& points_m() const { return points_m_; }

 private:
  int keep_images_ = 0;
  MovingObstacleOptions options_;
  FloorBoundary last_look_;
  Pose2 last_look_pose_;
  std::vector<Eigen::Vector2d> points_m_;
  std::vector<int> capture_;  // the image that found each point
};

}  // namespace omninav

#include "navigator/moving_memory.h"

namespace omninav {

MovingMemory::MovingMemory(int keep_images, const MovingObstacleOptions& options)
    : keep_images_(keep_images), options_(options) {}

MovingObstacles MovingMemory::observe(const FloorBoundary& fb, int capture, const Pose2& pose) {
  if (!enabled()) return {};
  size_t kept = 0;
  for (size_t i = 0; i < points_m_.size(); ++i) {
    if (capture - capture_[i] >= keep_images_) continue;
    points_m_[kept] = points_m_[i];
    capture_[kept++] = capture_[i];
  }
  points_m_.resize(kept);
  capture_.resize(kept);
  MovingObstacles moved;
  if ((pose.position_m - last_look_pose_.position_m).norm() < 1e-9) {
    moved = moving_obstacles(last_look_, fb,
                             wrap_angle(pose.heading_rad - last_look_pose_.heading_rad), options_);
    remember(moved.points, pose, capture);
  }
  last_look_ = fb;
  last_look_pose_ = pose;
  return moved;
}

void MovingMemory::remember(const std::vector<Eigen::Vector2d>& points_robot, const Pose2& pose,
                            int capture) {
  if (!enabled()) return;
  for (const Eigen::Vector2d& p : points_robot) {
    points_m_.push_back(pose * p);
    capture_.push_back(capture);
  }
}

void MovingMemory::forget() {
  points_m_.clear();
  capture_.clear();
}

}  // namespace omninav

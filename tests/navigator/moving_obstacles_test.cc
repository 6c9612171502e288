#include "navigator/moving_obstacles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "common/error.h"
#include "common/units.h"
#include "geometry/rigid3.h"

namespace omninav {
namespace {

// The floor boundary a robot heading `heading_rad` sees in a round room of radius 3 m (1-deg
// bins) with a person (a disk of radius 0.25 m) at `person` (room frame), when given.
FloorBoundary room_boundary(double heading_rad, std::optional<Eigen::Vector2d> person) {
  FloorBoundary fb;
  fb.bin_rad = kRadPerDeg;
  fb.distance_m.assign(360, 3.0);
  for (int i = 0; i < 360; ++i) {
    const double az = fb.bin_centre_rad(i);
    const Eigen::Vector2d dir(std::cos(az + heading_rad), std::sin(az + heading_rad));
    if (person) {
      // The ray's nearest crossing of the disk.
      const double along = person->dot(dir);
      const double off2 = person->squaredNorm() - along * along;
      if (along > 0.0 && off2 < 0.25 * 0.25)
        fb.distance_m[i] = std::min(fb.distance_m[i], along - std::sqrt(0.25 * 0.25 - off2));
    }
    fb.points.push_back(fb.distance_m[i] * Eigen::Vector2d(std::cos(az), std::sin(az)));
  }
  return fb;
}

// Whether some point lies within `r` of `p`.
bool near_any(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, double r) {
  for (const Eigen::Vector2d& q : points) {
    if ((q - p).norm() < r) return true;
  }
  return false;
}

// A person walked from (1.5, 0.6) to (1.5, -0.6) while the robot turned 30 deg: both places and
// the way between them, in the frame of the second image.
TEST(MovingObstacles, WhereThePersonWasIsAndTheWayBetween) {
  const double turn = 30 * kRadPerDeg;
  const Eigen::Vector2d was(1.5, 0.6), is(1.5, -0.6);
  const MovingObstacles moved = moving_obstacles(room_boundary(0.0, was), room_boundary(turn, is),
                                                 turn, MovingObstacleOptions{});
  EXPECT_EQ(moved.movers, 1);
  const Pose2 after_from_room{Eigen::Vector2d::Zero(), -turn};
  // The near sides of the person, 0.25 m from its centre, and the middle of its way.
  EXPECT_TRUE(near_any(moved.points, after_from_room * was, 0.3));
  EXPECT_TRUE(near_any(moved.points, after_from_room * is, 0.3));
  EXPECT_TRUE(near_any(moved.points, after_from_room * Eigen::Vector2d(1.3, 0.0), 0.1));
  for (const Eigen::Vector2d& p : moved.points) {
    const Eigen::Vector2d room = after_from_room.inverse() * p;
    EXPECT_GT(room.x(), 1.1) << room.transpose();  // nothing but the person's places and way
    EXPECT_LT(std::abs(room.y()), 0.9) << room.transpose();
  }
}

// What stands still gives the same boundary however the robot turned: nothing moved; an edge
// speck of two bins does not count either.
TEST(MovingObstacles, NothingMovesInAStillRoom) {
  const Eigen::Vector2d person(1.5, 0.6);
  const double turn = -75 * kRadPerDeg;
  MovingObstacles moved = moving_obstacles(room_boundary(0.0, person), room_boundary(turn, person),
                                           turn, MovingObstacleOptions{});
  EXPECT_EQ(moved.movers, 0);
  EXPECT_TRUE(moved.points.empty());

  FloorBoundary speck = room_boundary(0.0, std::nullopt);
  speck.distance_m[100] = speck.distance_m[101] = 1.0;
  moved = moving_obstacles(room_boundary(0.0, std::nullopt), speck, 0.0, MovingObstacleOptions{});
  EXPECT_EQ(moved.movers, 0);
  // Unseen bins in either image are not compared: a person standing where the second image saw
  // nothing is not taken for one who left.
  FloorBoundary unseen = room_boundary(0.0, std::nullopt);
  for (double& d : unseen.distance_m) d = -1.0;
  moved = moving_obstacles(room_boundary(0.0, person), unseen, 0.0, MovingObstacleOptions{});
  EXPECT_EQ(moved.movers, 0);
}

// A person who only arrived (none was there before) or only left: no mover seen at two places
// (a wall's foot seen in one image only would be one).
TEST(MovingObstacles, APlaceWithoutItsPartnerIsNoMover) {
  const Eigen::Vector2d is(-1.0, 1.0);
  MovingObstacles moved = moving_obstacles(room_boundary(0.0, std::nullopt), room_boundary(0.0, is),
                                           0.0, MovingObstacleOptions{});
  EXPECT_EQ(moved.movers, 0);
  EXPECT_TRUE(moved.points.empty());
  moved = moving_obstacles(room_boundary(0.0, is), room_boundary(0.0, std::nullopt), 0.0,
                           MovingObstacleOptions{});
  EXPECT_EQ(moved.movers, 0);
  // Too far apart to be one mover between two images.
  MovingObstacleOptions near_only;
  near_only.max_pair_distance_m = 1.0;
  moved = moving_obstacles(room_boundary(0.0, Eigen::Vector2d(1.5, 0.6)),
                           room_boundary(0.0, Eigen::Vector2d(1.5, -0.6)), 0.0, near_only);
  EXPECT_EQ(moved.movers, 0);
}

TEST(MovingObstacles, OptionsAreChecked) {
  MovingObstacleOptions o;
  EXPECT_NO_THROW(o.check());
  o.min_width_deg = 0.0;
  EXPECT_THROW(o.check(), InputError);
  o = {};
  o.way_spacing_m = -1.0;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav

#include "geometry/rigid3.h"

#include <gtest/gtest.h>

#include <cmath>

namespace omninav {
namespace {

// The nearest of a polyline's segments; one point is a place, none is nowhere.
TEST(Distance, ToAPolyline) {
  const std::vector<Eigen::Vector2d> l = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}};
  EXPECT_NEAR(distance_to_polyline({1.0, 0.5}, l), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_polyline({3.0, 1.0}, l), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_polyline({-3.0, 4.0}, l), 5.0, 1e-12);  // past the first end
  EXPECT_NEAR(distance_to_polyline({3.0, 4.0}, {{0.0, 0.0}}), 5.0, 1e-12);
  EXPECT_TRUE(std::isinf(distance_to_polyline({0.0, 0.0}, {})));
}

// Pose2 composition agrees with the 3-D transforms it stands for.
TEST(Pose2, InverseUndoesIt) {
  const Pose2 a_from_b{Eigen::Vector2d(1.5, -0.7), 2.8};
  const Pose2 b_from_a = a_from_b.inverse();
  const Pose2 identity = a_from_b * b_from_a;
  EXPECT_NEAR(identity.position_m.norm(), 0.0, 1e-12);
  EXPECT_NEAR(identity.heading_rad, 0.0, 1e-12);
  const Eigen::Vector2d p(0.3, 4.0);
  EXPECT_NEAR((b_from_a * (a_from_b * p) - p).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b_from_a * a_from_b).position_m.norm(), 0.0, 1e-12);
}

TEST(Pose2, ComposesAsItsRigidTransforms) {
  const Pose2 a_from_b{{1.0, 2.0}, 170.0 * M_PI / 180.0};
  const Pose2 b_from_c{{-0.5, 0.25}, 30.0 * M_PI / 180.0};
  const Pose2 a_from_c = a_from_b * b_from_c;
  const Rigid3d expected = a_from_b.world_from_robot() * b_from_c.world_from_robot();
  EXPECT_NEAR(a_from_c.position_m.x(), expected.translation.x(), 1e-12);
  EXPECT_NEAR(a_from_c.position_m.y(), expected.translation.y(), 1e-12);
  EXPECT_NEAR(a_from_c.heading_rad, -160.0 * M_PI / 180.0, 1e-12);  // wrapped to (-pi, pi]
  const Eigen::Vector2d p(0.3, -0.7);
  const Eigen::Vector3d p3 = a_from_b.world_from_robot() * Eigen::Vector3d(p.x(), p.y(), 0.0);
  EXPECT_NEAR((a_from_b * p - p3.head<2>()).norm(), 0.0, 1e-12);
  const Pose2 back = Pose2::planar_part(expected);
  EXPECT_NEAR((back.position_m - a_from_c.position_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(back.heading_rad, a_from_c.heading_rad, 1e-12);
}

}  // namespace
}  // namespace omninav

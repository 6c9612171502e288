#include "sim/robot.h"

#include <gtest/gtest.h>

#include "sim/world_io.h"

namespace omninav::sim {
namespace {

MotionNoiseOptions no_noise() {
  MotionNoiseOptions n;
  n.distance_sigma_fraction = n.drift_sigma_rad_per_m = n.rotation_sigma_fraction = 0.0;
  n.odometry_distance_sigma_fraction = n.odometry_rotation_sigma_fraction = 0.0;
  return n;
}

TEST(SimRobot, AdvancesExactlyWithoutNoise) {
  const World world = load_world("corridor_20m");
  SimRobot robot(world, no_noise(), 1);
  const MotionOutcome m = robot.advance(1.25);
  EXPECT_FALSE(m.collided);
  EXPECT_NEAR(m.executed, 1.25, 1e-12);
  EXPECT_NEAR(robot.true_pose().position_m.y(), 1.25, 1e-9);
  EXPECT_NEAR(robot.true_pose().position_m.x(), 0.0, 1e-9);
  EXPECT_NEAR(robot.odometry().distance_m, 1.25, 1e-12);
  robot.rotate(M_PI / 2);
  EXPECT_NEAR(robot.true_pose().heading_rad, M_PI, 1e-12);
  EXPECT_NEAR(robot.odometry().rotation_rad, M_PI / 2, 1e-12);
}

TEST(SimRobot, StopsAtFirstContactWithAWall) {
  const World world = load_world("corridor_20m");
  SimRobot robot(world, no_noise(), 1);
  robot.rotate(M_PI / 2);  // face the left wall (x = -0.9), 0.9 m away
  const MotionOutcome m = robot.advance(2.0);
  EXPECT_TRUE(m.collided);
  EXPECT_TRUE(robot.collided());
  // Contact when the disk (radius 0.25) touches the wall: the centre 0.65 m from the start.
  EXPECT_NEAR(m.executed, 0.65, 2e-3);
  EXPECT_NEAR(clearance_m(world, robot.true_pose().position_m), world.robot_radius_m, 2e-3);
  EXPECT_GE(clearance_m(world, robot.true_pose().position_m), world.robot_radius_m - 1e-9);
  // A collided robot stays where it is.
  EXPECT_EQ(robot.advance(1.0).executed, 0.0);
}

TEST(SimRobot, CollidesWithBoxesAndNotInFreeSpace) {
  const World world = parse_world(R"(name: box
floor: {albedo: 0.3}
ceiling: {height: 2.5}
walls:
  - {from: [-3, -3], to: [3, -3]}
boxes:
  - {center: [0.0, 2.0], size: [0.5, 0.5], height: 0.8, yaw_deg: 45}
start: {position: [0.0, 0.0], heading_deg: 90}
)",
                                  "box.yaml");
  EXPECT_TRUE(disk_collides(world, {0.0, 2.0}, 0.1));   // inside the box
  EXPECT_TRUE(disk_collides(world, {0.0, 1.5}, 0.25));  // the diamond's corner is at y = 1.646
  EXPECT_FALSE(disk_collides(world, {0.0, 1.3}, 0.25));
  SimRobot robot(world, no_noise(), 3);
  const MotionOutcome m = robot.advance(3.0);
  EXPECT_TRUE(m.collided);
  EXPECT_NEAR(m.executed, 2.0 - 0.25 * std::sqrt(2.0) - 0.25, 2e-3);
}

TEST(SimRobot, NoisyOdometryIsUnbiasedAndReproducible) {
  const World world = load_world("corridor_20m");
  MotionNoiseOptions noise;  // defaults
  double sum_err = 0.0, sum_err2 = 0.0, sum_drift = 0.0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    SimRobot robot(world, noise, 100 + i);
    robot.advance(1.25);
    const double truth = robot.true_pose().position_m.y();
    const double err = robot.odometry().distance_m - 1.25;
    sum_err += err;
    sum_err2 += err * err;
    sum_drift += std::abs(robot.true_pose().heading_rad - M_PI / 2);
    EXPECT_NEAR(truth, 1.25, 0.05);
  }
  const double mean = sum_err / n, rms = std::sqrt(sum_err2 / n);
  EXPECT_LT(std::abs(mean), 0.004);
  // odometry error combines the true distance error and the reading error: ~1.1 % of 1.25 m
  EXPECT_GT(rms, 0.005);
  EXPECT_LT(rms, 0.025);
  EXPECT_GT(sum_drift / n, 1e-3);  // there is heading drift ...
  EXPECT_LT(sum_drift / n, 0.05);  // ... and it is small
  SimRobot a(world, noise, 9), b(world, noise, 9);
  a.advance(1.0);
  b.advance(1.0);
  EXPECT_EQ(a.true_pose().position_m, b.true_pose().position_m);
  EXPECT_EQ(a.odometry().distance_m, b.odometry().distance_m);
}

TEST(SimRobot, AMotionInIncrementsErrsLikeOneDrivenAtOnce) {
  // The ROS simulator drives in physics ticks with one motion's errors (MotionErrors).
  const World world = load_world("corridor_20m");
  MotionNoiseOptions noise;
  noise.distance_sigma_fraction = 0.05;
  noise.drift_sigma_rad_per_m = 0.05;
  noise.odometry_distance_sigma_fraction = noise.rotation_sigma_fraction = 0.05;
  noise.odometry_rotation_sigma_fraction = 0.05;
  SimRobot whole(world, noise, 5), ticks(world, noise, 5);
  const MotionErrors errors = whole.draw_motion_errors();
  EXPECT_EQ(ticks.draw_motion_errors().distance_scale, errors.distance_scale);  // same stream
  EXPECT_NE(errors.distance_scale, 1.0);
  whole.advance_with(1.0, errors);
  whole.rotate_with(0.5, errors);
  for (int i = 0; i < 100; ++i) ticks.advance_with(0.01, errors);
  for (int i = 0; i < 50; ++i) ticks.rotate_with(0.01, errors);
  EXPECT_NEAR((whole.true_pose().position_m - ticks.true_pose().position_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR(whole.true_pose().heading_rad, ticks.true_pose().heading_rad, 1e-9);
  EXPECT_NEAR(whole.odometry().distance_m, ticks.odometry().distance_m, 1e-9);
  EXPECT_NEAR(whole.odometry().rotation_rad, ticks.odometry().rotation_rad, 1e-9);
  // The errors are there: the true motion is not the commanded one, nor the odometry the truth.
  EXPECT_GT(std::abs(whole.odometry().distance_m - 1.0), 1e-4);
  EXPECT_GT(std::abs(whole.true_rotation_rad() - 0.5), 1e-4);
}

TEST(SimRobot, IncrementsStopAtTheWallLikeOneMotion) {
  const World world = load_world("corridor_20m");
  SimRobot robot(world, no_noise(), 1);
  robot.rotate(M_PI / 2);  // facing the side wall
  const MotionErrors exact = robot.draw_motion_errors();
  double driven = 0.0;
  for (int i = 0; i < 400 && !robot.collided(); ++i)
    driven += robot.advance_with(0.01, exact).executed;
  ASSERT_TRUE(robot.collided());
  // The robot disk touches the wall: its clearance is its radius, to the millimetre.
  EXPECT_NEAR(clearance_m(world, robot.true_pose().position_m), world.robot_radius_m, 2e-3);
  EXPECT_EQ(robot.advance_with(0.01, exact).executed, 0.0);  // and it moves no more
  EXPECT_GT(driven, 0.1);
}

}  // namespace
}  // namespace omninav::sim

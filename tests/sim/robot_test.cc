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

const char* kOpenFloor = R"(name: open
floor: {albedo: 0.3}
ceiling: {height: 2.5}
walls:
  - {from: [-3, -3], to: [3, -3]}
start: {position: [0.0, 0.0], heading_deg: 90}
)";

TEST(SimRobot, CollidesWithCylindersAndUnderNoTable) {
  const World world = parse_world(std::string(kOpenFloor) + R"(cylinders:
  - {center: [0.0, 2.0], radius: 0.2, height: 1.0}
tables:
  - {center: [2.0, 2.0], size: [1.0, 1.0], height: 0.7}
)",
                                  "objects.yaml");
  EXPECT_TRUE(disk_collides(world, {0.0, 1.6}, 0.25));
  EXPECT_FALSE(disk_collides(world, {0.0, 1.5}, 0.25));
  // The middle of the table, far from its legs, is an obstacle: the robot fits under nothing.
  EXPECT_TRUE(disk_collides(world, {2.0, 2.0}, 0.1));
  EXPECT_TRUE(disk_collides(world, {2.0, 1.3}, 0.25));
  SimRobot robot(world, no_noise(), 3);
  const MotionOutcome m = robot.advance(3.0);
  EXPECT_TRUE(m.collided);
  EXPECT_NEAR(m.executed, 2.0 - 0.2 - 0.25, 2e-3);
  SimRobot sideways(world, no_noise(), 3);
  sideways.rotate(-M_PI / 2);  // face +x, toward the table's side 1.5 m away, under its top
  sideways.advance(0.5);
  sideways.rotate(M_PI / 2);
  const MotionOutcome under = sideways.advance(2.0);  // along x = 0.5 up to y = 2: clear of both
  EXPECT_FALSE(under.collided);
  sideways.rotate(-M_PI / 2);
  EXPECT_NEAR(sideways.advance(2.0).executed, 1.5 - 0.5 - 0.25, 2e-3);  // stops at the top's edge
}

TEST(SimRobot, KeepsTheSimulationClock) {
  World world = parse_world(kOpenFloor, "open.yaml");
  world.robot_speed_mps = 0.5;
  world.robot_turn_rate_rad_s = M_PI / 4;
  SimRobot robot(world, no_noise(), 3);
  EXPECT_EQ(robot.time_s(), 0.0);
  robot.advance(1.0);
  EXPECT_NEAR(robot.time_s(), 2.0, 1e-12);
  robot.rotate(-M_PI / 2);
  EXPECT_NEAR(robot.time_s(), 4.0, 1e-12);
  robot.wait(1.5);
  EXPECT_NEAR(robot.time_s(), 5.5, 1e-12);
  // A drive cut short by a contact takes only the distance driven.
  robot.rotate(-M_PI / 2);  // face -y, toward the wall
  const double before = robot.time_s();
  const MotionOutcome m = robot.advance(10.0);
  EXPECT_TRUE(m.collided);
  EXPECT_FALSE(m.with_person);  // a wall
  EXPECT_FALSE(robot.collided_with_person());
  EXPECT_NEAR(robot.time_s() - before, m.executed / 0.5, 1e-9);
}

TEST(SimRobot, PeopleCountWhereTheyAreWhileTheRobotDrives) {
  // A person crossing the robot's way 2 m ahead, from x = -2 to x = 2 at 1 m/s: at x = 0 at
  // t = 2 s. The robot at 0.4 m/s is there (y = 2 - 0.5) at t = 3.75 s: the person has passed
  // (and is back at x = 1 when the robot, after 2 m, stops at t = 5 s).
  const std::string person = R"(people:
  - {path: [[-2.0, 2.0], [2.0, 2.0]], speed: 1.0, radius: 0.25}
)";
  const World world = parse_world(std::string(kOpenFloor) + person, "people.yaml");
  EXPECT_TRUE(disk_collides(world, {0.0, 2.0}, 0.25, 2.0));
  EXPECT_FALSE(disk_collides(world, {0.0, 2.0}, 0.25, 0.0));
  EXPECT_FALSE(disk_collides(world, {0.0, 2.0}, 0.25));  // static: people are not in it
  {
    SimRobot robot(world, no_noise(), 3);
    EXPECT_FALSE(robot.advance(2.0).collided);
  }
  {
    // Waiting 1 s first puts the robot on the person's way back (at x = 0 again at t = 6 s).
    SimRobot robot(world, no_noise(), 3);
    robot.wait(1.0);
    const MotionOutcome m = robot.advance(3.0);
    EXPECT_TRUE(m.collided);
    EXPECT_TRUE(m.with_person);
    EXPECT_TRUE(robot.collided_with_person());
    EXPECT_LT(m.executed, 2.0);
    const double t = robot.time_s();
    // At the contact (refined to a millimetre of the drive; the person walks 2.5 mm meanwhile).
    EXPECT_LT(clearance_m(world, robot.true_pose().position_m, t), world.robot_radius_m + 5e-3);
    EXPECT_GE(clearance_m(world, robot.true_pose().position_m, t), world.robot_radius_m - 1e-9);
  }
  {
    // Standing still while the person walks through the robot is no collision.
    World standing = world;
    standing.start.position_m = {0.0, 2.3};
    SimRobot robot(standing, no_noise(), 3);
    robot.wait(2.0);  // the person now overlaps the robot disk
    robot.rotate(0.5);
    EXPECT_FALSE(robot.collided());
  }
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

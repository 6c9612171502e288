#include "pipeline/swept_body.h"

#include <gtest/gtest.h>

#include <cmath>

#include "camera/calibration.h"
#include "common/error.h"

namespace omninav {
namespace {

constexpr double kRadiusM = 0.25;
constexpr double kMinHeightM = 0.05, kMaxHeightM = 1.5;

// A leg 1.25 m straight along the robot's x axis in ten images, the camera of the default
// calibration.
// `mount_yaw_deg`: the camera turned on the robot (its +x then is not the way the robot drives).
struct StraightLeg {
  Calibration calib = load_calibration("default");
  Rigid3d robot_from_cam;
  std::vector<Rigid3d> cam0_from_camk;
  explicit StraightLeg(double mount_yaw_deg = 0.0) {
    calib.mount.yaw_rad = mount_yaw_deg * M_PI / 180.0;
    robot_from_cam = calib.mount.robot_from_cam();
    for (int k = 0; k < 10; ++k) {
      const Rigid3d robot0_from_robotk{Eigen::Matrix3d::Identity(),
                                       Eigen::Vector3d(1.25 * k / 9.0, 0.0, 0.0)};
      cam0_from_camk.push_back(robot_from_cam.inverse() * robot0_from_robotk * robot_from_cam);
    }
  }
  EdgePoint at(double x, double y, double z) const {  // robot frame at frame 0
    EdgePoint p;
    p.position = robot_from_cam.inverse() * Eigen::Vector3d(x, y, z);
    p.pixel.setZero();  // not read here; set so that copies copy no indeterminate values
    p.gradient.setZero();
    return p;
  }
};

TEST(SweptBody, FollowsTheRobotsCentre) {
  const StraightLeg leg;
  const SweptBody body = swept_body(leg.cam0_from_camk, leg.robot_from_cam, kRadiusM, {});
  ASSERT_EQ(body.path.size(), 10u);
  EXPECT_NEAR(body.path.front().norm(), 0.0, 1e-9);
  EXPECT_NEAR((body.path.back() - Eigen::Vector2d(1.25, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(body.radius_m, kRadiusM - SweptBodyOptions{}.margin_m, 1e-12);
}

// Points the robot's body passed through go; beside its path, on the floor it drove over, above
// it, or past the leg's end, they stay.
TEST(SweptBody, RemovesOnlyWhatTheBodyPassedThrough) {
  const StraightLeg leg;
  const SweptBody body = swept_body(leg.cam0_from_camk, leg.robot_from_cam, kRadiusM, {});
  std::vector<EdgePoint> points = {
      leg.at(0.6, 0.10, 0.9),   // inside, at the camera's height
      leg.at(1.40, 0.0, 0.5),   // inside the body where the leg ended
      leg.at(-0.1, 0.0, 0.3),   // inside the body where the leg began
      leg.at(0.6, 0.30, 0.9),   // beside the path: a wall passed at 5 cm
      leg.at(0.6, 0.0, 0.02),   // on the floor driven over: a marking
      leg.at(0.6, 0.0, 1.8),    // above the robot: a lamp
      leg.at(1.55, 0.0, 0.9),   // ahead of the leg's end
      leg.at(0.6, -0.24, 0.9),  // inside the radius but within the margin
  };
  const int removed =
      remove_swept_points(body, leg.robot_from_cam, kMinHeightM, kMaxHeightM, &points);
  EXPECT_EQ(removed, 3);
  ASSERT_EQ(points.size(), 5u);
  for (const EdgePoint& p : points) {
    const Eigen::Vector3d r = leg.robot_from_cam * p.position;
    EXPECT_FALSE(body.contains(r, kMinHeightM, kMaxHeightM)) << r.transpose();
  }
  EXPECT_NEAR((leg.robot_from_cam * points[0].position).y(), 0.30, 1e-9);
}

// The body lies along the robot's way whatever the camera's yaw on it: in camera frame 0 a
// camera turned 90 deg left sees the robot drive along its -y.
TEST(SweptBody, FollowsTheRobotNotTheCameraAxes) {
  const StraightLeg leg(90.0);
  const SweptBody body = swept_body(leg.cam0_from_camk, leg.robot_from_cam, kRadiusM, {});
  EXPECT_NEAR((body.path.back() - Eigen::Vector2d(1.25, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(leg.cam0_from_camk.back().translation.y(), -1.25, 1e-9);
  std::vector<EdgePoint> points = {leg.at(0.6, 0.10, 0.9), leg.at(0.10, 0.6, 0.9)};
  EXPECT_EQ(remove_swept_points(body, leg.robot_from_cam, kMinHeightM, kMaxHeightM, &points), 1);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR((leg.robot_from_cam * points[0].position).y(), 0.6, 1e-9);
}

// A robot that did not move swept its own disc only.
TEST(SweptBody, AStandingRobotSweptItsDisc) {
  const StraightLeg leg;
  const std::vector<Rigid3d> still(3, leg.cam0_from_camk.front());
  const SweptBody body = swept_body(still, leg.robot_from_cam, kRadiusM, {});
  EXPECT_TRUE(body.contains(Eigen::Vector3d(0.1, 0.1, 0.9), kMinHeightM, kMaxHeightM));
  EXPECT_FALSE(body.contains(Eigen::Vector3d(0.6, 0.0, 0.9), kMinHeightM, kMaxHeightM));
}

TEST(SweptBody, ANegativeMarginIsRefused) {
  SweptBodyOptions options;
  options.margin_m = -0.01;
  EXPECT_THROW(options.check(), InputError);
}

}  // namespace
}  // namespace omninav

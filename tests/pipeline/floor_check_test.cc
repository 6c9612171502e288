#include "pipeline/floor_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "camera/calibration.h"
#include "motion/leg_motion.h"

namespace omninav {
namespace {

constexpr double kHeightM = 1.0;

EdgePoint point(double x, double y, double z, double sigma = 0.01) {
  EdgePoint p;
  p.position = Eigen::Vector3d(x, y, z);
  p.depth_sigma = sigma;
  return p;
}

// A corridor's points looking down: the floor's edge along both walls (z = -h) and features
// on the walls between the floor and the camera, `scale` times their true place.
std::vector<EdgePoint> corridor_points(double scale) {
  std::vector<EdgePoint> points;
  for (int i = 0; i < 40; ++i) {
    const double along = 0.5 + 0.1 * i;
    const double z = i % 2 == 0 ? -kHeightM : -0.3 - 0.015 * i;  // floor edge, wall features
    points.push_back(point(scale * along, scale * (i % 4 < 2 ? 1.0 : -1.0), scale * z));
  }
  return points;
}

TEST(FloorCheck, PassesTheTrueScale) {
  const FloorCheck c = check_floor(corridor_points(1.0), kHeightM, false, FloorCheckOptions{});
  EXPECT_TRUE(c.checked);
  EXPECT_TRUE(c.passed);
  EXPECT_EQ(c.points, 40);
  EXPECT_EQ(c.below, 0);
}

// The odometry counted more than was driven (a slip): the points sink below the floor.
TEST(FloorCheck, FailsAScaleTooLarge) {
  for (double scale : {1.3, 2.0}) {
    const FloorCheck c = check_floor(corridor_points(scale), kHeightM, false, FloorCheckOptions{});
    EXPECT_TRUE(c.checked);
    EXPECT_FALSE(c.passed) << scale;
    EXPECT_GE(c.below, 20) << scale;
  }
}

// One-sided: a scale too small lifts the points off the floor, as a scene without floor edges
// does; the test passes it (it cannot tell).
TEST(FloorCheck, CannotTellAScaleTooSmall) {
  EXPECT_TRUE(check_floor(corridor_points(0.5), kHeightM, false, FloorCheckOptions{}).passed);
}

TEST(FloorCheck, CountsOnlyWellMeasuredPointsLookingDown) {
  std::vector<EdgePoint> points = corridor_points(2.0);
  for (EdgePoint& p : points) p.depth_sigma = 0.1 * p.position.norm();  // uncertain
  for (int i = 0; i < 30; ++i) {
    points.push_back(point(3.0, 0.1 * i, 0.2));   // above the horizon
    points.push_back(point(8.0, 0.1 * i, -1.3));  // 9 deg below it: could be anything
  }
  const FloorCheck c = check_floor(points, kHeightM, false, FloorCheckOptions{});
  EXPECT_EQ(c.points, 0);
  EXPECT_FALSE(c.checked);
  EXPECT_TRUE(c.passed);
}

TEST(FloorCheck, AStrayPointDoesNotFailALeg) {
  std::vector<EdgePoint> points = corridor_points(1.0);
  points.push_back(point(1.0, 1.0, -2.5));  // a mismatch, far below
  EXPECT_TRUE(check_floor(points, kHeightM, false, FloorCheckOptions{}).passed);
}

// A glossy floor: beside the corridor's points, the mirror images of what stands on the walls
// lower than the camera (each as deep below the floor as it is high above it), spread over the
// depths down to two camera heights; `scale` times their true place.
std::vector<EdgePoint> glossy_corridor_points(double scale) {
  std::vector<EdgePoint> points = corridor_points(scale);
  for (int i = 0; i < 12; ++i) {
    const double z = -kHeightM - 0.2 - 0.065 * i;
    points.push_back(point(scale * (0.6 + 0.2 * i), scale * (i % 2 ? 1.0 : -1.0), scale * z));
  }
  return points;
}

TEST(FloorCheck, AMirroringFloorExplainsThePointsBelowIt) {
  const std::vector<EdgePoint> points = glossy_corridor_points(1.0);
  const FloorCheck matte = check_floor(points, kHeightM, false, FloorCheckOptions{});
  EXPECT_FALSE(matte.passed);  // a fifth of the points below the floor
  EXPECT_EQ(matte.below, 12);
  const FloorCheck glossy = check_floor(points, kHeightM, true, FloorCheckOptions{});
  EXPECT_TRUE(glossy.passed);
  EXPECT_TRUE(glossy.mirrored);
  EXPECT_EQ(glossy.on_floor, 20);  // the walls' feet
}

// A wrong scale sinks the floor's layer with the rest: the mirror explains nothing then.
TEST(FloorCheck, AMirroringFloorStillFailsAScaleTooLarge) {
  for (double scale : {1.2, 1.3, 2.0}) {
    const FloorCheck c =
        check_floor(glossy_corridor_points(scale), kHeightM, true, FloorCheckOptions{});
    EXPECT_FALSE(c.passed) << scale;
    EXPECT_FALSE(c.mirrored) << scale;
    EXPECT_LT(c.on_floor, c.below) << scale;
  }
}

// A scale many times too large sinks every point deeper than any mirror image lies (odometry of
// 500 m for a 1.25 m leg, issue 35): refused, mirroring floor or not.
TEST(FloorCheck, FailsAScaleManyTimesTooLarge) {
  for (const bool mirrors : {false, true}) {
    const FloorCheck c =
        check_floor(glossy_corridor_points(400.0), kHeightM, mirrors, FloorCheckOptions{});
    EXPECT_TRUE(c.checked);
    EXPECT_FALSE(c.passed);
    EXPECT_GT(c.deep, c.points);
  }
  // ... while a glossy corridor's reflections of the ceiling, deeper still, do not fail it.
  std::vector<EdgePoint> points = glossy_corridor_points(1.0);
  for (int i = 0; i < 15; ++i) points.push_back(point(1.0 + 0.1 * i, 1.0, -3.6 * kHeightM));
  const FloorCheck c = check_floor(points, kHeightM, true, FloorCheckOptions{});
  EXPECT_EQ(c.deep, 15);
  EXPECT_TRUE(c.passed);
}

TEST(ImageProblem, MissingFlatRepeatedOrUsable) {
  const Calibration calib = load_calibration("default");
  const cv::Size size(calib.camera.width_px(), calib.camera.height_px());
  cv::Mat noise(size, CV_8UC1), other(size, CV_8UC1);
  cv::randu(noise, 30, 220);
  cv::randu(other, 30, 220);
  const double stddev = MotionOptions{}.unusable_stddev;
  EXPECT_EQ(image_problem(cv::Mat(), noise, calib.camera, stddev), ImageProblem::kMissing);
  EXPECT_EQ(image_problem(cv::Mat(20, 20, CV_8UC1, cv::Scalar(9)), noise, calib.camera, stddev),
            ImageProblem::kMissing);  // not the camera's size
  EXPECT_EQ(image_problem(cv::Mat::zeros(size, CV_8UC1), noise, calib.camera, stddev),
            ImageProblem::kFlat);
  EXPECT_EQ(image_problem(noise.clone(), noise, calib.camera, stddev), ImageProblem::kRepeated);
  EXPECT_FALSE(image_problem(noise, other, calib.camera, stddev));
  EXPECT_FALSE(image_problem(noise, cv::Mat(), calib.camera, stddev));
  // One pixel differs: a real exposure, not a repeat.
  cv::Mat almost = noise.clone();
  almost.at<uint8_t>(size.height / 2, size.width / 2) ^= 1;
  EXPECT_FALSE(image_problem(almost, noise, calib.camera, stddev));
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{noise, noise, noise}, colour);
  EXPECT_FALSE(image_problem(colour, cv::Mat(), calib.camera, stddev));
}

}  // namespace
}  // namespace omninav

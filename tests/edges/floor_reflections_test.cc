#include "edges/floor_reflections.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/error.h"
#include "edges/floor_boundary.h"
#include "sim/ground_truth.h"
#include "sim/render_conditions.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav {
namespace {

// The true free floor along a robot-frame azimuth: distance at floor level to the first wall.
double true_floor_run(const sim::World& world, const Pose2& pose, double azimuth) {
  const double yaw = pose.heading_rad + azimuth;
  const auto d =
      sim::ray_depth(world, Eigen::Vector3d(pose.position_m.x(), pose.position_m.y(), 0.003),
                     Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0));
  return d ? *d : 1e9;
}

struct Counts {
  int checked = 0;
  int too_near = 0;  // the boundary nearer than 80 % of the true floor: a false obstacle
  int too_far = 0;   // beyond the true floor by more than 5 %: floor claimed free that is not
};

Counts count_bins(const FloorBoundary& fb, const sim::World& world, const Pose2& pose) {
  Counts c;
  for (size_t i = 0; i < fb.distance_m.size(); ++i) {
    const double truth = true_floor_run(world, pose, fb.bin_centre_rad(static_cast<int>(i)));
    if (truth > 4.0 || fb.distance_m[i] < 0.0) continue;
    ++c.checked;
    c.too_near += fb.distance_m[i] < 0.8 * truth;
    c.too_far += fb.distance_m[i] > 1.05 * truth;
  }
  return c;
}

Pose2 corridor_pose() {
  Pose2 pose;
  pose.position_m = {0.0, 0.0};
  pose.heading_rad = 0.5 * M_PI;  // along the corridor
  return pose;
}

FloorBoundaryOptions without_reflection_test() {
  FloorBoundaryOptions o;
  o.reflections.enabled = false;
  return o;
}

FloorBoundaryOptions with_reflection_test() {  // off by default (floor_reflections.h)
  FloorBoundaryOptions o;
  o.reflections.enabled = true;
  return o;
}

// The failure built on purpose: on a glossy floor the ceiling's edges along the corridor are
// mirrored 0.25 m either side of the robot's way, and without the test they are taken for the
// floor's end. With it, they are found as the mirror images of something at the ceiling's height
// (2.6 m) standing on the walls' feet, and left out; no bin is claimed free beyond the walls.
TEST(FloorReflections, GlossyCorridorCeilingEdgesLeftOut) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  const sim::Renderer renderer(world, calib, sim::apply_conditions({}, "gloss"));
  const Pose2 pose = corridor_pose();
  const cv::Mat image = renderer.render(pose, 3);
  const FloorBoundary before = detect_floor_boundary(image, calib, without_reflection_test());
  const FloorBoundary after = detect_floor_boundary(image, calib, with_reflection_test());
  const Counts b = count_bins(before, world, pose), a = count_bins(after, world, pose);
  std::cout << "too near: " << b.too_near << " of " << b.checked << " bins without the test, "
            << a.too_near << " of " << a.checked << " with it; " << after.reflection_pixels
            << " pixels left out\n";
  EXPECT_GE(b.too_near, 30);  // the failure is there
  EXPECT_LE(a.too_near, b.too_near / 2);
  EXPECT_EQ(a.too_far, b.too_far);  // nothing behind the walls becomes free
  ASSERT_FALSE(after.reflection_heights_m.empty());
  for (double H : after.reflection_heights_m) EXPECT_NEAR(H, world.ceiling_height_m, 0.2);
}

// On a matte floor nothing is a mirror image: the boundary is the one without the test.
TEST(FloorReflections, MatteCorridorFindsNone) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  const sim::Renderer renderer(world, calib);
  const cv::Mat image = renderer.render(corridor_pose(), 3);
  const FloorBoundary with = detect_floor_boundary(image, calib, with_reflection_test());
  const FloorBoundary without = detect_floor_boundary(image, calib, without_reflection_test());
  EXPECT_EQ(with.reflection_pixels, 0);
  EXPECT_TRUE(with.reflection_heights_m.empty());
  EXPECT_EQ(with.distance_m, without.distance_m);
}

// A low box straight ahead on the glossy floor is no reflection: its foot (and its own
// reflection, nearer still) stays the floor's end ahead.
TEST(FloorReflections, LowBoxOnGlossyFloorStaysAnObstacle) {
  const Calibration calib = load_calibration("default");
  sim::World world = sim::load_world("corridor_20m");
  sim::Box box;
  box.center = {0.0, 1.2};
  box.size_m = {0.4, 0.3};
  box.height_m = 0.3;
  box.albedo = 0.6;
  world.boxes.push_back(box);
  const sim::Renderer renderer(world, calib, sim::apply_conditions({}, "gloss"));
  const Pose2 pose = corridor_pose();
  const FloorBoundary fb =
      detect_floor_boundary(renderer.render(pose, 3), calib, with_reflection_test());
  int ahead = 0, stopped = 0;
  for (size_t i = 0; i < fb.distance_m.size(); ++i) {
    const double az = fb.bin_centre_rad(static_cast<int>(i));
    if (std::abs(az) > 5.0 * M_PI / 180.0) continue;  // the box spans some +-9 deg
    ++ahead;
    const double truth = true_floor_run(world, pose, az);
    stopped += fb.distance_m[i] >= 0.0 && fb.distance_m[i] <= 1.05 * truth;
  }
  EXPECT_EQ(stopped, ahead) << stopped << " of " << ahead << " bins ahead stop at the box";
}

TEST(FloorReflections, BadOptionsAreNamed) {
  FloorBoundaryOptions o;
  o.reflections.max_height_m = 0.1;
  o.reflections.min_height_above_camera_m = 0.2;
  try {
    o.check();
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_height_m"), std::string::npos) << e.what();
  }
  o = FloorBoundaryOptions{};
  o.reflections.min_explained_fraction = 1.5;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav

#include "edges/floor_reflections.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/error.h"
#include "edges/floor_boundary.h"
#include "edges/floor_truth.h"
#include "sim/ground_truth.h"
#include "sim/render_conditions.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav {
namespace {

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

// Earlier images 0.3 m and 0.15 m back along the way (the leg's parallax, as earlier_in_leg
// picks them).
std::vector<EarlierView> views_behind(const sim::Renderer& renderer, const Pose2& now) {
  std::vector<EarlierView> earlier;
  for (const double back : {0.3, 0.15}) {
    Pose2 then = now;
    then.position_m +=
        -back * Eigen::Vector2d(std::cos(now.heading_rad), std::sin(now.heading_rad));
    earlier.push_back(
        {renderer.render(then, 3), {Eigen::Matrix3d::Identity(), Eigen::Vector3d(back, 0, 0)}});
  }
  return earlier;
}

Pose2 ahead_in_corridor() {
  Pose2 now = corridor_pose();
  now.position_m.y() += 0.3;
  return now;
}

// The bins within `half_deg` of straight ahead.
std::vector<int> bins_ahead(const FloorBoundary& fb, double half_deg) {
  std::vector<int> out;
  for (size_t i = 0; i < fb.distance_m.size(); ++i) {
    if (std::abs(fb.bin_centre_rad(static_cast<int>(i))) < half_deg * M_PI / 180.0)
      out.push_back(static_cast<int>(i));
  }
  return out;
}

// On a glossy floor the ceiling's edges along the corridor are mirrored 0.25 m either side of
// the robot's way: the mirror test finds them as the mirror images of something at the ceiling's
// height (2.6 m) standing on the walls' feet. One image cannot refute a chance explanation, so
// alone it leaves nothing out.
TEST(FloorReflections, GlossyCorridorMirrorImagesFoundAtTheCeilingsHeight) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  const sim::Renderer renderer(world, calib, sim::apply_conditions({}, "gloss"));
  const cv::Mat image = renderer.render(corridor_pose(), 3);
  const FloorBoundary fb = detect_floor_boundary(image, calib);
  const FloorBoundary without = detect_floor_boundary(image, calib, without_reflection_test());
  EXPECT_GT(fb.mirror_pixels, 100);
  ASSERT_FALSE(fb.reflection_heights_m.empty());
  for (double H : fb.reflection_heights_m) EXPECT_NEAR(H, world.ceiling_height_m, 0.2);
  EXPECT_EQ(fb.reflection_pixels, 0);
  EXPECT_EQ(fb.distance_m, without.distance_m);
}

// The failure built on purpose: the lamps' reflections straight ahead, some 0.6 m away, are the
// floor's end in one image and the look before the leg never sees its way free. Against images
// 0.3 m and 0.15 m back they move as points 2-3 m below the floor do, and are left out; nothing
// behind the walls becomes free.
TEST(FloorReflections, ParallaxLeavesOutTheLampsAhead) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  const sim::Renderer renderer(world, calib, sim::apply_conditions({}, "gloss"));
  const Pose2 now = ahead_in_corridor();
  const std::vector<EarlierView> earlier = views_behind(renderer, now);
  const cv::Mat image = renderer.render(now, 3);
  const FloorBoundary alone = detect_floor_boundary(image, calib);
  const FloorBoundary told = detect_floor_boundary(image, calib, {}, FloorLook{&earlier, nullptr});
  const Counts a = count_bins(alone, world, now), t = count_bins(told, world, now);
  std::cout << "too near: " << a.too_near << " of " << a.checked << " bins alone, " << t.too_near
            << " of " << t.checked << " told; " << told.parallax_below << " below the floor, "
            << told.reflection_pixels << " left out\n";
  const std::vector<int> ahead = bins_ahead(told, 5.0);
  ASSERT_FALSE(ahead.empty());
  for (int i : ahead) {
    EXPECT_LT(alone.distance_m[i], 0.8) << "the failure is not there, bin " << i;
    EXPECT_GT(told.distance_m[i], 1.2) << "bin " << i;
  }
  EXPECT_GT(told.parallax_below, 0);
  EXPECT_EQ(t.too_far, a.too_far);
}

// On a matte floor nothing is a mirror image, and nothing moves as if below the floor: the
// boundary is the one without the tests.
TEST(FloorReflections, MatteCorridorLeavesNothingOut) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  const sim::Renderer renderer(world, calib);
  const Pose2 now = ahead_in_corridor();
  const std::vector<EarlierView> earlier = views_behind(renderer, now);
  const cv::Mat image = renderer.render(now, 3);
  const FloorBoundary with = detect_floor_boundary(image, calib, {}, FloorLook{&earlier, nullptr});
  const FloorBoundary without = detect_floor_boundary(image, calib, without_reflection_test());
  EXPECT_EQ(with.mirror_pixels, 0);
  EXPECT_EQ(with.reflection_pixels, 0);
  EXPECT_EQ(with.distance_m, without.distance_m);
}

// A low box straight ahead on the glossy floor is no reflection: its foot moves as the floor does
// (its own reflection, nearer still, stays too), so it stays the floor's end ahead.
// Also when the motion was measured (a trusted leg's last image: the parallax then needs no
// confirmation from the floor).
void expect_box_stays(const sim::Box& box, double half_width_deg) {
  const Calibration calib = load_calibration("default");
  sim::World world = sim::load_world("corridor_20m");
  world.boxes.push_back(box);
  const sim::Renderer renderer(world, calib, sim::apply_conditions({}, "gloss"));
  const Pose2 now = ahead_in_corridor();
  const std::vector<EarlierView> earlier = views_behind(renderer, now);
  const cv::Mat image = renderer.render(now, 3);
  for (const bool measured : {false, true}) {
    const FloorBoundary fb =
        detect_floor_boundary(image, calib, {}, FloorLook{&earlier, nullptr, measured});
    int stopped = 0;
    const std::vector<int> ahead = bins_ahead(fb, half_width_deg);
    ASSERT_FALSE(ahead.empty());
    for (int i : ahead) {
      const double truth = true_floor_run(world, now, fb.bin_centre_rad(i));
      EXPECT_LT(truth, 1.2);  // the box, about 1 m ahead
      stopped += fb.distance_m[i] >= 0.0 && fb.distance_m[i] <= 1.05 * truth;
    }
    EXPECT_EQ(stopped, static_cast<int>(ahead.size()))
        << "bins ahead that stop at the box, measured " << measured;
  }
}

// A box on the way, 1.5 m along the corridor (about 1 m ahead of ahead_in_corridor).
sim::Box box_ahead(const Eigen::Vector2d& size_m, double height_m,
                   double albedo = sim::Box{}.albedo) {
  sim::Box box;
  box.center = {0.0, 1.5};
  box.size_m = size_m;
  box.height_m = height_m;
  box.albedo = albedo;
  return box;
}

TEST(FloorReflections, LowBoxOnGlossyFloorStaysAnObstacle) {
  expect_box_stays(box_ahead({0.4, 0.3}, 0.3, 0.6), 5.0);  // the box spans some +-10 deg
}

// A chair's leg straight ahead, on the line the camera moved along: its edges run along their own
// curves in the earlier images, and where they end (its foot) moves as the floor does.
TEST(FloorReflections, ThinPostStraightAheadOnGlossyFloorStaysAnObstacle) {
  expect_box_stays(box_ahead({0.05, 0.05}, 0.7, 0.2), 1.0);  // the post spans some +-1.5 deg
}

// The failure built on purpose: a robot held back (its wheels slipping, the odometry counting
// 0.3 m not driven) sees the same image again; taken at its word, the odometry would put the
// floor's own edges below the floor and leave the walls' feet out. The floor does not confirm the
// motion (its edges are seen unmoved), so the parallax is not trusted and nothing is left out.
TEST(FloorReflections, RobotHeldBackLeavesNothingOut) {
  const Calibration calib = load_calibration("default");
  sim::World world = sim::load_world("corridor_20m");
  world.boxes.push_back(box_ahead({0.4, 0.3}, 0.3));
  const sim::Renderer renderer(world, calib, sim::apply_conditions({}, "gloss"));
  const Pose2 now = ahead_in_corridor();
  const cv::Mat image = renderer.render(now, 3);
  std::vector<EarlierView> earlier;
  for (const double back : {0.3, 0.15})
    earlier.push_back({image.clone(), {Eigen::Matrix3d::Identity(), Eigen::Vector3d(back, 0, 0)}});
  const FloorBoundary told = detect_floor_boundary(image, calib, {}, FloorLook{&earlier, nullptr});
  const FloorBoundary alone = detect_floor_boundary(image, calib);
  EXPECT_EQ(told.reflection_pixels, 0);
  EXPECT_EQ(told.distance_m, alone.distance_m);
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

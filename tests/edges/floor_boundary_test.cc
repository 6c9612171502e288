#include "edges/floor_boundary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "common/error.h"
#include "edges/floor_truth.h"
#include "sim/ground_truth.h"
#include "sim/render_conditions.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav {
namespace {

TEST(FloorBoundary, CorridorWallsFeetAtTheirDistance) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  const sim::Renderer renderer(world, calib);
  Pose2 pose;
  pose.position_m = {0.2, 7.0};
  pose.heading_rad = 88.0 * M_PI / 180.0;
  const FloorBoundary fb = detect_floor_boundary(renderer.render(pose, 3), calib);
  ASSERT_EQ(fb.distance_m.size(), 360u);
  int checked = 0, close = 0;
  for (size_t i = 0; i < fb.distance_m.size(); ++i) {
    const double az = fb.bin_centre_rad(static_cast<int>(i));
    const double truth = true_floor_run(world, pose, az);
    if (truth > 4.0) continue;  // far along the corridor: the bin's width spans metres of wall
    ++checked;
    // Within 5 % (a 1-degree bin spans a range of distances on an oblique wall) and never beyond
    // the wall: the floor is not claimed free where it is not.
    if (fb.distance_m[i] >= 0.0 && std::abs(fb.distance_m[i] - truth) <= 0.05 * truth) ++close;
  }
  EXPECT_GT(checked, 200);
  EXPECT_GE(close, 0.95 * checked) << close << " of " << checked;
  // Straight ahead the corridor is open (the right wall is 20 m away): the boundary is far.
  const int ahead = static_cast<int>(fb.distance_m.size() / 2);
  EXPECT_GT(fb.distance_m[ahead], 5.0);
  EXPECT_EQ(fb.points.size(), fb.distance_m.size() - fb.unseen_bins());
}

// Stronger sensor noise (3 grey levels) and JPEG compression (quality 75, blocks ringing at the
// mirror's inner rim) must not put obstacles on a free floor: the Canny thresholds follow the
// measured noise, and the rim margin exceeds a JPEG block.
TEST(FloorBoundary, CorridorUnderNoiseAndJpeg) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("corridor_20m");
  Pose2 pose;
  pose.position_m = {0.2, 7.0};
  pose.heading_rad = 88.0 * M_PI / 180.0;
  for (const std::string condition : {"noise", "jpeg", "noise,jpeg"}) {
    const sim::Renderer renderer(world, calib, sim::apply_conditions({}, condition));
    const FloorBoundary fb = detect_floor_boundary(renderer.render(pose, 3), calib);
    int checked = 0, close = 0, too_near = 0;
    for (size_t i = 0; i < fb.distance_m.size(); ++i) {
      const double truth = true_floor_run(world, pose, fb.bin_centre_rad(static_cast<int>(i)));
      if (truth > 4.0) continue;
      ++checked;
      if (fb.distance_m[i] >= 0.0 && std::abs(fb.distance_m[i] - truth) <= 0.05 * truth) ++close;
      if (fb.distance_m[i] >= 0.0 && fb.distance_m[i] < 0.8 * truth) ++too_near;
    }
    std::cout << condition << ": " << close << " of " << checked << " bins within 5 %, " << too_near
              << " too near\n";
    EXPECT_GE(close, 0.9 * checked) << condition;
    EXPECT_LE(too_near, 0.02 * checked) << condition;
    EXPECT_GT(fb.distance_m[fb.distance_m.size() / 2], 5.0) << condition;  // open ahead
  }
}

TEST(FloorBoundary, BlankImageSeesNoFloorAndBadOptionsAreNamed) {
  const Calibration calib = load_calibration("default");
  const cv::Mat blank(calib.camera.height_px(), calib.camera.width_px(), CV_8UC1, cv::Scalar(80));
  const FloorBoundary fb = detect_floor_boundary(blank, calib);
  EXPECT_EQ(fb.unseen_bins(), 360);  // nothing seen is nothing claimed free
  FloorBoundaryOptions bad;
  bad.bin_deg = 7.0;
  try {
    detect_floor_boundary(blank, calib, bad);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bin_deg"), std::string::npos);
  }
}

TEST(FloorBoundary, UnseenRunsTakeTheNearerSeenEnd) {
  FloorBoundary fb;
  fb.bin_rad = 2 * M_PI / 8;
  fb.distance_m = {1.0, -1, -1, 3.0, 2.0, -1, 4.0, -1};  // the last run wraps to bin 0
  const std::vector<double> filled = fb.filled_distance_m(0.5);
  const std::vector<double> expected = {1.0, 1.0, 1.0, 3.0, 2.0, 2.0, 4.0, 1.0};
  EXPECT_EQ(filled, expected);
  fb.distance_m.assign(8, -1.0);
  EXPECT_EQ(fb.filled_distance_m(0.5), std::vector<double>(8, 0.5));
}

// The bins' azimuths have one owner: a bin's centre falls in that bin; -pi starts bin 0 and pi
// ends the last.
TEST(FloorBoundary, BinCentresAndBinsAgree) {
  FloorBoundary fb;
  fb.bin_rad = 2 * M_PI / 8;
  fb.distance_m.assign(8, -1.0);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(fb.bin_of(fb.bin_centre_rad(i)), i);
  EXPECT_NEAR(fb.bin_centre_rad(4), M_PI / 8, 1e-12);  // the bin just left of forward
  EXPECT_EQ(fb.bin_of(-M_PI), 0);
  EXPECT_EQ(fb.bin_of(M_PI), 7);
  EXPECT_EQ(fb.bin_of(0.0), 4);
}

}  // namespace
}  // namespace omninav

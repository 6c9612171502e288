#include "places/place_descriptor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/error.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav {
namespace {

constexpr double kDeg = M_PI / 180.0;

class PlaceDescriptorTest : public ::testing::Test {
 protected:
  PlaceDescriptor at(double x, double y, double heading_deg, uint64_t seed = 1) const {
    Pose2 pose;
    pose.position_m = {x, y};
    pose.heading_rad = heading_deg * kDeg;
    return describe_place(renderer_.render(pose, seed), sampler_);
  }
  Calibration calib_ = load_calibration("default");
  sim::World world_ = sim::load_world("ring");
  sim::Renderer renderer_{world_, calib_};
  PanoramaSampler sampler_{calib_, PlaceOptions{}};
};

// A turn in place is a shift of the panorama: the match finds the turn, whichever way and however
// far, and the same place scores near 1 (the images differ by their noise only).
TEST_F(PlaceDescriptorTest, ATurnInPlaceIsFoundAsTheShift) {
  const PlaceDescriptor a = at(-7.0, 1.0, 90.0);
  for (double turn : {0.0, 37.0, -70.0, 135.0, 179.0}) {
    const PlaceMatch m = match_places(a, at(-7.0, 1.0, 90.0 + turn, 2));
    std::cout << "turn " << turn << ": yaw " << m.yaw_rad / kDeg << " score " << m.score << "\n";
    EXPECT_NEAR(std::remainder(m.yaw_rad / kDeg - turn, 360.0), 0.0, 1.5) << turn;
    EXPECT_GT(m.score, 0.9) << turn;
  }
}

// A place 0.3 m on and turned still matches it, better than the same corridor 6 m on, and better
// than the room through the wall.
TEST_F(PlaceDescriptorTest, ANearbyPlaceMatchesBetterThanAFarOne) {
  const PlaceDescriptor a = at(-7.0, 1.0, 90.0);
  const PlaceMatch near = match_places(a, at(-7.0, 1.3, 120.0, 2));
  const PlaceMatch far = match_places(a, at(-1.0, 4.0, 0.0, 2));
  const PlaceMatch room = match_places(a, at(-3.0, 1.0, 90.0, 2));
  std::cout << "near " << near.score << " (yaw " << near.yaw_rad / kDeg << "), far " << far.score
            << ", room " << room.score << "\n";
  EXPECT_NEAR(near.yaw_rad / kDeg, 30.0, 4.0);
  EXPECT_GT(near.score, far.score + 0.1);
  EXPECT_GT(near.score, room.score + 0.1);
}

TEST_F(PlaceDescriptorTest, AnImageOfAnotherSizeIsRefused) {
  EXPECT_THROW(describe_place(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), sampler_), InputError);
  EXPECT_THROW(match_places(PlaceDescriptor{}, at(-7.0, 1.0, 90.0)), InputError);
}

}  // namespace
}  // namespace omninav

#include "navigator/place_memory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The ring's west corridor driven north a stop at a time, then back at the second stop's place
// turned round: the memory offers that stop as a loop candidate with the turn between the two
// images, never a stop fewer than min_gap_stops back, and none where the estimate says the robot
// is far from every earlier stop (the same image, a drifted estimate beyond the search radius).
TEST(PlaceMemory, ComingBackOffersTheEarlierStopAsACandidate) {
  const Calibration calib = load_calibration("default");
  const sim::World world = sim::load_world("ring");
  const sim::Renderer renderer(world, calib);
  const auto image = [&](double x, double y, double heading_deg) {
    Pose2 p;
    p.position_m = {x, y};
    p.heading_rad = heading_deg * kDeg;
    return renderer.render(p, 7);
  };
  const auto pose = [](double x, double y, double heading_deg) {
    Pose2 p;
    p.position_m = {x, y};
    p.heading_rad = heading_deg * kDeg;
    return p;
  };
  LoopCandidateOptions o;
  PlaceMemory memory(calib, o);
  double driven = 0.0;
  int stop = 0;
  for (double y = -3.75; y <= 3.8; y += 1.25, ++stop, driven += 1.25) {
    // Driving on: every earlier stop is at most a stop's leg behind the gap.
    EXPECT_FALSE(memory.observe(stop, pose(-7.0, y, 90.0), driven, image(-7.0, y, 90.0))) << stop;
  }
  ASSERT_EQ(stop, 7);
  stop = 9;  // two more stops elsewhere
  driven += 2.5;
  // Back at stop 1's place (y = -2.5), turned round and 0.2 m aside.
  const auto back = memory.observe(stop, pose(-6.8, -2.5, -90.0), driven, image(-6.8, -2.5, -90.0));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->stop, 1);  // of the stops 8 or more back (0 and 1), the one there
  EXPECT_NEAR(std::remainder(back->yaw_rad / kDeg - 180.0, 360.0), 0.0, 5.0);
  EXPECT_GE(back->score, o.min_score);
  // The same image where the estimate has drifted 3 m off: no earlier stop is near enough.
  EXPECT_FALSE(memory.observe(stop + 1, pose(-4.0, 2.0, -90.0), driven, image(-6.8, -2.5, -90.0)));
}

}  // namespace
}  // namespace omninav

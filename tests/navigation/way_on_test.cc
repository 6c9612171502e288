#include "navigation/way_on.h"

#include <gtest/gtest.h>

#include <cmath>

namespace omninav {
namespace {

constexpr double kRetryM = 2.0;
const double kDeg = M_PI / 180.0;

TEST(WayOn, FollowsHeadingsWithinAQuarterTurn) {
  WayOn way;
  way.follow(60 * kDeg, {1.0, 0.0}, kRetryM);
  EXPECT_NEAR(way.heading_rad, 60 * kDeg, 1e-12);
  way.follow(145 * kDeg, {1.5, 1.0}, kRetryM);  // 85 deg on from 60: still following
  EXPECT_NEAR(way.heading_rad, 145 * kDeg, 1e-12);
  EXPECT_FALSE(way.turned_away_at.has_value());
}

// A turn away keeps the way on (the next stop turns back to it); a second turn away near the
// same place takes the new heading; one far from it is a new place to try once more.
TEST(WayOn, KeepsItThroughOneTurnAwayPerPlace) {
  WayOn way;
  way.follow(M_PI, {5.0, 0.0}, kRetryM);  // the look found only the way back free
  EXPECT_NEAR(way.heading_rad, 0.0, 1e-12);
  ASSERT_TRUE(way.turned_away_at.has_value());
  EXPECT_NEAR(way.bearing_rad(M_PI), M_PI, 1e-12);
  way.follow(0.0, {3.75, 0.0}, kRetryM);  // back toward it
  way.follow(M_PI, {9.0, 0.0}, kRetryM);  // blocked again, farther on
  EXPECT_NEAR(way.heading_rad, 0.0, 1e-12);
  ASSERT_TRUE(way.turned_away_at.has_value());
  EXPECT_NEAR(way.turned_away_at->x(), 9.0, 1e-12);
  way.follow(-170 * kDeg, {8.9, 0.1}, kRetryM);  // and again there: a dead end
  EXPECT_NEAR(way.heading_rad, -170 * kDeg, 1e-12);
  EXPECT_FALSE(way.turned_away_at.has_value());
}

// The navigator hands the turn after a stop and the next leg's start the same heading at the
// same place: a turn away the robot then drives is the way on.
TEST(WayOn, ATurnAwayDrivenFromThatPlaceIsTheWayOn) {
  WayOn way;
  way.follow(170 * kDeg, {4.0, 1.0}, kRetryM);  // the turn after the stop
  EXPECT_NEAR(way.heading_rad, 0.0, 1e-12);
  way.follow(170 * kDeg, {4.0, 1.0}, kRetryM);  // the next leg starts that way
  EXPECT_NEAR(way.heading_rad, 170 * kDeg, 1e-12);
  EXPECT_FALSE(way.turned_away_at.has_value());

  WayOn back;  // the look before the next leg turned the robot back toward it first
  back.follow(170 * kDeg, {4.0, 1.0}, kRetryM);
  back.follow(20 * kDeg, {4.0, 1.0}, kRetryM);
  EXPECT_NEAR(back.heading_rad, 20 * kDeg, 1e-12);
  EXPECT_TRUE(back.turned_away_at.has_value());
}

TEST(WayOn, BearingIsWrapped) {
  WayOn way;
  way.heading_rad = 170 * kDeg;
  EXPECT_NEAR(way.bearing_rad(-170 * kDeg), -20 * kDeg, 1e-12);
}

}  // namespace
}  // namespace omninav

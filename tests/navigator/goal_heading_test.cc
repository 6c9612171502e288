#include "navigator/goal_heading.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/units.h"

namespace omninav {
namespace {

EmptyArea area_deg(double start, double end) {
  const double c = 0.5 * (start + end);
  return {start * kRadPerDeg, end * kRadPerDeg, c * kRadPerDeg};
}

constexpr double kMinWidthRad = 20.0 * kRadPerDeg;

// The bearing well inside an area: straight at the goal.
TEST(GoalHeading, InsideAnAreaTurnsStraightAtTheGoal) {
  const auto h = choose_goal_heading({area_deg(-10, 10), area_deg(30, 120)}, 70 * kRadPerDeg,
                                     kMinWidthRad, GoalHeadingOptions{});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->area, 1);
  EXPECT_TRUE(h->straight_at_goal);
  EXPECT_NEAR(h->heading_change_rad, 70 * kRadPerDeg, 1e-12);
}

// Inside, but near the area's end: clamped half the robot's angular width from it, so that the
// body stays inside the area.
TEST(GoalHeading, InsideNearTheEndIsClampedIntoTheArea) {
  const auto h = choose_goal_heading({area_deg(30, 120)}, 115 * kRadPerDeg, kMinWidthRad,
                                     GoalHeadingOptions{});
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->heading_change_rad, 110 * kRadPerDeg, 1e-12);
  const auto low =
      choose_goal_heading({area_deg(30, 120)}, 31 * kRadPerDeg, kMinWidthRad, GoalHeadingOptions{});
  ASSERT_TRUE(low);
  EXPECT_NEAR(low->heading_change_rad, 40 * kRadPerDeg, 1e-12);
}

// Outside every area: the centre of the one closest to the bearing (not to the current heading).
TEST(GoalHeading, OutsideTakesTheCentreOfTheClosestArea) {
  GoalHeadingOptions options;
  options.hysteresis_deg = 0.0;
  const auto h = choose_goal_heading({area_deg(-15, 15), area_deg(60, 90), area_deg(-120, -90)},
                                     -60 * kRadPerDeg, kMinWidthRad, options);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->area, 2);
  EXPECT_FALSE(h->straight_at_goal);
  EXPECT_NEAR(h->heading_change_rad, -105 * kRadPerDeg, 1e-12);
}

// Across the +-180 deg seam: an area from 150 to -150 deg holds a goal behind the robot.
TEST(GoalHeading, AreasAcrossTheSeam) {
  const EmptyArea behind{150 * kRadPerDeg, -150 * kRadPerDeg, M_PI};
  EXPECT_NEAR(angular_offset_to_area(behind, 175 * kRadPerDeg), 0.0, 1e-12);
  EXPECT_NEAR(angular_offset_to_area(behind, -170 * kRadPerDeg), 0.0, 1e-12);
  EXPECT_NEAR(angular_offset_to_area(behind, 140 * kRadPerDeg), 10 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(angular_offset_to_area(behind, -130 * kRadPerDeg), 20 * kRadPerDeg, 1e-12);
  const auto h = choose_goal_heading({area_deg(-10, 10), behind}, -175 * kRadPerDeg, kMinWidthRad,
                                     GoalHeadingOptions{});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->area, 1);
  EXPECT_NEAR(h->heading_change_rad, -175 * kRadPerDeg, 1e-12);
}

// Everything empty (the decision's full-circle area): straight at the goal, whatever its bearing.
TEST(GoalHeading, FullCircleIsStraightAtTheGoal) {
  const EmptyArea all{-M_PI, M_PI, 0.0};
  const auto h = choose_goal_heading({all}, -135 * kRadPerDeg, kMinWidthRad, GoalHeadingOptions{});
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->straight_at_goal);
  EXPECT_NEAR(h->heading_change_rad, -135 * kRadPerDeg, 1e-12);
}

// Hysteresis: the area ahead (holding the forward direction) stays chosen while another is less
// than hysteresis_deg closer to the goal's bearing; beyond that the other wins.
TEST(GoalHeading, HysteresisKeepsTheAreaAhead) {
  GoalHeadingOptions options;
  options.hysteresis_deg = 20.0;
  const std::vector<EmptyArea> areas = {area_deg(-20, 20), area_deg(60, 100)};
  // Goal at 45 deg: 25 deg past the area ahead, 15 deg before the other.
  const auto keep = choose_goal_heading(areas, 45 * kRadPerDeg, kMinWidthRad, options);
  ASSERT_TRUE(keep);
  EXPECT_EQ(keep->area, 0);
  EXPECT_NEAR(keep->heading_change_rad, 0.0, 1e-12);
  // Goal at 55 deg: 35 against 5, more than the hysteresis apart.
  const auto change = choose_goal_heading(areas, 55 * kRadPerDeg, kMinWidthRad, options);
  ASSERT_TRUE(change);
  EXPECT_EQ(change->area, 1);
  EXPECT_NEAR(change->heading_change_rad, 80 * kRadPerDeg, 1e-12);
  // Without hysteresis the 45 deg goal goes to the nearer area.
  options.hysteresis_deg = 0.0;
  EXPECT_EQ(choose_goal_heading(areas, 45 * kRadPerDeg, kMinWidthRad, options)->area, 1);
}

// No area within max_offset_deg of the goal's bearing: no goal heading (the navigator explores).
TEST(GoalHeading, NoAreaFacingTheGoalExplores) {
  GoalHeadingOptions options;
  options.max_offset_deg = 60.0;
  EXPECT_FALSE(choose_goal_heading({area_deg(-20, 20)}, 100 * kRadPerDeg, kMinWidthRad, options));
  EXPECT_TRUE(choose_goal_heading({area_deg(-20, 20)}, 70 * kRadPerDeg, kMinWidthRad, options));
  EXPECT_FALSE(choose_goal_heading({}, 0.0, kMinWidthRad, options));
}

TEST(GoalHeading, OptionsAreChecked) {
  GoalHeadingOptions options;
  options.max_offset_deg = 0.0;
  EXPECT_THROW(options.check(), InputError);
  options = {};
  options.hysteresis_deg = -1.0;
  EXPECT_THROW(options.check(), InputError);
  EXPECT_NO_THROW(GoalHeadingOptions{}.check());
}

}  // namespace
}  // namespace omninav

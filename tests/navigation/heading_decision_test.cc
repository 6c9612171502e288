#include "navigation/heading_decision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/units.h"
#include "geometry/rigid3.h"

namespace omninav {
namespace {

// Points on a straight wall through `a` and `b` (robot frame), every 2 cm.
void add_wall(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              std::vector<Eigen::Vector2d>* out) {
  const int n = static_cast<int>((b - a).norm() / 0.02);
  for (int i = 0; i <= n; ++i) out->push_back(a + (double(i) / n) * (b - a));
}

// A 1.8 m corridor seen by a robot at lateral offset `y0`, heading `yaw` off the corridor axis.
std::vector<Eigen::Vector2d> corridor(double y0, double yaw) {
  std::vector<Eigen::Vector2d> world;
  add_wall({-4, 0.9}, {4, 0.9}, &world);
  add_wall({-4, -0.9}, {4, -0.9}, &world);
  std::vector<Eigen::Vector2d> robot;
  const Eigen::Rotation2Dd robot_from_world(-yaw);
  for (const auto& p : world) robot.push_back(robot_from_world * (p - Eigen::Vector2d(0, y0)));
  return robot;
}

TEST(HeadingDecision, CorridorCentreKeepsTheHeading) {
  for (DecisionStrategy s : {DecisionStrategy::kSectors, DecisionStrategy::kLines}) {
    DecisionOptions o;
    o.strategy = s;
    const HeadingDecision d = decide_heading(corridor(0.0, 0.0), {}, o);
    ASSERT_EQ(d.status, DecisionStatus::kOk) << to_string(s);
    EXPECT_LT(std::abs(d.heading_change_rad), 5 * kRadPerDeg) << to_string(s);
    EXPECT_EQ(d.empty_areas.size(), 2u) << to_string(s);  // ahead and behind
  }
}

TEST(HeadingDecision, AngledTowardAWallTurnsAway) {
  for (DecisionStrategy s : {DecisionStrategy::kSectors, DecisionStrategy::kLines}) {
    DecisionOptions o;
    o.strategy = s;
    // Near the left wall and heading 30 deg toward it: turn right (clockwise, negative).
    const HeadingDecision d = decide_heading(corridor(0.4, 30 * kRadPerDeg), {}, o);
    ASSERT_EQ(d.status, DecisionStatus::kOk) << to_string(s);
    EXPECT_LT(d.heading_change_rad, -20 * kRadPerDeg) << to_string(s);
    // ... and the mirror image turns left.
    const HeadingDecision m = decide_heading(corridor(-0.4, -30 * kRadPerDeg), {}, o);
    EXPECT_GT(m.heading_change_rad, 20 * kRadPerDeg) << to_string(s);
  }
}

TEST(HeadingDecision, EnclosedGivesNoEmptyArea) {
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < 720; ++i)
    ring.push_back(1.0 *
                   Eigen::Vector2d(std::cos(i * 0.5 * kRadPerDeg), std::sin(i * 0.5 * kRadPerDeg)));
  for (DecisionStrategy s : {DecisionStrategy::kSectors, DecisionStrategy::kLines}) {
    DecisionOptions o;
    o.strategy = s;
    EXPECT_EQ(decide_heading(ring, {}, o).status, DecisionStatus::kNoEmptyArea) << to_string(s);
  }
}

TEST(HeadingDecision, SectorsTolerateAFewFalsePlanePoints) {
  std::vector<Eigen::Vector2d> points = corridor(0.0, 0.0);
  points.push_back(
      {1.5, 0.02});  // stray points spread ahead, one per sector ([Textureless-Nav] Fig. 6)
  points.push_back({1.4, -0.03});
  points.push_back({1.6, 0.25});
  points.push_back({1.5, 0.35});
  points.push_back({1.5, -0.35});
  DecisionOptions o;
  const HeadingDecision d = decide_heading(points, {}, o);
  ASSERT_EQ(d.status, DecisionStatus::kOk);
  EXPECT_LT(std::abs(d.heading_change_rad), 5 * kRadPerDeg);
  o.empty_sector_max_points = 0;  // without the tolerance they close the way ahead ...
  const HeadingDecision strict = decide_heading(points, {}, o);
  ASSERT_EQ(strict.status, DecisionStatus::kOk);
  EXPECT_GT(std::abs(strict.heading_change_rad), 150 * kRadPerDeg);  // ... and the robot turns back
}

TEST(HeadingDecision, RangeLimitsWhatCounts) {
  // A wall 3 m ahead blocks nothing within the default 2 m range.
  std::vector<Eigen::Vector2d> points = corridor(0.0, 0.0);
  add_wall({3.0, -0.9}, {3.0, 0.9}, &points);
  DecisionOptions o;
  EXPECT_LT(std::abs(decide_heading(points, {}, o).heading_change_rad), 5 * kRadPerDeg);
  EXPECT_EQ(decide_heading(points, {}, o).empty_areas.size(), 2u);
  o.range_m = 10.0;        // unlimited: the way ahead is closed, only behind is open
  o.min_width_deg = 23.0;  // the 2 m default, not the (smaller) one derived at 10 m
  const HeadingDecision far = decide_heading(points, {}, o);
  EXPECT_TRUE(far.status == DecisionStatus::kNoEmptyArea ||
              std::abs(far.heading_change_rad) > 90 * kRadPerDeg);
}

TEST(HeadingDecision, DefaultMinimumWidthFromRobotSize) {
  DecisionOptions o;
  EXPECT_NEAR(o.min_width_rad({}), 2 * std::asin((0.25 + 0.08) / 2.0),
              1e-12);  // radius + margin at 2 m
  o.min_width_deg = 30;
  EXPECT_NEAR(o.min_width_rad({}), 30 * kRadPerDeg, 1e-12);
  o.sector_width_deg = 7;
  EXPECT_ANY_THROW(o.check());
}

// Options are checked where they enter (DecisionOptions::check, RobotGeometry::check: InputError
// naming the field); decide_heading takes them as checked and refuses, as the caller's bug, the
// values that would break the sectors or find room where there is none.
TEST(HeadingDecision, UncheckedOptionsAreTheCallersBug) {
  const std::vector<Eigen::Vector2d> wall = {{1.0, 0.0}, {1.0, 0.1}};
  const auto expect_callers_bug = [&](const std::string& field, const RobotGeometry& robot,
                                      const DecisionOptions& o) {
    EXPECT_ANY_THROW({
      robot.check();
      o.check();
    }) << field;
    try {
      decide_heading(wall, robot, o);
      ADD_FAILURE() << field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "decide_heading: unchecked options: " + field);
    }
  };
  const auto with = [](auto change) {
    DecisionOptions o;
    change(o);
    return o;
  };
  expect_callers_bug("radius_m", RobotGeometry{0.0}, {});
  expect_callers_bug("range_m", {}, with([](DecisionOptions& o) { o.range_m = 0.0; }));
  expect_callers_bug("sector_width_deg", {},
                     with([](DecisionOptions& o) { o.sector_width_deg = 0; }));
  expect_callers_bug("sector_width_deg", {},
                     with([](DecisionOptions& o) { o.sector_width_deg = 1000; }));
  expect_callers_bug("clearance_margin_m", {},
                     with([](DecisionOptions& o) { o.clearance_margin_m = -0.1; }));
  expect_callers_bug("min_width_deg", {}, with([](DecisionOptions& o) { o.min_width_deg = 0.0; }));
  // The message of the check where options enter is unchanged.
  try {
    with([](DecisionOptions& o) { o.range_m = 0.0; }).check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "decision options: range_m: must be in (0, 1000] (got 0)");
  }
}

}  // namespace
}  // namespace omninav

#include "navigation/local_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/units.h"

namespace omninav {
namespace {

// Floor seen out to `radius_m` all around (1-deg bins), and a row of obstacle points from a to b.
FloorView room(double radius_m) {
  FloorView v;
  v.bin_rad = kRadPerDeg;
  v.floor_m.assign(360, radius_m);
  return v;
}
void add_row(FloorView* v, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  for (int s = 0; s <= 40; ++s) v->obstacles.push_back(a + (b - a) * s / 40.0);
}
double clearance(const FloorView& v, const Eigen::Vector2d& p) {
  double c = 1e9;
  for (const Eigen::Vector2d& q : v.obstacles) c = std::min(c, (q - p).norm());
  return c;
}

// A corridor 1.6 m wide with a bar across its right part 0.9 m ahead: the way on is a step to
// the left and on; the path keeps its half width from everything and its first stretch turns
// left, short of the bar.
TEST(LocalPath, StepsAsideRoundWhatBlocksTheWayAhead) {
  FloorView v = room(3.0);
  add_row(&v, {-1.0, 0.8}, {3.0, 0.8});
  add_row(&v, {-1.0, -0.8}, {3.0, -0.8});
  add_row(&v, {0.9, -0.8}, {0.9, 0.15});
  const double half_width = 0.3;
  const auto path = plan_local_path(v, 0.0, half_width, 1.25, LocalPathOptions{});
  ASSERT_TRUE(path.has_value());
  EXPECT_GT(path->heading_rad, 10 * kRadPerDeg);
  EXPECT_LT(path->heading_rad, 80 * kRadPerDeg);
  EXPECT_GE(path->leg_m, LocalPathOptions{}.min_leg_m);
  EXPECT_LE(path->leg_m, 1.25 + 1e-9);
  for (const Eigen::Vector2d& p : path->points) {
    if (p.norm() > 0.1) {
      EXPECT_GE(clearance(v, p), half_width - 1e-9) << p.transpose();
    }
  }
  // It ends past the bar, ahead.
  EXPECT_GT(path->points.back().x(), 1.2);
  // The straight stretch itself is clear of the bar.
  const Eigen::Vector2d end =
      path->leg_m * Eigen::Vector2d(std::cos(path->heading_rad), std::sin(path->heading_rad));
  EXPECT_GE(clearance(v, end), half_width - 1e-9);
}

// Nothing in the way: straight at the wanted bearing, as long as allowed.
TEST(LocalPath, OpenFloorGoesStraightAtTheWantedBearing) {
  const auto path = plan_local_path(room(3.0), 0.5, 0.3, 1.25, LocalPathOptions{});
  ASSERT_TRUE(path.has_value());
  EXPECT_NEAR(path->heading_rad, 0.5, 3 * kRadPerDeg);
  EXPECT_GT(path->leg_m, 1.1);
}

// Walled in (the floor seen only 0.6 m around) or a wall across everything ahead: no path.
TEST(LocalPath, NoPathWhenNothingLeadsOn) {
  EXPECT_FALSE(plan_local_path(room(0.6), 0.0, 0.3, 1.25, LocalPathOptions{}).has_value());
  FloorView v = room(3.0);
  add_row(&v, {0.8, -3.0}, {0.8, 3.0});
  LocalPathOptions ahead_only;
  ahead_only.max_offset_deg = 60.0;
  EXPECT_FALSE(plan_local_path(v, 0.0, 0.3, 1.25, ahead_only).has_value());
}

TEST(LocalPath, OptionsAreChecked) {
  LocalPathOptions o;
  EXPECT_NO_THROW(o.check());
  o.cell_m = 0.0;
  EXPECT_THROW(o.check(), InputError);
  o = {};
  o.reach_m = 0.05;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav

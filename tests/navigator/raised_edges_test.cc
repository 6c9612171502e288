#include "navigator/raised_edges.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/units.h"

namespace omninav {
namespace {

// The floor boundary (1-deg bins) of open floor 5.5 m around with an edge across the way `ahead_m`
// in front, |y| <= 0.3 m, `factor` times as far as it stands (1: on the floor; a table top's
// front edge 0.74 m high seen from 1 m: 3.85).
FloorBoundary edge_ahead(double ahead_m, double factor) {
  FloorBoundary fb;
  fb.bin_rad = kRadPerDeg;
  fb.distance_m.assign(360, 5.5);
  for (int i = 0; i < 360; ++i) {
    const double az = fb.bin_centre_rad(i);
    if (std::cos(az) > 0.0 && std::abs(ahead_m * std::tan(az)) <= 0.3)
      fb.distance_m[i] = std::min(5.5, factor * ahead_m / std::cos(az));
  }
  return fb;
}

// A table top's edge 0.8 m ahead, seen before and after a 0.14 m step: found where it stands
// (not where the floor boundary puts it, 3.1 m away), nothing else.
TEST(RaisedEdges, ATableTopAheadIsWhereItStands) {
  const double k = 1.0 / (1.0 - 0.74), step = 0.14;
  const auto raised =
      raised_edges(edge_ahead(0.8 + step, k), edge_ahead(0.8, k), step, RaisedEdgeOptions{});
  ASSERT_GE(raised.size(), 10u);
  for (const Eigen::Vector2d& p : raised) {
    EXPECT_NEAR(p.x(), 0.8, 0.06) << p.transpose();  // its ends a little nearer
    EXPECT_LE(std::abs(p.y()), 0.35) << p.transpose();
  }
}

// An edge on the floor comes a step nearer per step: not raised; nor is anything without a
// step, or seen in one image only.
TEST(RaisedEdges, TheFloorIsNotRaised) {
  const double step = 0.14;
  EXPECT_TRUE(
      raised_edges(edge_ahead(0.9 + step, 1.0), edge_ahead(0.9, 1.0), step, RaisedEdgeOptions{})
          .empty());
  EXPECT_TRUE(
      raised_edges(edge_ahead(1.0, 3.85), edge_ahead(0.9, 3.85), 0.0, RaisedEdgeOptions{}).empty());
  FloorBoundary unseen = edge_ahead(1.0, 3.85);
  for (double& d : unseen.distance_m) d = -1.0;
  EXPECT_TRUE(raised_edges(unseen, edge_ahead(0.9, 3.85), step, RaisedEdgeOptions{}).empty());
}

// Three images a step apart: both pairs put the table top 0.8 m and then 0.66 m ahead, the
// same place seen from a step nearer: confirmed. A nearer edge that only the second pair shows
// (an occlusion's end: nothing there in the first pair) is not; nor is one the first pair put
// elsewhere.
TEST(RaisedEdges, ConfirmedWhereTwoPairsPutIt) {
  const double k = 1.0 / (1.0 - 0.74), step = 0.14;
  const RaisedEdgeOptions o;
  const auto first = raised_edges(edge_ahead(0.8 + step, k), edge_ahead(0.8, k), step, o);
  const auto second = raised_edges(edge_ahead(0.8, k), edge_ahead(0.8 - step, k), step, o);
  ASSERT_FALSE(second.empty());
  EXPECT_EQ(confirmed_raised_edges(first, second, step, o).size(), second.size());
  EXPECT_TRUE(confirmed_raised_edges({}, second, step, o).empty());
  std::vector<Eigen::Vector2d> elsewhere = first;
  for (Eigen::Vector2d& p : elsewhere) p.x() += 0.5;
  EXPECT_TRUE(confirmed_raised_edges(elsewhere, second, step, o).empty());
}

// A confirmed table top's edge ends the leg once it is within stop_within_m (0.25 m) of the
// robot's front (radius 0.25 m), in the swept path (0.3 m a side), and within the leg's rest:
// farther, the leg goes on (a stop 1.3 m short of it left the decision to choose it again);
// unset, anywhere in the rest of the leg does.
TEST(RaisedEdges, TheLegEndsNearTheEdgeNotFarFromIt) {
  RaisedEdgeOptions o;
  const double radius = 0.25, half_width = 0.3;
  const std::vector<Eigen::Vector2d> near{{0.45, 0.1}}, far{{1.0, 0.1}}, aside{{0.45, 0.4}};
  EXPECT_TRUE(raised_edge_stops_leg(near, 1.0, radius, half_width, o));
  EXPECT_FALSE(raised_edge_stops_leg(far, 1.0, radius, half_width, o));
  EXPECT_FALSE(raised_edge_stops_leg(aside, 1.0, radius, half_width, o));
  EXPECT_FALSE(raised_edge_stops_leg({}, 1.0, radius, half_width, o));
  // Past the leg's end and the robot's radius nothing stops it, however near.
  EXPECT_FALSE(raised_edge_stops_leg(near, 0.1, radius, half_width, o));
  o.stop_within_m.reset();
  EXPECT_TRUE(raised_edge_stops_leg(far, 1.0, radius, half_width, o));
  EXPECT_FALSE(raised_edge_stops_leg(far, 0.5, radius, half_width, o));
}

TEST(RaisedEdges, OptionsAreChecked) {
  RaisedEdgeOptions o;
  EXPECT_NO_THROW(o.check());
  o.min_factor = 1.0;
  EXPECT_THROW(o.check(), InputError);
  o = {};
  o.max_bearing_deg = 90.0;
  EXPECT_THROW(o.check(), InputError);
  o = {};
  o.confirm_m = 0.0;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav

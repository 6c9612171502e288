#include "navigation/unvisited.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/error.h"

namespace omninav {
namespace {

const double kDeg = M_PI / 180.0;
const double kFar = std::numeric_limits<double>::infinity();  // no wall seen along the heading
const FloorReach far = [](double) { return kFar; };

EmptyArea area_at(double centre_deg, double half_width_deg = 10.0) {
  return {(centre_deg - half_width_deg) * kDeg, (centre_deg + half_width_deg) * kDeg,
          centre_deg * kDeg};
}

// A stem driven up +y from the origin to (0, 7.5).
const std::vector<Eigen::Vector2d> kStem = {{0.0, 0.0}, {0.0, 1.25}, {0.0, 2.5}, {0.0, 3.75},
                                            {0.0, 5.0}, {0.0, 6.25}, {0.0, 7.5}};

TEST(Unvisited, SomewhereNewIsFarFromTheTrack) {
  const UnvisitedOptions o;
  const Eigen::Vector2d at(0.0, 7.5);
  EXPECT_TRUE(
      leads_somewhere_new(Visited{kStem, {}}, at, 0.0, kFar, o));  // an L's branch: 3.5 m off
  EXPECT_TRUE(
      leads_somewhere_new(Visited{kStem, {}}, at, 90 * kDeg, kFar, o));  // on past the stem's end
  EXPECT_FALSE(leads_somewhere_new(Visited{kStem, {}}, at, -90 * kDeg, kFar,
                                   o));  // straight back down the stem
  // Down the stem's other half, 45 deg off straight back: 2.5 m off, so new at 2 m ...
  EXPECT_TRUE(leads_somewhere_new(Visited{kStem, {}}, at, -45 * kDeg, kFar, o));
  // ... but 30 deg off it lands 1.75 m off the stem, where the robot saw from it.
  EXPECT_FALSE(leads_somewhere_new(Visited{kStem, {}}, at, -60 * kDeg, kFar, o));
  EXPECT_TRUE(leads_somewhere_new(Visited{}, at, 0.0, kFar, o));  // no track: everywhere is new
  EXPECT_FALSE(
      leads_somewhere_new(Visited{{{3.5, 0.0}}, {}}, {0.0, 0.0}, 0.0, kFar, o));  // one place seen
  EXPECT_TRUE(leads_somewhere_new(Visited{{{3.5, 0.0}}, {}}, {0.0, 0.0}, M_PI, kFar, o));
}

// One leg up from the start, turned back: the start's wall 2.07 m ahead ends the floor there, so
// the look stops at it, near the start; seen through the wall it would land 2.25 m off: new.
TEST(Unvisited, TheLookEndsWhereTheFloorEnds) {
  const UnvisitedOptions o;
  const std::vector<Eigen::Vector2d> track = {{0.0, 0.0}, {0.0, 1.25}};
  EXPECT_FALSE(leads_somewhere_new(Visited{track, {}}, {0.0, 1.25}, -90 * kDeg, 2.07, o));
  EXPECT_TRUE(leads_somewhere_new(Visited{track, {}}, {0.0, 1.25}, -90 * kDeg, kFar, o));
  const Pose2 pose{{0.0, 1.25}, -90 * kDeg};
  const FloorReach walled = [](double bearing) { return std::abs(bearing) < 0.5 ? 2.07 : 0.5; };
  EXPECT_FALSE(closest_new_area({area_at(0.0)}, Visited{track, {}}, pose, walled, o).has_value());
  EXPECT_TRUE(closest_new_area({area_at(0.0)}, Visited{track, {}}, pose, far, o).has_value());
}

// Turned back at (5.75, 0) (something there: a table top, a person), one leg back toward the
// start: on toward that place leads past it, 2.25 m from the track's end, but not somewhere new:
// the robot would only turn back there again. Beside it is another matter.
TEST(Unvisited, PastWhereTheRobotTurnedBackIsNotNew) {
  const UnvisitedOptions o;
  const std::vector<Eigen::Vector2d> track = {{0.0, 0.0}, {1.25, 0.0}, {2.5, 0.0}, {3.75, 0.0},
                                              {5.0, 0.0}, {5.75, 0.0}, {4.5, 0.0}};
  const Eigen::Vector2d at(4.5, 0.0);
  EXPECT_TRUE(leads_somewhere_new(Visited{track, {}}, at, 0.0, kFar, o));
  EXPECT_FALSE(leads_somewhere_new(Visited{track, {{5.75, 0.0}}}, at, 0.0, kFar, o));
  EXPECT_TRUE(leads_somewhere_new(Visited{track, {{5.75, 0.0}}}, at, 60 * kDeg, kFar, o));
  // Standing where it turned back, the place does not block every heading from itself.
  EXPECT_TRUE(leads_somewhere_new(Visited{track, {{4.5, 0.0}}}, at, 0.0, kFar, o));
}

// Driven up the stem and down it again to its bottom (a dead end), turned round: up the stem a
// second time leads where the robot has been, and so does every area there: the papers' rule
// stands.
TEST(Unvisited, WhereEverythingWasSeenNothingIsNew) {
  const UnvisitedOptions o;
  std::vector<Eigen::Vector2d> track = kStem;
  for (int i = 5; i >= 0; --i) track.push_back(kStem[i]);
  const Pose2 pose{{0.0, 0.0}, 90 * kDeg};
  EXPECT_FALSE(leads_somewhere_new(Visited{track, {}}, pose.position_m, pose.heading_rad, kFar, o));
  const std::vector<EmptyArea> areas = {area_at(0.0), area_at(30.0), area_at(-30.0)};
  EXPECT_FALSE(closest_new_area(areas, Visited{track, {}}, pose, far, o).has_value());
}

// Turned back at the stem's end (heading down it): the papers' rule takes the area straight ahead,
// back down the stem; among the areas leading somewhere new, the one closest to the heading is
// the branch to the left (+x), not the one farther round.
TEST(Unvisited, TheClosestNewAreaWins) {
  const UnvisitedOptions o;
  const Pose2 pose{{0.0, 7.5}, -90 * kDeg};
  const std::vector<EmptyArea> areas = {area_at(0.0), area_at(120.0), area_at(90.0)};
  const auto best = closest_new_area(areas, Visited{kStem, {}}, pose, far, o);
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(*best, 2);
  const std::vector<EmptyArea> back_only = {area_at(0.0), area_at(20.0)};
  EXPECT_FALSE(closest_new_area(back_only, Visited{kStem, {}}, pose, far, o).has_value());
}

TEST(Unvisited, OptionsAreChecked) {
  UnvisitedOptions o;
  o.look_m = 0.0;
  EXPECT_THROW(o.check(), InputError);
  o = UnvisitedOptions{};
  o.seen_radius_m = o.look_m;  // the look would never leave what was seen from its start
  EXPECT_THROW(o.check(), InputError);
  o.seen_radius_m = 0.0;
  EXPECT_THROW(o.check(), InputError);
  o = UnvisitedOptions{};
  o.turned_back_radius_m = -0.1;
  EXPECT_THROW(o.check(), InputError);
  o = UnvisitedOptions{};
  o.turned_back_deg = 190.0;
  EXPECT_THROW(o.check(), InputError);
  EXPECT_NO_THROW(UnvisitedOptions{}.check());
}

}  // namespace
}  // namespace omninav

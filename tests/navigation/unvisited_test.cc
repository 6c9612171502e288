#include "navigation/unvisited.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace omninav {
namespace {

const double kDeg = M_PI / 180.0;

EmptyArea area_at(double centre_deg, double half_width_deg = 10.0) {
  return {(centre_deg - half_width_deg) * kDeg, (centre_deg + half_width_deg) * kDeg,
          centre_deg * kDeg};
}

// A stem driven up +y from the origin to (0, 7.5).
const std::vector<Eigen::Vector2d> kStem = {{0.0, 0.0}, {0.0, 1.25}, {0.0, 2.5}, {0.0, 3.75},
                                            {0.0, 5.0}, {0.0, 6.25}, {0.0, 7.5}};

TEST(Unvisited, TheRecentTrackIsItsLastMetres) {
  const auto recent = recent_track(kStem, 3.0);
  ASSERT_EQ(recent.size(), 4u);
  EXPECT_NEAR(recent.front().y(), 4.5, 1e-12);  // cut 3 m back from the end
  EXPECT_NEAR(recent.back().y(), 7.5, 1e-12);
  EXPECT_EQ(recent_track(kStem, 100.0).size(), kStem.size());
  EXPECT_TRUE(recent_track({}, 3.0).empty());
}

TEST(Unvisited, OnlyDirectionsNearStraightBackLeadBack) {
  const UnvisitedOptions o;
  const Eigen::Vector2d at(0.0, 7.5);
  EXPECT_TRUE(leads_back(kStem, at, -90 * kDeg, o));   // straight back down the stem
  EXPECT_TRUE(leads_back(kStem, at, -110 * kDeg, o));  // 20 deg off: the look lands 0.86 m off
  EXPECT_FALSE(leads_back(kStem, at, -50 * kDeg, o));  // 40 deg off: 1.6 m off the stem
  EXPECT_FALSE(leads_back(kStem, at, 0.0, o));         // an L's branch to the right
  EXPECT_FALSE(leads_back(kStem, at, 90 * kDeg, o));   // on up the stem
  EXPECT_FALSE(leads_back({}, at, -90 * kDeg, o));
}

// Driven up the stem, down it again and turned round at its bottom (a dead end): up the stem a
// second time is back the way just come, but no area there is new, so the seeds' rule stands.
TEST(Unvisited, BackWhereEverythingWasSeenFindsNothingNew) {
  const UnvisitedOptions o;
  std::vector<Eigen::Vector2d> track = kStem;
  for (int i = 5; i >= 0; --i) track.push_back(kStem[i]);
  const Pose2 pose{{0.0, 0.0}, 90 * kDeg};
  EXPECT_TRUE(leads_back(track, pose.position_m, pose.heading_rad, o));
  const std::vector<EmptyArea> areas = {area_at(0.0), area_at(30.0), area_at(-30.0)};
  EXPECT_FALSE(closest_new_area(areas, track, pose, o).has_value());
}

TEST(Unvisited, SomewhereNewIsFarFromTheWholeTrack) {
  const UnvisitedOptions o;
  const Eigen::Vector2d at(0.0, 7.5);
  EXPECT_TRUE(leads_somewhere_new(kStem, at, 0.0, o));        // the branch: 3.5 m off
  EXPECT_TRUE(leads_somewhere_new(kStem, at, 90 * kDeg, o));  // on past the stem's end
  // Down the stem's other half, 45 deg off straight back: 2.5 m off, so new at 2 m ...
  EXPECT_TRUE(leads_somewhere_new(kStem, at, -45 * kDeg, o));
  // ... but 30 deg off it lands 1.75 m off the stem, where the robot saw from it.
  EXPECT_FALSE(leads_somewhere_new(kStem, at, -60 * kDeg, o));
  EXPECT_TRUE(leads_somewhere_new({}, at, 0.0, o));
}

// Turned back at the stem's end (heading down it): the seeds' rule takes the area straight ahead,
// back down the stem; among the areas leading somewhere new, the one closest to the heading is
// the branch to the left (+x), not the one farther round.
TEST(Unvisited, TheClosestNewAreaWins) {
  const UnvisitedOptions o;
  const Pose2 pose{{0.0, 7.5}, -90 * kDeg};
  const std::vector<EmptyArea> areas = {area_at(0.0), area_at(120.0), area_at(90.0)};
  const auto best = closest_new_area(areas, kStem, pose, o);
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(*best, 2);
  const std::vector<EmptyArea> back_only = {area_at(0.0), area_at(20.0)};
  EXPECT_FALSE(closest_new_area(back_only, kStem, pose, o).has_value());
}

TEST(Unvisited, OptionsAreChecked) {
  UnvisitedOptions o;
  o.back_look_m = 0.0;
  EXPECT_THROW(o.check(), InputError);
  o = UnvisitedOptions{};
  o.seen_radius_m = o.new_look_m;  // the look would never leave what was seen from its start
  EXPECT_THROW(o.check(), InputError);
  EXPECT_NO_THROW(UnvisitedOptions{}.check());
}

}  // namespace
}  // namespace omninav

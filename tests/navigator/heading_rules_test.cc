// Each built-in heading rule on its own, on stops built by hand (navigator/rules/), and the rule
// list's contract (navigator/heading_rule.h).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "common/error.h"
#include "common/units.h"
#include "navigator/heading_rule.h"
#include "navigator/navigator.h"
#include "navigator/rules/rules.h"

namespace omninav {
namespace {

// A floor boundary seen in every 1-deg bin at `distance(azimuth)`.
FloorBoundary floor_all_round(const std::function<double(double)>& distance) {
  FloorBoundary fb;
  fb.bin_rad = kRadPerDeg;
  fb.distance_m.resize(360);
  for (int i = 0; i < 360; ++i) fb.distance_m[i] = distance(fb.bin_centre_rad(i));
  return fb;
}

// A stop and what the rules see of it, the points seen empty.
struct Scene {
  StopRecord stop;
  std::vector<StopRecord> earlier;
  FloorBoundary floor;
  std::vector<Eigen::Vector2d> points, edges;
  bool trusted = false;

  StopView view() const { return {stop, earlier, floor, points, edges, trusted}; }
};

// A decision with one empty area [start, end] (degrees, robot frame) and its centre's turn.
HeadingDecision one_area(double start_deg, double end_deg) {
  HeadingDecision d;
  d.status = DecisionStatus::kOk;
  EmptyArea a{start_deg * kRadPerDeg, end_deg * kRadPerDeg,
              0.5 * (start_deg + end_deg) * kRadPerDeg};
  d.empty_areas = {a};
  d.heading_change_rad = a.centre_rad;
  return d;
}

std::unique_ptr<HeadingRule> make(const std::string& name) {
  const NavigatorOptions options;
  HeadingRules rules = builtin_heading_rules().make({name}, options, RobotGeometry{});
  return std::move(rules.front());
}

TEST(HeadingRules, EveryBuiltInRuleIsRegisteredUnderItsName) {
  const HeadingRuleRegistry registry = builtin_heading_rules();
  const NavigatorOptions defaults;
  for (const std::string& name : defaults.heading_rules) {
    ASSERT_TRUE(registry.contains(name)) << name;
    EXPECT_EQ(make(name)->name(), name);
  }
  EXPECT_EQ(registry.names().size(), defaults.heading_rules.size());
}

TEST(HeadingRules, UnknownOrRepeatedRuleIsAnInputErrorNamingTheOption) {
  const HeadingRuleRegistry registry = builtin_heading_rules();
  const NavigatorOptions options;
  try {
    registry.make({"planes", "prefer_the_sky"}, options, RobotGeometry{});
    FAIL() << "an unknown rule was made";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("heading_rules"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("prefer_the_sky"), std::string::npos) << e.what();
  }
  EXPECT_THROW(registry.make({"planes", "planes"}, options, RobotGeometry{}), InputError);
  HeadingRuleRegistry copy = registry;
  EXPECT_THROW(copy.add("planes", make_planes_rule), std::logic_error);
}

TEST(HeadingRules, NoRuleChoosingIsTheFixedTurn) {
  const Scene s;
  const TurnChoice c = run_heading_rules({}, s.view(), 0.5);
  EXPECT_EQ(c.rule, kFixedTurnRule);
  EXPECT_DOUBLE_EQ(c.turn_rad, 0.5);
  EXPECT_TRUE(c.looks_again);
}

TEST(HeadingRules, PlanesAndFloorBoundaryTakeTheDecisionByItsSource) {
  Scene s;
  s.stop.decision = one_area(20.0, 60.0);
  s.stop.decision_status = DecisionStatus::kOk;
  auto planes = make("planes");
  auto floor = make("floor_boundary");
  const auto by_planes = planes->propose(s.view(), std::nullopt);
  ASSERT_TRUE(by_planes);
  EXPECT_NEAR(by_planes->turn_rad, 40.0 * kRadPerDeg, 1e-12);
  EXPECT_TRUE(by_planes->from_decision);
  EXPECT_FALSE(floor->propose(s.view(), std::nullopt));
  // Neither replaces an earlier choice.
  EXPECT_FALSE(planes->propose(s.view(), TurnChoice{}));

  s.stop.decision_on_floor_boundary = true;
  EXPECT_FALSE(planes->propose(s.view(), std::nullopt));
  ASSERT_TRUE(floor->propose(s.view(), std::nullopt));
  s.stop.decision_status = DecisionStatus::kNoEmptyArea;
  EXPECT_FALSE(floor->propose(s.view(), std::nullopt));
}

TEST(HeadingRules, GoalTakesTheAreaFacingTheGoalOnlyWithAGoal) {
  Scene s;
  s.stop.decision_status = DecisionStatus::kOk;
  s.stop.decision = one_area(-10.0, 10.0);
  s.stop.decision.empty_areas.push_back(
      {80.0 * kRadPerDeg, 120.0 * kRadPerDeg, 100.0 * kRadPerDeg});
  auto goal = make("goal");
  EXPECT_FALSE(goal->propose(s.view(), std::nullopt));  // exploring
  s.stop.goal_bearing_rad = 100.0 * kRadPerDeg;
  const auto c = goal->propose(s.view(), std::nullopt);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->turn_rad, 100.0 * kRadPerDeg, 1e-9);
  EXPECT_FALSE(c->from_decision);
}

TEST(HeadingRules, EarlyStopTurnsToTheNearestHeadingFreeOfWhatStoppedTheLeg) {
  Scene s;
  // Something 0.5 m ahead over +-20 deg, the floor free to 3 m elsewhere.
  s.floor = floor_all_round([](double az) { return std::abs(az) < 20 * kRadPerDeg ? 0.5 : 3.0; });
  auto rule = make("early_stop");
  EXPECT_FALSE(rule->propose(s.view(), std::nullopt));  // the leg did not stop early
  s.stop.early_stop = true;
  const auto c = rule->propose(s.view(), std::nullopt);
  ASSERT_TRUE(c);
  EXPECT_GE(std::abs(c->turn_rad), 30 * kRadPerDeg - 1e-9);
  EXPECT_LE(std::abs(c->turn_rad), 90 * kRadPerDeg + 1e-9);
}

TEST(HeadingRules, FreePathSettlesATurnThatHeadsOnAndReplacesOneThatTurnsBack) {
  Scene s;
  s.floor = floor_all_round([](double) { return 1.8; });  // the 1.5 m path straight on is free
  auto rule = make("free_path");
  TurnChoice on;
  on.turn_rad = 30 * kRadPerDeg;
  on.rule = "planes";
  const auto kept = rule->propose(s.view(), on);
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->rule, "planes");
  EXPECT_TRUE(kept->settled);

  TurnChoice back = on;
  back.turn_rad = 170 * kRadPerDeg;
  const auto replaced = rule->propose(s.view(), back);
  ASSERT_TRUE(replaced);
  EXPECT_EQ(replaced->rule, "free_path");
  EXPECT_NEAR(replaced->turn_rad, 0.0, 1e-12);
  EXPECT_TRUE(replaced->settled);

  // Walls 0.6 m away all round: no straight path; the choice is left to the rules after it.
  s.floor = floor_all_round([](double) { return 0.6; });
  EXPECT_FALSE(rule->propose(s.view(), back));
}

// The plan rule: the plan's first stretch when the last image shows it free (settled, the next leg
// the stretch when shorter than a leg); nothing when it is blocked (the rules after it head
// along the plan), without a plan, or when a rule before it chose.
TEST(HeadingRules, PlanTakesItsStretchWhenSeenFree) {
  Scene s;
  s.floor = floor_all_round([](double az) { return std::abs(az) < 0.3 ? 0.8 : 3.0; });
  EXPECT_FALSE(make("plan")->propose(s.view(), std::nullopt));  // no plan
  s.stop.plan_bearing_rad = 60 * kRadPerDeg;
  s.stop.plan_stretch_m = 0.9;
  const auto c = make("plan")->propose(s.view(), std::nullopt);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->rule, "plan");
  EXPECT_NEAR(c->turn_rad, 60 * kRadPerDeg, 1e-12);
  ASSERT_TRUE(c->next_leg_m);
  EXPECT_NEAR(*c->next_leg_m, 0.9, 1e-12);
  EXPECT_TRUE(c->settled);
  s.stop.plan_stretch_m = 5.0;  // a whole leg: no shorter next leg
  const auto whole = make("plan")->propose(s.view(), std::nullopt);
  ASSERT_TRUE(whole);
  EXPECT_FALSE(whole->next_leg_m);
  s.stop.plan_bearing_rad = 0.0;  // straight at the obstacle 0.8 m ahead
  EXPECT_FALSE(make("plan")->propose(s.view(), std::nullopt));
  s.stop.plan_bearing_rad = 60 * kRadPerDeg;
  s.stop.plan_stretch_m = 0.1;  // shorter than a leg can be
  EXPECT_FALSE(make("plan")->propose(s.view(), std::nullopt));
  s.stop.plan_stretch_m = 0.9;
  TurnChoice before;
  before.rule = "goal";
  EXPECT_FALSE(make("plan")->propose(s.view(), before));
}

TEST(HeadingRules, LocalPathStepsAsideWhereNoStraightPathLeadsOn) {
  Scene s;
  // A bar across the right part of the way 0.6 m ahead, open floor to its left.
  s.floor = floor_all_round([](double az) {
    const double x = std::cos(az), y = std::sin(az);
    if (x > 0.0 && y < 0.1 * x / 0.6) return std::min(3.0, 0.6 / x);
    return 3.0;
  });
  TurnChoice fixed;
  fixed.turn_rad = M_PI_4;
  fixed.rule = std::string(kFixedTurnRule);
  fixed.looks_again = true;
  const auto c = make("local_path")->propose(s.view(), fixed);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->rule, "local_path");
  ASSERT_TRUE(c->next_leg_m);
  EXPECT_GE(*c->next_leg_m, LocalPathOptions{}.min_leg_m);
  EXPECT_GT(c->turn_rad, 0.0);  // to the open side
  EXPECT_TRUE(c->settled);
}

TEST(HeadingRules, UnvisitedLeavesTheWayBackForSomewhereNew) {
  Scene s;
  // Driven 4 m along +x; the decision's area turns back (180 deg), another leads left.
  for (int k = 0; k < 3; ++k) {
    StopRecord e;
    e.start_estimate.position_m = Eigen::Vector2d(k * 1.25, 0.0);
    e.end_estimate.position_m = Eigen::Vector2d((k + 1) * 1.25, 0.0);
    s.earlier.push_back(e);
  }
  s.stop.start_estimate.position_m = Eigen::Vector2d(3.75, 0.0);
  s.stop.end_estimate.position_m = Eigen::Vector2d(5.0, 0.0);
  s.stop.decision_status = DecisionStatus::kOk;
  s.stop.decision = one_area(160.0, 200.0);
  s.stop.decision.empty_areas.push_back({70.0 * kRadPerDeg, 110.0 * kRadPerDeg, 90.0 * kRadPerDeg});
  TurnChoice back;
  back.turn_rad = M_PI;
  back.rule = "planes";
  back.from_decision = true;
  auto rule = make("unvisited");
  const auto c = rule->propose(s.view(), back);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->turn_rad, 90.0 * kRadPerDeg, 1e-9);
  EXPECT_TRUE(c->settled);
  // Not a decision's own area, or with a goal: left alone.
  back.from_decision = false;
  EXPECT_FALSE(rule->propose(s.view(), back));
  back.from_decision = true;
  s.stop.goal_bearing_rad = 0.0;
  EXPECT_FALSE(rule->propose(s.view(), back));
}

TEST(HeadingRules, ASettledChoiceEndsTheList) {
  const NavigatorOptions options;
  const HeadingRules rules = builtin_heading_rules().make({"fixed_turn", "free_path", "local_path"},
                                                          options, RobotGeometry{});
  Scene s;
  s.floor = floor_all_round([](double) { return 1.8; });
  // The fixed turn looks again: the free path replaces it (straight on) and settles.
  const TurnChoice c = run_heading_rules(rules, s.view(), 1.0);
  EXPECT_EQ(c.rule, "free_path");
  EXPECT_NEAR(c.turn_rad, 0.0, 1e-12);
}

}  // namespace
}  // namespace omninav

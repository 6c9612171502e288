#include "navigator/method.h"

#include <gtest/gtest.h>

namespace omninav {
namespace {

// The default options, named (a NavigatorOptions{} temporary trips GCC 12's
// -Wmaybe-uninitialized).
const NavigatorOptions& default_options() {
  static const NavigatorOptions options;
  return options;
}

TEST(Method, NamesRoundTripAndOthersAreRefused) {
  for (Method m : {Method::kFull, Method::kSeeds}) EXPECT_EQ(parse_method(to_string(m)), m);
  EXPECT_EQ(to_string(Method::kSeeds), "seeds");
  EXPECT_FALSE(parse_method("Seeds"));
  EXPECT_FALSE(parse_method(""));
}

// Every extension to the papers (docs/design/papers.md) is on by default and off with
// the papers' method, whose motion is the papers' 8-point path.
TEST(Method, SeedsTurnsEachExtensionOff) {
  const NavigatorOptions defaults;
  ASSERT_TRUE(defaults.check_path_before_leg);
  ASSERT_TRUE(defaults.early_stop);
  ASSERT_TRUE(defaults.path_check_sees_points);
  ASSERT_TRUE(defaults.decide_without_motion);
  ASSERT_TRUE(defaults.pipeline.unmeasured_floor_edges);
  ASSERT_TRUE(defaults.pipeline.floor_boundary_in_decision);
  ASSERT_TRUE(defaults.pipeline.edge_points_in_decision);
  ASSERT_TRUE(defaults.pipeline.refute_floor_triangles);
  ASSERT_TRUE(defaults.pipeline.floor_check.enabled);
  ASSERT_TRUE(defaults.pipeline.swept_body.enabled);
  ASSERT_TRUE(defaults.keep_way_on);
  ASSERT_TRUE(defaults.look_steps_aside);
  ASSERT_NE(defaults.pipeline.motion.solver, RelativePoseSolver::kEightPoint);

  NavigatorOptions o;
  o.decide_with_map = true;  // the papers decide on the current leg alone, whatever it was
  apply_method(Method::kSeeds, &o);
  EXPECT_FALSE(o.check_path_before_leg);
  EXPECT_FALSE(o.early_stop);
  EXPECT_FALSE(o.path_check_sees_points);
  EXPECT_FALSE(o.decide_without_motion);
  EXPECT_FALSE(o.decide_with_map);
  EXPECT_FALSE(o.pipeline.unmeasured_floor_edges);
  EXPECT_FALSE(o.pipeline.floor_boundary_in_decision);
  EXPECT_FALSE(o.pipeline.edge_points_in_decision);
  EXPECT_FALSE(o.pipeline.refute_floor_triangles);
  EXPECT_FALSE(o.pipeline.floor_check.enabled);
  EXPECT_FALSE(o.pipeline.swept_body.enabled);
  EXPECT_FALSE(o.keep_way_on);
  EXPECT_FALSE(o.look_steps_aside);
  // The papers' heading rules alone: the goal's among the decision's areas, the decision's own
  // area, the fixed turn.
  EXPECT_EQ(o.heading_rules, (std::vector<std::string>{"goal", "planes", "fixed_turn"}));
  EXPECT_EQ(o.pipeline.motion.solver, RelativePoseSolver::kEightPoint);
  EXPECT_FALSE(o.pipeline.motion.floor_prior);
  // What the papers have stays: the decision, the leg, the goal.
  EXPECT_EQ(o.pipeline.decision.strategy, defaults.pipeline.decision.strategy);
  EXPECT_EQ(o.pipeline.decision.range_m, defaults.pipeline.decision.range_m);
  EXPECT_EQ(o.leg_length_m, defaults.leg_length_m);
  EXPECT_EQ(o.images_per_leg, defaults.images_per_leg);
  EXPECT_EQ(o.turn_step_deg, defaults.turn_step_deg);
  o.check();
}

// Full is the options as they are: the defaults stay the defaults, and a caller's own choices
// (here every extension flag flipped) are not reset.
TEST(Method, FullLeavesTheOptionsUntouched) {
  const auto expect_same = [](const NavigatorOptions& a, const NavigatorOptions& b) {
    EXPECT_EQ(a.check_path_before_leg, b.check_path_before_leg);
    EXPECT_EQ(a.early_stop, b.early_stop);
    EXPECT_EQ(a.path_check_sees_points, b.path_check_sees_points);
    EXPECT_EQ(a.heading_rules, b.heading_rules);
    EXPECT_EQ(a.decide_without_motion, b.decide_without_motion);
    EXPECT_EQ(a.decide_with_map, b.decide_with_map);
    EXPECT_EQ(a.pipeline.unmeasured_floor_edges, b.pipeline.unmeasured_floor_edges);
    EXPECT_EQ(a.pipeline.floor_boundary_in_decision, b.pipeline.floor_boundary_in_decision);
    EXPECT_EQ(a.pipeline.edge_points_in_decision, b.pipeline.edge_points_in_decision);
    EXPECT_EQ(a.pipeline.refute_floor_triangles, b.pipeline.refute_floor_triangles);
    EXPECT_EQ(a.pipeline.floor_check.enabled, b.pipeline.floor_check.enabled);
    EXPECT_EQ(a.pipeline.swept_body.enabled, b.pipeline.swept_body.enabled);
    EXPECT_EQ(a.keep_way_on, b.keep_way_on);
    EXPECT_EQ(a.look_steps_aside, b.look_steps_aside);
    EXPECT_EQ(a.pipeline.motion.solver, b.pipeline.motion.solver);
    EXPECT_EQ(a.pipeline.motion.floor_prior, b.pipeline.motion.floor_prior);
    EXPECT_EQ(a.pipeline.decision.strategy, b.pipeline.decision.strategy);
    EXPECT_EQ(a.pipeline.decision.range_m, b.pipeline.decision.range_m);
  };
  NavigatorOptions o;
  apply_method(Method::kFull, &o);
  expect_same(o, default_options());

  NavigatorOptions flipped;
  flipped.check_path_before_leg = false;
  flipped.early_stop = false;
  flipped.path_check_sees_points = false;
  flipped.heading_rules = {"planes", "free_path"};
  flipped.decide_without_motion = false;
  flipped.decide_with_map = true;
  flipped.pipeline.unmeasured_floor_edges = false;
  flipped.pipeline.floor_boundary_in_decision = false;
  flipped.pipeline.edge_points_in_decision = false;
  flipped.pipeline.refute_floor_triangles = false;
  flipped.pipeline.floor_check.enabled = false;
  flipped.pipeline.swept_body.enabled = false;
  flipped.keep_way_on = false;
  flipped.look_steps_aside = false;
  set_motion_solver(RelativePoseSolver::kPlanar, &flipped.pipeline.motion);
  NavigatorOptions p = flipped;
  apply_method(Method::kFull, &p);
  expect_same(p, flipped);
}

}  // namespace
}  // namespace omninav

// The heading decision on rendered legs: the whole per-stop pipeline on images.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "common/units.h"
#include "pipeline/process_leg.h"
#include "pipeline/swept_body.h"
#include "sim/ground_truth.h"
#include "sim/robot.h"
#include "support/rendered_leg.h"

namespace omninav {
namespace {

// The pipeline on a rendered leg, with its odometry distance unless `with_odometry` is false.
LegResult process(const testing::RenderedLeg& leg, bool with_odometry = true) {
  Leg input;
  input.images = leg.images;
  if (with_odometry) input.odometry_m = leg.odometry_m;
  return process_leg(input, leg.calib, RobotGeometry{}, PipelineOptions{});
}

LegResult run(const testing::LegSpec& spec) {
  const LegResult r = process(testing::render_leg(spec));
  std::cout << spec.world << " from (" << spec.start.position_m.transpose() << ") heading "
            << spec.start.heading_rad * kDegPerRad << ": motion " << to_string(r.motion.status)
            << ", decision " << to_string(r.decision.status) << " "
            << r.decision.heading_change_rad * kDegPerRad << " deg, " << r.decision.points_in_range
            << " points in range, " << r.planes_ms << "+" << r.decision_ms << " ms\n";
  return r;
}

TEST(DecisionScenarios, NearAWallAndAngledTowardItTurnsAway) {
  // 0.45 m right of the centre line, heading 25 deg toward the right wall (clockwise of +y).
  const LegResult r = run(testing::corridor_leg(0.35, 6.0, 65.0, 0.0));
  ASSERT_EQ(r.decision.status, DecisionStatus::kOk);
  EXPECT_GT(r.decision.heading_change_rad * kDegPerRad, 10.0);  // counter-clockwise: away from it
}

TEST(DecisionScenarios, FacingTheCornersEndWallTurnsIntoTheOpenBranch) {
  testing::LegSpec spec = testing::corridor_leg(0.0, 3.6, 90.0, 0.0);
  spec.world = "corner";
  const LegResult r = run(spec);
  ASSERT_EQ(r.decision.status, DecisionStatus::kOk);
  // The open branch is to the right (world +x), i.e. clockwise: a negative change, and not back
  // down the corridor.
  EXPECT_LT(r.decision.heading_change_rad * kDegPerRad, -10.0);
  EXPECT_GT(r.decision.heading_change_rad * kDegPerRad, -120.0);
}

// Free floor along a heading from a pose: the distance the robot's disk could drive, the least of
// three rays (centre and both sides) at floor level, from the simulator's surfaces.
double free_run_m(const sim::World& world, const Pose2& pose, double heading_change_rad) {
  const double yaw = pose.heading_rad + heading_change_rad;
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw)), side(-dir.y(), dir.x());
  double run = 1e9;
  for (double offset : {-world.robot_radius_m, 0.0, world.robot_radius_m}) {
    const Eigen::Vector2d o = pose.position_m + offset * side;
    const auto d = sim::ray_depth(world, Eigen::Vector3d(o.x(), o.y(), 0.1),
                                  Eigen::Vector3d(dir.x(), dir.y(), 0.0));
    run = std::min(run, d ? *d : 1e9);
  }
  return run;
}

TEST(DecisionScenarios, BesideAClosedDoorDoesNotTurnIntoIt) {
  // The corner's first leg toward the turn, ending 0.65 m from a closed door in the right wall
  // (y 3.54-4.56) whose foot barely contrasts with the floor (grey 68 against 73), so the wall's
  // planes may have a door-sized gap there. No empty area may point at the door or a wall.
  testing::LegSpec spec = testing::corridor_leg(0.0, 2.75, 78.0, 0.0);
  spec.world = "corner";
  const testing::RenderedLeg leg = testing::render_leg(spec);
  // The least free run over the centres of all empty areas the decision found.
  const auto worst_area = [&](const HeadingDecision& d) {
    double worst = 1e9;
    for (const EmptyArea& a : d.empty_areas)
      worst = std::min(worst, free_run_m(leg.world, leg.poses.back(), a.centre_rad));
    return worst;
  };
  const LegResult r = process(leg);
  ASSERT_EQ(r.decision.status, DecisionStatus::kOk);
  EXPECT_GT(free_run_m(leg.world, leg.poses.back(), r.decision.heading_change_rad), 1.5);
  EXPECT_GT(worst_area(r.decision), 1.5) << "an empty area points at a wall or the door";
}

TEST(DecisionScenarios, BeforeATJunctionsMouthTheWayAheadStaysOpen) {
  // Issue 13: the stem (2.67 m wide) of a T-junction, the leg ending 1.85 m before the mouth of
  // the crossing corridor (1.70 m wide). The light steps on the floor across the mouth; its edge,
  // straight ahead, lies on the floor and made flat triangles there that closed the way ahead
  // (the decision turned 180 deg). What is seen past them shows that nothing stands on them.
  testing::LegSpec spec = testing::corridor_leg(-0.03, 5.0, 90.0, 0.0);
  spec.world = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/t_junction.yaml";
  spec.seed = 3;
  const testing::RenderedLeg leg = testing::render_leg(spec);
  const LegResult r = process(leg);
  ASSERT_EQ(r.motion.status, MotionStatus::kOk);
  ASSERT_EQ(r.decision.status, DecisionStatus::kOk);
  EXPECT_GT(r.floor_triangles, 0);  // the floor's edge across the mouth was seen, and seen past
  EXPECT_LT(std::abs(r.decision.heading_change_rad * kDegPerRad), 15.0);
  EXPECT_GT(free_run_m(leg.world, leg.poses.back(), r.decision.heading_change_rad), 1.5);
  // The real walls stay closed: both side walls' sectors hold points, and no empty area points
  // at a wall.
  const PipelineOptions options;
  for (const Sector& s : r.decision.sectors) {
    const double centre_deg = s.start_rad * kDegPerRad + 2.5;
    if (std::abs(std::abs(centre_deg) - 90.0) < 30.0) {
      EXPECT_GT(s.count, 10 * options.decision.empty_sector_max_points)
          << "side wall sector at " << centre_deg << " deg";
    }
  }
  for (const EmptyArea& a : r.decision.empty_areas) {
    EXPECT_GT(free_run_m(leg.world, leg.poses.back(), a.centre_rad), 1.5)
        << "an empty area at " << a.centre_rad * kDegPerRad << " deg points at a wall";
  }
}

// How far the robot's disk can drive along a heading from a pose before it touches anything
// (walls, table tops, legs: sim::disk_collides), in 1 cm steps up to `max_m`.
double swept_run_m(const sim::World& world, const Pose2& pose, double heading_change_rad,
                   double max_m = 3.0) {
  const double yaw = pose.heading_rad + heading_change_rad;
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  for (double s = 0.0; s <= max_m; s += 0.01) {
    if (sim::disk_collides(world, pose.position_m + s * dir, world.robot_radius_m)) return s;
  }
  return max_m;
}

TEST(DecisionScenarios, ATableAheadIsNotDrivenUnder) {
  // Issue 13: a table (top 0.74 m high, 0.8 x 0.6 m, legs 2.5 cm) 1.05 m ahead of the leg's end,
  // off the centre line of a 1.8 m corridor. Its legs leave room between them for the robot; the
  // top's front edge lies across the way near the direction of travel, where the depths are too
  // uncertain for the planes. Measured edge points up there still join the decision.
  testing::LegSpec spec = testing::corridor_leg(0.0, 5.0, 90.0, 0.0);
  spec.world = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/table_ahead.yaml";
  const testing::RenderedLeg leg = testing::render_leg(spec);
  const LegResult r = process(leg);
  ASSERT_EQ(r.motion.status, MotionStatus::kOk);
  ASSERT_EQ(r.decision.status, DecisionStatus::kOk);
  EXPECT_GT(r.obstacle_edge_points, 0);
  const Pose2& end = leg.poses.back();
  ASSERT_LT(swept_run_m(leg.world, end, 0.0), 1.0);  // the case: straight ahead hits the table
  EXPECT_GE(swept_run_m(leg.world, end, r.decision.heading_change_rad), 1.5)
      << "heading change " << r.decision.heading_change_rad * kDegPerRad << " deg";
}

// Issue 13: a person walks across the far end of a corridor, 8.8 m ahead, near the direction of
// travel. Its sideways motion over the leg's first images is what the parallax of a point at the
// leg's end looks like: edges follow it through 4 to 6 images with a depth sigma of 2 cm and
// place it where the robot's body then was. The swept body removes them: nothing that stands
// still was there, or the robot would have bumped into it. (The leg of gen_0010_S, seed 0,
// stop 3, in the closed loop: every heading but the way back looked blocked after it.)
TEST(DecisionScenarios, APersonCrossingTheFarEndLeavesNoPointWhereTheRobotDrove) {
  testing::LegSpec spec = testing::corridor_leg(-0.018, 3.753, 98.17, 0.0);
  spec.world = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/person_far_end.yaml";
  spec.start_time_s = 12.49;  // the loop's time at that leg: the person near the corridor's axis
  const testing::RenderedLeg leg = testing::render_leg(spec);
  Leg input;
  input.images = leg.images;
  input.odometry_m = leg.odometry_m;
  PipelineOptions kept;
  kept.swept_body.enabled = false;
  const LegResult before = process_leg(input, leg.calib, RobotGeometry{}, kept);
  const LegResult after = process_leg(input, leg.calib, RobotGeometry{}, PipelineOptions{});
  ASSERT_EQ(after.motion.status, MotionStatus::kOk);
  ASSERT_TRUE(after.motion.metric);
  // The body the robot truly swept (the rendered poses), less the estimate's few millimetres.
  const Rigid3d robot_from_cam = leg.calib.mount.robot_from_cam();
  SweptBodyOptions truth_margin;
  truth_margin.margin_m = SweptBodyOptions{}.margin_m + 0.01;
  const SweptBody body =
      swept_body(leg.cam0_from_camk, robot_from_cam, RobotGeometry{}.radius_m, truth_margin);
  const PipelineOptions defaults;
  const auto inside = [&](const LegResult& r) {
    return std::count_if(r.edges.points.begin(), r.edges.points.end(), [&](const EdgePoint& e) {
      return body.contains(robot_from_cam * e.position, defaults.obstacle_edge_min_height_m,
                           defaults.max_obstacle_height_m);
    });
  };
  const auto was_inside = inside(before);
  std::cout << was_inside << " edge points inside the swept body, " << after.swept_points
            << " removed\n";
  ASSERT_GE(was_inside, 8);  // the case: the person's false points
  EXPECT_EQ(before.swept_points, 0);
  EXPECT_GE(after.swept_points, was_inside - 2);  // the estimated body is not the true one
  EXPECT_EQ(inside(after), 0);
  EXPECT_EQ(static_cast<int>(after.edges.points.size()) + after.swept_points,
            after.edges.triangulated);
}

TEST(DecisionScenarios, CorridorCentreHeadingStraight) {
  const LegResult r = run(testing::corridor_leg(0.0, 7.0, 90.0, 0.3));
  ASSERT_EQ(r.decision.status, DecisionStatus::kOk);
  EXPECT_LT(std::abs(r.decision.heading_change_rad * kDegPerRad), 15.0);
}

TEST(DecisionScenarios, WithoutOdometryAChainedLegStillDecides) {
  // Unit scale (no distance) on a leg whose poses are chained (too few features from frame 0).
  testing::LegSpec spec = testing::corridor_leg(0.0, 1.5, 90.0, 0.3);
  spec.world = "corner";
  const LegResult r = process(testing::render_leg(spec), /*with_odometry=*/false);
  ASSERT_EQ(r.motion.status, MotionStatus::kOk);
  EXPECT_FALSE(r.motion.metric);
  EXPECT_EQ(r.motion.anchor_frame, -1);
  EXPECT_GT(r.edges.triangulated, 100);
  EXPECT_EQ(r.decision.status, DecisionStatus::kOk);
}

// Median depth of a leg's edge points (metres once process_leg has scaled the leg).
double median_depth(const EdgeResult& edges) {
  std::vector<double> d;
  for (const EdgePoint& p : edges.points) d.push_back(p.depth);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

TEST(DecisionScenarios, WithoutOdometryTheAssumedLegLengthGivesMetres) {
  // Metres once: without odometry the leg is scaled to assumed_leg_length_m right
  // after the motion, so with the true length assumed every later stage sees what the metric
  // run sees.
  const testing::RenderedLeg leg = testing::render_leg(testing::corridor_leg(0.0, 7.0, 90.0, 0.3));
  const LegResult metric = process(leg);
  Leg input;
  input.images = leg.images;
  PipelineOptions options;
  options.assumed_leg_length_m = leg.distance_m;
  const LegResult assumed = process_leg(input, leg.calib, RobotGeometry{}, options);
  ASSERT_EQ(metric.motion.status, MotionStatus::kOk);
  ASSERT_EQ(assumed.motion.status, MotionStatus::kOk);
  EXPECT_TRUE(metric.motion.metric);
  EXPECT_FALSE(assumed.motion.metric);  // still reported as not measured
  const auto& last = assumed.motion.frames.back().cam0_from_camk;
  ASSERT_TRUE(last.has_value());
  EXPECT_NEAR(last->translation.norm(), leg.distance_m, 0.05 * leg.distance_m);
  const double d_metric = median_depth(metric.edges), d_assumed = median_depth(assumed.edges);
  std::cout << "median edge depth: metric " << d_metric << " m, assumed length " << d_assumed
            << " m; triangulated " << metric.edges.triangulated << " / "
            << assumed.edges.triangulated << "; decision " << to_string(assumed.decision.status)
            << " " << assumed.decision.heading_change_rad * kDegPerRad << " deg\n";
  EXPECT_NEAR(d_assumed, d_metric, 0.05 * d_metric);
  EXPECT_NEAR(assumed.edges.triangulated, metric.edges.triangulated,
              0.1 * metric.edges.triangulated);
  ASSERT_EQ(assumed.decision.status, DecisionStatus::kOk);
  EXPECT_LT(std::abs(assumed.decision.heading_change_rad * kDegPerRad), 15.0);
}

TEST(DecisionScenarios, FacingAWallWithNoOpeningHasNoEmptyArea) {
  // A closed 2.0 m x 2.85 m room: the leg ends 1.25 m from the wall ahead, every wall within 2 m.
  testing::LegSpec spec = testing::corridor_leg(0.0, -1.1, 90.0, 0.0);
  spec.world = std::string(OMNINAV_SOURCE_DIR) + "/tests/data/closed_room.yaml";
  const LegResult r = run(spec);
  ASSERT_EQ(r.motion.status, MotionStatus::kOk);
  EXPECT_EQ(r.decision.status, DecisionStatus::kNoEmptyArea);
}

}  // namespace
}  // namespace omninav

#include "navigator/stop_record_json.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace omninav {
namespace {

StopRecord populated_record() {
  StopRecord r;
  r.index = 4;
  r.start_estimate.position_m = {1.5, -0.25};
  r.start_estimate.heading_rad = 0.3;
  r.end_estimate.position_m = {2.7, 0.1};
  r.end_estimate.heading_rad = -2.9;
  r.odometry_distance_m = 1.2375;
  r.bumped = true;
  r.motion_status = MotionStatus::kPointsBelowFloor;
  r.decision_status = DecisionStatus::kNoEmptyArea;
  r.decision.status = DecisionStatus::kNoEmptyArea;
  r.decision.heading_change_rad = 0.61;
  r.decision.strategy = DecisionStrategy::kLines;
  r.decision.range_m = 2.0;
  r.decision.points_in_range = 57;
  r.decision.sectors = {{0.0, 3}, {0.1, 0}};
  r.decision.empty_areas = {{0.5, 1.2, 0.85}};
  r.executed_turn_rad = -0.785;
  r.pre_turn_rad = 0.26;
  r.path_checks = 2;
  r.path_clear = false;
  r.look_stepped_aside = true;
  r.first_capture = 31;
  r.last_capture = 42;
  r.image_events = {{33, ImageProblem::kRepeated, true}, {34, ImageProblem::kFlat, false}};
  r.odometry_events = {{36, 0.44, 0.139, true}};
  r.edge_points = 812;
  r.swept_edge_points = 6;
  r.way_on_bearing_rad = -2.5;
  r.kept_triangles = 17;
  r.floor_triangles_refuted = 2;
  r.floor_boundary_edge_points = 233;
  r.moving_movers = 2, r.moving_points = 41;
  r.leg_length_m = 0.625;
  r.plan_bearing_rad = 0.42;
  r.plan_stretch_m = 0.875, r.plan_length_m = 31.5, r.plan_ms = 12.25;
  r.plan_unknown_cells = 118;
  r.exploration = StopRecord::Exploration{3, 1, Eigen::Vector2d(4.25, -1.5), 37.5, false};
  r.loop_candidate = LoopCandidate{4, 0.875, 0.5, 1.25, PlaceVerification{}};
  PlaceVerification& v = *r.loop_candidate->verification;
  v.status = PlaceVerifyStatus::kAmbiguous;
  v.landmarks = 14, v.tracked = 9, v.inliers = 7, v.edge_points = 420, v.edge_visible = 380;
  v.edge_inliers = 250, v.octants = 5, v.rms_rad = 0.003, v.second_share = 0.8125;
  v.position_sigma_m = 0.004, v.heading_sigma_deg = 0.05;
  v.earlier_from_current.position_m = {0.25, -0.5};
  v.earlier_from_current.heading_rad = 0.75;
  r.loop_correction = Pose2{};
  r.loop_correction->position_m = {0.125, 0.0625};
  r.goal_bearing_rad = 1.1, r.goal_distance_m = 7.5, r.goal_index = 2;
  r.motion_ms = 180.5, r.edges_ms = 150.25, r.planes_ms = 44, r.decision_ms = 0.5, r.total_ms = 380;
  r.latency_ms = 391.75;
  return r;
}

TEST(StopRecordJson, RoundTripKeepsEveryField) {
  const StopRecord a = populated_record();
  // Through text, as the ROS stop topic carries it.
  const StopRecord b = stop_record_from_json(nlohmann::json::parse(stop_record_json(a).dump()));
  EXPECT_EQ(b.index, a.index);
  EXPECT_NEAR((b.start_estimate.position_m - a.start_estimate.position_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.start_estimate.heading_rad, a.start_estimate.heading_rad, 1e-12);
  EXPECT_NEAR((b.end_estimate.position_m - a.end_estimate.position_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.end_estimate.heading_rad, a.end_estimate.heading_rad, 1e-12);
  EXPECT_DOUBLE_EQ(b.odometry_distance_m, a.odometry_distance_m);
  EXPECT_EQ(b.bumped, a.bumped);
  EXPECT_EQ(b.motion_status, a.motion_status);
  EXPECT_EQ(b.decision_status, a.decision_status);
  EXPECT_EQ(b.decision.strategy, a.decision.strategy);
  EXPECT_NEAR(b.decision.heading_change_rad, a.decision.heading_change_rad, 1e-12);
  EXPECT_EQ(b.decision.points_in_range, a.decision.points_in_range);
  ASSERT_EQ(b.decision.sectors.size(), 2u);
  EXPECT_EQ(b.decision.sectors[0].count, 3);
  EXPECT_NEAR(b.decision.sectors[1].start_rad, 0.1, 1e-12);
  ASSERT_EQ(b.decision.empty_areas.size(), 1u);
  EXPECT_NEAR(b.decision.empty_areas[0].centre_rad, 0.85, 1e-12);
  EXPECT_NEAR(b.executed_turn_rad, a.executed_turn_rad, 1e-12);
  EXPECT_NEAR(b.pre_turn_rad, a.pre_turn_rad, 1e-12);
  EXPECT_EQ(b.path_checks, 2);
  EXPECT_FALSE(b.path_clear);
  EXPECT_TRUE(b.look_stepped_aside);
  EXPECT_EQ(b.first_capture, 31);
  EXPECT_EQ(b.last_capture, 42);
  ASSERT_EQ(b.image_events.size(), 2u);
  EXPECT_EQ(b.image_events[0].problem, ImageProblem::kRepeated);
  EXPECT_TRUE(b.image_events[0].retaken);
  EXPECT_FALSE(b.image_events[1].retaken);
  ASSERT_EQ(b.odometry_events.size(), 1u);
  EXPECT_DOUBLE_EQ(b.odometry_events[0].step_m, 0.44);
  EXPECT_TRUE(b.odometry_events[0].reread_ok);
  EXPECT_EQ(b.edge_points, 812);
  EXPECT_EQ(b.swept_edge_points, 6);
  ASSERT_TRUE(b.way_on_bearing_rad.has_value());
  EXPECT_NEAR(*b.way_on_bearing_rad, -2.5, 1e-12);
  EXPECT_EQ(b.kept_triangles, 17);
  EXPECT_EQ(b.floor_triangles_refuted, 2);
  EXPECT_EQ(b.floor_boundary_edge_points, 233);
  EXPECT_EQ(b.moving_movers, 2);
  EXPECT_EQ(b.moving_points, 41);
  EXPECT_DOUBLE_EQ(b.leg_length_m, 0.625);
  ASSERT_TRUE(b.plan_bearing_rad.has_value());
  EXPECT_NEAR(*b.plan_bearing_rad, 0.42, 1e-12);
  EXPECT_DOUBLE_EQ(b.plan_stretch_m, 0.875);
  EXPECT_DOUBLE_EQ(b.plan_length_m, 31.5);
  EXPECT_DOUBLE_EQ(b.plan_ms, 12.25);
  EXPECT_EQ(b.plan_unknown_cells, 118);
  EXPECT_EQ(b.goal_index, 2);
  ASSERT_TRUE(b.exploration.has_value());
  EXPECT_EQ(b.exploration->frontiers, 3);
  EXPECT_EQ(b.exploration->given_up, 1);
  ASSERT_TRUE(b.exploration->target.has_value());
  EXPECT_DOUBLE_EQ(b.exploration->target->x(), 4.25);
  EXPECT_DOUBLE_EQ(b.exploration->reachable_free_m2, 37.5);
  EXPECT_FALSE(b.exploration->explored);
  ASSERT_TRUE(b.loop_candidate.has_value());
  EXPECT_EQ(b.loop_candidate->stop, 4);
  EXPECT_DOUBLE_EQ(b.loop_candidate->score, 0.875);
  EXPECT_NEAR(b.loop_candidate->yaw_rad, 0.5, 1e-12);
  ASSERT_TRUE(b.loop_candidate->verification.has_value());
  EXPECT_EQ(b.loop_candidate->verification->status, PlaceVerifyStatus::kAmbiguous);
  EXPECT_EQ(b.loop_candidate->verification->edge_inliers, 250);
  EXPECT_DOUBLE_EQ(b.loop_candidate->verification->second_share, 0.8125);
  EXPECT_NEAR(b.loop_candidate->verification->earlier_from_current.heading_rad, 0.75, 1e-12);
  ASSERT_TRUE(b.loop_correction.has_value());
  EXPECT_DOUBLE_EQ(b.loop_correction->position_m.x(), 0.125);
  EXPECT_EQ(stop_record_json(a)["decision"]["floor_triangles_refuted"], 2);
  EXPECT_DOUBLE_EQ(b.edges_ms, 150.25);
  EXPECT_DOUBLE_EQ(b.latency_ms, 391.75);
  // And the JSON of the copy is the JSON of the original.
  EXPECT_EQ(stop_record_json(b).dump(), stop_record_json(a).dump());
}

// A goal, or the papers' method: no way on, written as null and read back as none.
TEST(StopRecordJson, NoWayOnRoundTripsAsNull) {
  StopRecord a = populated_record();
  a.way_on_bearing_rad.reset();
  const nlohmann::json doc = stop_record_json(a);
  EXPECT_TRUE(doc["way_on_bearing_deg"].is_null());
  EXPECT_FALSE(stop_record_from_json(nlohmann::json::parse(doc.dump())).way_on_bearing_rad);
}

TEST(StopRecordJson, AMissingOrMalformedFieldIsNamed) {
  nlohmann::json doc = stop_record_json(populated_record());
  doc.erase("bumped");
  try {
    stop_record_from_json(doc);
    FAIL() << "accepted a record without 'bumped'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'bumped'"), std::string::npos) << e.what();
  }
  doc = stop_record_json(populated_record());
  doc["motion_status"] = "fine";
  EXPECT_THROW(stop_record_from_json(doc), InputError);
  doc = stop_record_json(populated_record());
  doc["decision"]["sectors"][0]["count"] = "three";
  try {
    stop_record_from_json(doc);
    FAIL() << "accepted a sector count that is text";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'count'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omninav

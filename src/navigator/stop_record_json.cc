#include "navigator/stop_record_json.h"

#include <algorithm>
#include <array>
#include <string>

#include "common/error.h"
#include "common/units.h"
#include "pipeline/leg_io.h"

namespace omninav {
namespace {

using nlohmann::json;

constexpr std::array kMotionStatuses = {MotionStatus::kOk,
                                        MotionStatus::kTooFewTracks,
                                        MotionStatus::kInsufficientTranslation,
                                        MotionStatus::kUnusableFrame,
                                        MotionStatus::kNoEstimate,
                                        MotionStatus::kInconsistentMotion,
                                        MotionStatus::kNotConverged,
                                        MotionStatus::kResidualTooLarge,
                                        MotionStatus::kPoorCoverage,
                                        MotionStatus::kScaleInconsistent,
                                        MotionStatus::kPointsBelowFloor};
constexpr std::array kDecisionStatuses = {DecisionStatus::kOk, DecisionStatus::kNoEmptyArea,
                                          DecisionStatus::kInsufficientData};
constexpr std::array kStrategies = {DecisionStrategy::kSectors, DecisionStrategy::kLines};
constexpr std::array kImageProblems = {ImageProblem::kMissing, ImageProblem::kFlat,
                                       ImageProblem::kRepeated};
constexpr std::array kPlaceVerifyStatuses = {
    PlaceVerifyStatus::kAccepted,         PlaceVerifyStatus::kNoLandmarks,
    PlaceVerifyStatus::kTooFewInliers,    PlaceVerifyStatus::kPoorSpread,
    PlaceVerifyStatus::kResidualTooLarge, PlaceVerifyStatus::kUncertain,
    PlaceVerifyStatus::kAmbiguous,        PlaceVerifyStatus::kYawDisagrees};

[[noreturn]] void bad_field(const std::string& field, const std::string& why) {
  throw InputError("stop record: field '" + field + "': " + why);
}

const nlohmann::json& field(const nlohmann::json& doc, const std::string& name);

// A heading rule's name: lower-case letters, digits and '_', not empty.
std::string rule_name(const nlohmann::json& doc, const std::string& name) {
  const nlohmann::json& v = field(doc, name);
  const std::string s = v.is_string() ? v.get<std::string>() : std::string();
  const bool ok = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  if (!ok) bad_field(name, "expected a rule name (lower-case letters, digits, '_')");
  return s;
}

const json& field(const json& doc, const std::string& name) {
  if (!doc.is_object()) bad_field(name, "expected an object around it");
  const auto it = doc.find(name);
  if (it == doc.end()) bad_field(name, "missing");
  return *it;
}

double number(const json& doc, const std::string& name) {
  const json& v = field(doc, name);
  if (!v.is_number()) bad_field(name, "expected a number");
  return v.get<double>();
}

int integer(const json& doc, const std::string& name) {
  const json& v = field(doc, name);
  if (!v.is_number_integer()) bad_field(name, "expected an integer");
  return v.get<int>();
}

bool boolean(const json& doc, const std::string& name) {
  const json& v = field(doc, name);
  if (!v.is_boolean()) bad_field(name, "expected true or false");
  return v.get<bool>();
}

const json& array(const json& doc, const std::string& name) {
  const json& v = field(doc, name);
  if (!v.is_array()) bad_field(name, "expected a list");
  return v;
}

template <typename Enum, size_t N>
Enum enum_field(const json& doc, const std::string& name, const std::array<Enum, N>& values) {
  const json& v = field(doc, name);
  if (v.is_string()) {
    for (Enum e : values) {
      if (to_string(e) == v.get<std::string>()) return e;
    }
  }
  bad_field(name, "unknown value " + v.dump());
}

json image_events_json(const StopRecord& r) {
  json events = json::array();
  for (const ImageEvent& e : r.image_events) {
    events.push_back({{"image", e.capture},
                      {"problem", to_string(e.problem)},
                      {"retaken", e.retaken},
                      {"action", e.action()}});
  }
  return events;
}

json odometry_events_json(const StopRecord& r) {
  json events = json::array();
  for (const OdometryEvent& e : r.odometry_events) {
    events.push_back({{"image", e.capture},
                      {"step_m", e.step_m},
                      {"commanded_m", e.commanded_m},
                      {"reread_ok", e.reread_ok},
                      {"action", e.action()}});
  }
  return events;
}

json exploration_json(const std::optional<StopRecord::Exploration>& e) {
  if (!e) return nullptr;
  return {
      {"frontiers", e->frontiers},
      {"given_up", e->given_up},
      {"target", e->target ? json{{"x", e->target->x()}, {"y", e->target->y()}} : json(nullptr)},
      {"reachable_free_m2", e->reachable_free_m2},
      {"explored", e->explored}};
}

StopRecord::Exploration exploration_from(const json& doc) {
  StopRecord::Exploration e;
  e.frontiers = integer(doc, "frontiers");
  e.given_up = integer(doc, "given_up");
  const json& target = field(doc, "target");
  if (!target.is_null()) e.target = Eigen::Vector2d(number(target, "x"), number(target, "y"));
  e.reachable_free_m2 = number(doc, "reachable_free_m2");
  e.explored = boolean(doc, "explored");
  return e;
}

HeadingDecision decision_from_json(const json& doc) {
  HeadingDecision d;
  d.status = enum_field(doc, "status", kDecisionStatuses);
  d.heading_change_rad = number(doc, "heading_change_deg") * kRadPerDeg;
  d.strategy = enum_field(doc, "strategy", kStrategies);
  d.range_m = number(doc, "range_m");
  d.points_in_range = integer(doc, "points_in_range");
  for (const json& s : array(doc, "sectors")) {
    d.sectors.push_back({number(s, "start_deg") * kRadPerDeg, integer(s, "count")});
  }
  for (const json& a : array(doc, "empty_areas")) {
    d.empty_areas.push_back({number(a, "start_deg") * kRadPerDeg, number(a, "end_deg") * kRadPerDeg,
                             number(a, "centre_deg") * kRadPerDeg});
  }
  return d;
}

}  // namespace

json pose_json(const Pose2& p) {
  return {{"x", p.position_m.x()},
          {"y", p.position_m.y()},
          {"heading_deg", p.heading_rad * kDegPerRad}};
}

Pose2 pose_from_json(const json& doc) {
  Pose2 p;
  p.position_m = {number(doc, "x"), number(doc, "y")};
  p.heading_rad = number(doc, "heading_deg") * kRadPerDeg;
  return p;
}

namespace {

json loop_candidate_json(const std::optional<LoopCandidate>& c) {
  if (!c) return nullptr;
  json v = nullptr;
  if (const auto& f = c->verification) {
    v = {{"status", to_string(f->status)},
         {"landmarks", f->landmarks},
         {"tracked", f->tracked},
         {"inliers", f->inliers},
         {"edge_points", f->edge_points},
         {"edge_visible", f->edge_visible},
         {"edge_inliers", f->edge_inliers},
         {"octants", f->octants},
         {"second_share", f->second_share},
         {"rms_rad", f->rms_rad},
         {"position_sigma_m", f->position_sigma_m},
         {"heading_sigma_deg", f->heading_sigma_deg},
         {"ms", f->ms},
         {"earlier_from_current", pose_json(f->earlier_from_current)}};
  }
  return {{"stop", c->stop},
          {"score", c->score},
          {"yaw_deg", c->yaw_rad * kDegPerRad},
          {"distance_m", c->distance_m},
          {"verification", v}};
}

PlaceVerification verification_from_json(const json& doc) {
  PlaceVerification v;
  v.status = enum_field(doc, "status", kPlaceVerifyStatuses);
  v.landmarks = integer(doc, "landmarks");
  v.tracked = integer(doc, "tracked");
  v.inliers = integer(doc, "inliers");
  v.edge_points = integer(doc, "edge_points");
  v.edge_visible = integer(doc, "edge_visible");
  v.edge_inliers = integer(doc, "edge_inliers");
  v.octants = integer(doc, "octants");
  v.second_share = number(doc, "second_share");
  v.rms_rad = number(doc, "rms_rad");
  v.position_sigma_m = number(doc, "position_sigma_m");
  v.heading_sigma_deg = number(doc, "heading_sigma_deg");
  v.ms = number(doc, "ms");
  v.earlier_from_current = pose_from_json(field(doc, "earlier_from_current"));
  return v;
}

}  // namespace

json stop_record_json(const StopRecord& r) {
  json decision = heading_decision_json(r.decision);
  decision["status"] = to_string(r.decision_status);  // the stop's: set when no decision ran
  decision["floor_triangles_refuted"] = r.floor_triangles_refuted;
  return {{"index", r.index},
          {"estimated_start", pose_json(r.start_estimate)},
          {"estimated_end", pose_json(r.end_estimate)},
          {"odometry_distance_m", r.odometry_distance_m},
          {"bumped", r.bumped},
          {"motion_status", to_string(r.motion_status)},
          {"decision", decision},
          {"turn_deg", r.executed_turn_rad * kDegPerRad},
          {"decided_by", r.decided_by},
          {"early_stop",
           {{"stopped", r.early_stop},
            {"image", r.early_stop_capture},
            {"leg_images", r.leg_images},
            {"raised_edge", r.early_stop_raised},
            {"remembered_points", r.early_stop_points}}},
          {"leg_length_m", r.leg_length_m},
          {"way_on_bearing_deg",
           r.way_on_bearing_rad ? json(*r.way_on_bearing_rad * kDegPerRad) : json(nullptr)},
          {"goal", r.goal_bearing_rad ? json{{"bearing_deg", *r.goal_bearing_rad * kDegPerRad},
                                             {"distance_m", r.goal_distance_m},
                                             {"arrived", r.arrived},
                                             {"index", r.goal_index}}
                                      : json(nullptr)},
          {"plan", r.plan_bearing_rad ? json{{"bearing_deg", *r.plan_bearing_rad * kDegPerRad},
                                             {"stretch_m", r.plan_stretch_m},
                                             {"length_m", r.plan_length_m},
                                             {"unknown_cells", r.plan_unknown_cells},
                                             {"ms", r.plan_ms}}
                                      : json(nullptr)},
          {"explore", exploration_json(r.exploration)},
          {"loop_candidate", loop_candidate_json(r.loop_candidate)},
          {"loop_correction", r.loop_correction ? pose_json(*r.loop_correction) : json(nullptr)},
          {"path_check",
           {{"images", r.path_checks},
            {"clear", r.path_clear},
            {"stepped_aside", r.look_stepped_aside},
            {"cautious", r.look_cautious},
            {"grid_points", r.path_grid_points},
            {"turn_before_leg_deg", r.pre_turn_rad * kDegPerRad}}},
          {"edge_points", r.edge_points},
          {"edge_points_swept", r.swept_edge_points},
          {"kept_triangles", r.kept_triangles},
          {"floor_boundary_edge_points", r.floor_boundary_edge_points},
          {"edge_pixels", {{"detected", r.edge_pixels}, {"refollowed", r.edges_refollowed}}},
          {"moving_obstacles", {{"movers", r.moving_movers}, {"points", r.moving_points}}},
          {"images", {{"first", r.first_capture}, {"last", r.last_capture}}},
          {"image_events", image_events_json(r)},
          {"odometry_events", odometry_events_json(r)},
          {"timings_ms",
           {{"motion", r.motion_ms},
            {"edges", r.edges_ms},
            {"planes", r.planes_ms},
            {"decision", r.decision_ms},
            {"total", r.total_ms}}},
          {"latency_ms", r.latency_ms}};
}

StopRecord stop_record_from_json(const json& doc) {
  StopRecord r;
  r.index = integer(doc, "index");
  r.start_estimate = pose_from_json(field(doc, "estimated_start"));
  r.end_estimate = pose_from_json(field(doc, "estimated_end"));
  r.odometry_distance_m = number(doc, "odometry_distance_m");
  r.bumped = boolean(doc, "bumped");
  r.motion_status = enum_field(doc, "motion_status", kMotionStatuses);
  r.decision = decision_from_json(field(doc, "decision"));
  r.decision_status = r.decision.status;
  r.floor_triangles_refuted = integer(field(doc, "decision"), "floor_triangles_refuted");
  r.executed_turn_rad = number(doc, "turn_deg") * kRadPerDeg;
  r.decided_by = rule_name(doc, "decided_by");
  const json& early = field(doc, "early_stop");
  r.early_stop = boolean(early, "stopped");
  r.early_stop_capture = integer(early, "image");
  r.leg_images = integer(early, "leg_images");
  r.early_stop_raised = boolean(early, "raised_edge");
  r.early_stop_points = integer(early, "remembered_points");
  r.leg_length_m = number(doc, "leg_length_m");
  const json& way_on = field(doc, "way_on_bearing_deg");
  if (!way_on.is_null()) r.way_on_bearing_rad = number(doc, "way_on_bearing_deg") * kRadPerDeg;
  const json& goal = field(doc, "goal");
  if (!goal.is_null()) {
    r.goal_bearing_rad = number(goal, "bearing_deg") * kRadPerDeg;
    r.goal_distance_m = number(goal, "distance_m");
    r.arrived = boolean(goal, "arrived");
    if (goal.contains("index")) r.goal_index = integer(goal, "index");  // since the patrol
  }
  // Written since the grid planner; a record without it had none.
  if (doc.contains("plan") && !doc["plan"].is_null()) {
    const json& plan = field(doc, "plan");
    r.plan_bearing_rad = number(plan, "bearing_deg") * kRadPerDeg;
    r.plan_stretch_m = number(plan, "stretch_m");
    r.plan_length_m = number(plan, "length_m");
    r.plan_unknown_cells = integer(plan, "unknown_cells");
    r.plan_ms = number(plan, "ms");
  }
  // Written since exploring to completion; a record without it was not exploring so.
  if (doc.contains("explore") && !doc["explore"].is_null())
    r.exploration = exploration_from(field(doc, "explore"));
  if (doc.contains("loop_candidate") && !doc["loop_candidate"].is_null()) {
    const json& c = field(doc, "loop_candidate");
    r.loop_candidate =
        LoopCandidate{integer(c, "stop"), number(c, "score"), number(c, "yaw_deg") * kRadPerDeg,
                      number(c, "distance_m"), std::nullopt};
    // Written since the verification; a record without it had none.
    if (c.contains("verification") && !c["verification"].is_null())
      r.loop_candidate->verification = verification_from_json(field(c, "verification"));
  }
  // Written since the pose graph.
  if (doc.contains("loop_correction") && !doc["loop_correction"].is_null())
    r.loop_correction = pose_from_json(field(doc, "loop_correction"));
  const json& path = field(doc, "path_check");
  r.path_checks = integer(path, "images");
  r.path_clear = boolean(path, "clear");
  r.look_stepped_aside = boolean(path, "stepped_aside");
  r.look_cautious = path.contains("cautious") && boolean(path, "cautious");
  r.path_grid_points = path.contains("grid_points") ? integer(path, "grid_points") : 0;
  r.pre_turn_rad = number(path, "turn_before_leg_deg") * kRadPerDeg;
  r.edge_points = integer(doc, "edge_points");
  r.swept_edge_points = integer(doc, "edge_points_swept");
  r.kept_triangles = integer(doc, "kept_triangles");
  r.floor_boundary_edge_points = integer(doc, "floor_boundary_edge_points");
  r.edge_pixels = integer(field(doc, "edge_pixels"), "detected");
  r.edges_refollowed = integer(field(doc, "edge_pixels"), "refollowed");
  r.moving_movers = integer(field(doc, "moving_obstacles"), "movers");
  r.moving_points = integer(field(doc, "moving_obstacles"), "points");
  const json& images = field(doc, "images");
  r.first_capture = integer(images, "first");
  r.last_capture = integer(images, "last");
  for (const json& e : array(doc, "image_events")) {
    r.image_events.push_back(
        {integer(e, "image"), enum_field(e, "problem", kImageProblems), boolean(e, "retaken")});
  }
  for (const json& e : array(doc, "odometry_events")) {
    r.odometry_events.push_back({integer(e, "image"), number(e, "step_m"), number(e, "commanded_m"),
                                 boolean(e, "reread_ok")});
  }
  const json& t = field(doc, "timings_ms");
  r.motion_ms = number(t, "motion");
  r.edges_ms = number(t, "edges");
  r.planes_ms = number(t, "planes");
  r.decision_ms = number(t, "decision");
  r.total_ms = number(t, "total");
  r.latency_ms = number(doc, "latency_ms");
  return r;
}

}  // namespace omninav

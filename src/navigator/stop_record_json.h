#pragma once

#include <nlohmann/json.hpp>

#include "navigator/navigator.h"

namespace omninav {

// A pose in the plane as JSON: {"x", "y", "heading_deg"} (metres, degrees).
nlohmann::json pose_json(const Pose2& pose);
Pose2 pose_from_json(const nlohmann::json& doc);

// The navigator's own record of a stop as JSON, the fields of run.json's per_stop entries that
// the navigator knows (docs/reference/outputs.md, "run.json"): index, estimated_start/estimated_end
// in the map frame, odometry_distance_m, bumped, motion_status, decision (sectors and the floor
// triangles refuted included), turn_deg, decided_by, early_stop, goal, path_check, edge_points,
// kept_triangles, floor_boundary_edge_points, images, image_events, odometry_events, timings_ms,
// latency_ms.
// Nothing in it comes from ground truth. The ROS node publishes it per stop.
nlohmann::json stop_record_json(const StopRecord& stop);

// The inverse: a StopRecord from stop_record_json's output (round trip exact up to degrees).
// Throws InputError naming the first missing or malformed field.
StopRecord stop_record_from_json(const nlohmann::json& doc);

}  // namespace omninav

#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/world.h"

namespace omninav::sim {

// Loads a world by built-in name ("corridor_20m", "corner") or by file path. The format is a
// public contract (docs/reference/world-format.md): unknown keys, missing keys and impossible
// values are InputErrors "file:line: field: problem".
World load_world(const std::string& name_or_path);
World parse_world(const std::string& yaml_text, const std::string& display_name);

// A robot pose "x,y,heading_deg" (metres, degrees CCW from +x; commas or blanks), within
// +-kMaxCoordinateM and +-360 degrees; otherwise an InputError naming file, line and field.
Pose2 parse_pose(std::string_view text, const std::string& file, int line,
                 const std::string& field);
// Poses one per line, as parse_pose reads them; blank lines, '#' comments and a header line
// ("x,y,heading_deg") are skipped; at least one and at most kMaxPoses.
std::vector<Pose2> parse_poses_csv(const std::string& text, const std::string& display_name);

std::vector<std::string> builtin_world_names();
std::string builtin_world_text(const std::string& name);  // empty when unknown

// Serialises a world back to the file format (used by the world generator and `worlds show`).
std::string world_to_yaml(const World& world);

}  // namespace omninav::sim

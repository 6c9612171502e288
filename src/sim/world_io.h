#pragma once

#include <string>
#include <vector>

#include "sim/world.h"

namespace omninav::sim {

// Loads a world by built-in name ("corridor_20m", "corner") or by file path. The format is a
// public contract (README.md, "World file"): unknown keys, missing keys and impossible values are
// InputErrors "file:line: field: problem".
World load_world(const std::string& name_or_path);
World parse_world(const std::string& yaml_text, const std::string& display_name);

std::vector<std::string> builtin_world_names();
std::string builtin_world_text(const std::string& name);  // empty when unknown

// Serialises a world back to the file format (used by the world generator and `worlds show`).
std::string world_to_yaml(const World& world);

}  // namespace omninav::sim

#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace omninav {

// Parses "1.5,-2,3e-2" (commas and/or blanks as separators) into exactly `count` finite numbers;
// std::nullopt on anything else. Used for CLI values like --pose X,Y,H and CSV lines.
std::optional<std::vector<double>> parse_numbers(std::string_view text, size_t count);

}  // namespace omninav

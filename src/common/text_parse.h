#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace omninav {

// Parses "1.5,-2,3e-2" (commas and/or blanks as separators) into exactly `count` finite numbers;
// std::nullopt on anything else. Used for CLI values like --pose X,Y,H and CSV lines.
std::optional<std::vector<double>> parse_numbers(std::string_view text, size_t count);

// The whole content of a file; a missing or unreadable file, or one larger than
// kMaxTextFileBytes, is an InputError naming it ("cannot open file" / "cannot read file").
inline constexpr size_t kMaxTextFileBytes = size_t{64} << 20;  // 64 MiB
std::string read_text_file(const std::filesystem::path& file);

}  // namespace omninav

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

// "a,,b" -> {"a", "", "b"}: the items of a comma-separated list, empty ones kept (the caller says
// what is wrong with them); "" is one empty item.
std::vector<std::string> split_commas(std::string_view text);

// The lines of a text file that hold data: blank lines and lines starting with '#' (after blanks)
// are skipped; each line comes with its 1-based number.
struct TextLine {
  int number = 0;
  std::string text;
};
std::vector<TextLine> data_lines(const std::string& text);

// Text a user wrote must be UTF-8 without NUL bytes (a NUL would silently cut a YAML scalar; a
// stray byte would reach the JSON writer); otherwise an InputError naming the file and line.
void check_plain_text(std::string_view text, const std::string& display_name);

// The whole content of a file; a missing or unreadable file, one larger than kMaxTextFileBytes,
// or one that is not plain text (check_plain_text) is an InputError naming it.
inline constexpr size_t kMaxTextFileBytes = size_t{64} << 20;  // 64 MiB
std::string read_text_file(const std::filesystem::path& file);

// A field of a CSV row (RFC 4180): as it is when it holds no comma, quote or line break, else in
// double quotes with each quote doubled. Every CSV omninav writes goes through it.
std::string csv_field(std::string_view text);

// A name someone else chose (a world's `name:`) as one file name inside a folder omninav writes:
// letters, digits, '-', '_', '.' and '@' kept, anything else (a '/', a blank, a NUL) becomes '_',
// and so do leading dots (never the folder itself, its parent or a hidden file); "" becomes "_".
// Every such name becomes a file name only through it.
std::string safe_file_name(std::string_view name);

}  // namespace omninav

#include "common/text_parse.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace omninav {

std::optional<std::vector<double>> parse_numbers(std::string_view text, size_t count) {
  std::vector<double> values;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    if (i == text.size()) break;
    double v = 0;
    const char* begin = text.data() + i;
    const char* end = text.data() + text.size();
    if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (ec != std::errc() || !std::isfinite(v)) return std::nullopt;
    values.push_back(v);
    i = static_cast<size_t>(ptr - text.data());
    const size_t after_number = i;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    if (i < text.size()) {
      if (text[i] == ',') {
        ++i;
        if (text.find_first_not_of(" \t\r", i) == std::string_view::npos) {
          return std::nullopt;  // trailing comma
        }
      } else if (i == after_number) {
        return std::nullopt;  // a number followed by neither a blank nor a comma
      }
    }
  }
  if (values.size() != count) return std::nullopt;
  return values;
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw_input_error(file.string(), 0, "", "cannot open file");
  // Read in chunks up to the limit: /dev/zero or a mistaken multi-gigabyte file would otherwise
  // be read until memory runs out.
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxTextFileBytes) {
      throw_input_error(file.string(), 0, "",
                        "larger than " + std::to_string(kMaxTextFileBytes >> 20) +
                            " MiB: not a calibration, world or list file");
    }
  }
  if (in.bad()) throw_input_error(file.string(), 0, "", "cannot read file");
  return text;
}

}  // namespace omninav

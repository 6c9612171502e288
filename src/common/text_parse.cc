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

namespace {

// The length of the UTF-8 sequence starting at text[i], or 0 when it is not valid UTF-8
// (overlong forms, surrogates and code points above U+10FFFF included).
size_t utf8_sequence_length(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return 1;
  size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

std::vector<TextLine> data_lines(const std::string& text) {
  std::vector<TextLine> lines;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    lines.push_back({number, line});
  }
  return lines;
}

void check_plain_text(std::string_view text, const std::string& display_name) {
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    if (text[i] == '\0') {
      throw_input_error(display_name, line, "", "contains a NUL byte: not a text file");
    }
    if (text[i] == '\n') ++line;
    const size_t n = utf8_sequence_length(text, i);
    if (n == 0) throw_input_error(display_name, line, "", "not UTF-8 text");
    i += n;
  }
}

std::string read_text_file(const std::filesystem::path& file) {
  // A FIFO or a socket would block the open until something writes to it (a hang, not an error);
  // a link loop is no file at all.
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw_input_error(file.string(), 0, "", "cannot open file: " + ec.message());
  if (status.type() == std::filesystem::file_type::fifo ||
      status.type() == std::filesystem::file_type::socket) {
    throw_input_error(file.string(), 0, "", "not a regular file (a FIFO or a socket)");
  }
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
  check_plain_text(text, file.string());
  return text;
}

std::vector<std::string> split_commas(std::string_view text) {
  std::vector<std::string> items(1);
  for (char c : text) {
    if (c == ',') {
      items.emplace_back();
    } else {
      items.back() += c;
    }
  }
  return items;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

std::string safe_file_name(std::string_view name) {
  std::string out;
  for (char c : name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.' || c == '@';
    out += keep ? c : '_';
  }
  // No leading dot: neither the folder itself, nor its parent, nor a hidden file.
  for (char& c : out) {
    if (c != '.') break;
    c = '_';
  }
  if (out.empty()) out.push_back('_');
  return out;
}

}  // namespace omninav

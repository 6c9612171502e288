#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

namespace omninav {

// A YAML node together with where it came from (file, dotted field path, line), so that every
// complaint about it is a one-line InputError "file:line: field: problem".
class YamlField {
 public:
  YamlField(YAML::Node node, std::string file, std::string path, int line);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  const YAML::Node& node() const { return node_; }  // for walks the accessors below do not cover

  // Map access. check_keys() rejects unknown keys (at the key's line) and missing required ones.
  void check_keys(std::initializer_list<std::string_view> required,
                  std::initializer_list<std::string_view> optional = {}) const;
  bool has(std::string_view key) const;
  YamlField operator[](std::string_view key) const;  // fails if absent

  // Sequence access; an absent optional sequence is simply not asked for.
  size_t size() const;  // fails unless a sequence
  YamlField at(size_t i) const;

  double as_double() const;
  int as_int() const;
  std::string as_string() const;
  Eigen::Vector2d as_vec2() const;
  Eigen::Vector3d as_vec3() const;

  // Convenience: the value must satisfy lo < x (or <=) ... checked with a clear message.
  double as_positive() const;     // x > 0
  double as_nonnegative() const;  // x >= 0
  double as_fraction() const;     // 0 <= x <= 1

  void require(bool condition, const std::string& problem) const;
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  void expect_map() const;
  YAML::Node node_;
  std::string file_;
  std::string path_;
  int line_;
};

// Parses a whole YAML document; unreadable files and syntax errors are InputErrors naming the
// file (and line). The root must be a map.
YamlField load_yaml_file(const std::filesystem::path& file);
YamlField load_yaml_string(const std::string& text, const std::string& display_name);

}  // namespace omninav

#include "common/yaml_util.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/text_parse.h"

namespace omninav {
namespace {

int line_of(const YAML::Node& node, int fallback) {
  if (!node.IsDefined()) return fallback;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string join(std::string_view parent, std::string_view child) {
  if (parent.empty()) return std::string(child);
  return std::string(parent) + "." + std::string(child);
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// yaml-cpp keeps both entries of a key given twice and answers lookups with the first: a user
// who overrides a value further down the file would silently get the old one. Refuse it.
void reject_duplicate_keys(const YAML::Node& node, const std::string& display_name,
                           const std::string& path) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      reject_duplicate_keys(node[i], display_name, path + "[" + std::to_string(i) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node) {
    if (kv.first.IsScalar()) {
      const int line = line_of(kv.first, 0);
      const auto [it, inserted] = first_line.emplace(kv.first.Scalar(), line);
      if (!inserted) {
        throw_input_error(display_name, line, join(path, kv.first.Scalar()),
                          "key given twice (first at line " + std::to_string(it->second) + ")");
      }
    }
    reject_duplicate_keys(kv.second, display_name,
                          kv.first.IsScalar() ? join(path, kv.first.Scalar()) : path);
  }
}

}  // namespace

YamlField::YamlField(YAML::Node node, std::string file, std::string path, int line)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), line_(line) {}

void YamlField::fail(const std::string& problem) const {
  throw_input_error(file_, line_, path_, problem);
}

void YamlField::require(bool condition, const std::string& problem) const {
  if (!condition) fail(problem);
}

void YamlField::expect_map() const {
  if (!node_.IsMap()) fail("expected a map, got " + describe(node_));
}

void YamlField::check_keys(std::initializer_list<std::string_view> required,
                           std::initializer_list<std::string_view> optional) const {
  expect_map();
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw_input_error(file_, line_of(kv.first, line_), path_, "keys must be plain names");
    }
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (auto k : required) known = known || k == key;
    for (auto k : optional) known = known || k == key;
    if (!known) {
      std::string allowed;
      for (auto k : required) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
      for (auto k : optional) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
      throw_input_error(file_, line_of(kv.first, line_), join(path_, key),
                        "unknown key (allowed: " + allowed + ")");
    }
  }
  for (auto k : required) {
    if (!node_[std::string(k)].IsDefined()) {
      throw_input_error(file_, line_, join(path_, k), "missing required key");
    }
  }
}

bool YamlField::has(std::string_view key) const {
  expect_map();
  const YAML::Node child = node_[std::string(key)];
  return child.IsDefined() && !child.IsNull();
}

YamlField YamlField::operator[](std::string_view key) const {
  expect_map();
  const YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined()) throw_input_error(file_, line_, join(path_, key), "missing required key");
  return YamlField(child, file_, join(path_, key), line_of(child, line_));
}

size_t YamlField::size() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describe(node_));
  return node_.size();
}

YamlField YamlField::at(size_t i) const {
  if (!node_.IsSequence() || i >= node_.size())
    fail("expected a list with an element " + std::to_string(i));
  const YAML::Node child = node_[i];
  return YamlField(child, file_, path_ + "[" + std::to_string(i) + "]", line_of(child, line_));
}

double YamlField::as_double() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe(node_));
  const std::string& s = node_.Scalar();
  std::istringstream in(s);
  in.imbue(std::locale::classic());
  double v = 0;
  in >> v;
  if (in.fail() || !(in >> std::ws).eof() || !std::isfinite(v)) {
    fail("expected a finite number, got '" + s + "'");
  }
  return v;
}

int YamlField::as_int() const {
  const double v = as_double();
  if (v != std::floor(v) || std::abs(v) > 2e9) fail("expected an integer, got " + describe(node_));
  return static_cast<int>(v);
}

std::string YamlField::as_string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describe(node_));
  return node_.Scalar();
}

Eigen::Vector2d YamlField::as_vec2() const {
  if (!node_.IsSequence() || node_.size() != 2) fail("expected [x, y], got " + describe(node_));
  return {at(0).as_double(), at(1).as_double()};
}

Eigen::Vector3d YamlField::as_vec3() const {
  if (!node_.IsSequence() || node_.size() != 3) fail("expected [x, y, z], got " + describe(node_));
  return {at(0).as_double(), at(1).as_double(), at(2).as_double()};
}

double YamlField::as_positive() const {
  const double v = as_double();
  if (!(v > 0)) fail("must be > 0 (got " + node_.Scalar() + ")");
  return v;
}

double YamlField::as_nonnegative() const {
  const double v = as_double();
  if (!(v >= 0)) fail("must be >= 0 (got " + node_.Scalar() + ")");
  return v;
}

double YamlField::as_fraction() const {
  const double v = as_double();
  if (!(v >= 0 && v <= 1)) fail("must be in [0, 1] (got " + node_.Scalar() + ")");
  return v;
}

namespace {

// What a YAML document may not hold, refused while it is read event by event, before any node is
// built: an alias (`*a`: nine nested levels of ten aliases expand to 10^9 nodes, and yaml-cpp's
// nodes share them, so that a walk over the tree never ends), a NUL in a scalar (a double-quoted
// "\0" cuts every message and file name made of it), a second document (`---`: silently
// ignored, whatever it held).
class RefuseUnsafe : public YAML::EventHandler {
 public:
  explicit RefuseUnsafe(const std::string& display_name) : name_(display_name) {}
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) refuse(mark, "a second YAML document (---) is not accepted");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    refuse(mark, "YAML aliases (*name) are not accepted: write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    if (value.find('\0') != std::string::npos) refuse(mark, "a NUL character in a value");
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  [[noreturn]] void refuse(const YAML::Mark& mark, const std::string& problem) const {
    throw_input_error(name_, mark.line >= 0 ? mark.line + 1 : 0, "", problem);
  }
  std::string name_;
  int documents_ = 0;
};

void refuse_unsafe_yaml(const std::string& text, const std::string& display_name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  RefuseUnsafe handler(display_name);
  while (parser.HandleNextDocument(handler)) {
  }
}

// The document of text already known to be plain text (check_plain_text).
YamlField parse_yaml(const std::string& text, const std::string& display_name) {
  YAML::Node root;
  try {
    refuse_unsafe_yaml(text, display_name);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw_input_error(display_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      "malformed YAML: " + e.msg);
  }
  YamlField field(root, display_name, "", 1);
  if (!root.IsMap()) field.fail("the document must be a YAML map");
  reject_duplicate_keys(root, display_name, "");
  return field;
}

}  // namespace

YamlField load_yaml_string(const std::string& text, const std::string& display_name) {
  check_plain_text(text, display_name);
  return parse_yaml(text, display_name);
}

YamlField load_yaml_file(const std::filesystem::path& file) {
  return parse_yaml(read_text_file(file), file.string());  // read_text_file checked the text
}

}  // namespace omninav

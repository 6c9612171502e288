#include "common/options.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/text_parse.h"
#include "common/yaml_util.h"

namespace omninav {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// The shortest text that reads back the same value: fixed notation for everyday magnitudes
// (100, 0.004, not 1e+02), exponents outside them. std::to_chars, because reading a candidate
// back with std::stod throws for values near the largest double or below the smallest normal.
std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buffer[64];  // enough: fixed only between 1e-4 and 1e15, about 25 characters at most
  const double magnitude = std::abs(v);
  const bool fixed = magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto result =
      fixed ? std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed)
            : std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// `parts` joined by `separator`.
std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string text;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i) text += separator;
    text += parts[i];
  }
  return text;
}

std::optional<double> parse_number(const std::string& text) {
  if (text == "inf" || text == "+inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || std::isnan(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<int> parse_integer(const std::string& text) {
  try {
    size_t used = 0;
    const long v = std::stol(text, &used);
    if (used != text.size() || v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max())
      return std::nullopt;
    return static_cast<int>(v);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// A list's items (split_commas); "" is the empty list.
std::vector<std::string> split_list(const std::string& text) {
  return text.empty() ? std::vector<std::string>{} : split_commas(text);
}

// Sets `entry` from `text`; false when the text is not a value of its type.
bool assign(const OptionEntry& entry, const std::string& text) {
  return std::visit(Overloaded{
                        [&](double* v) {
                          const auto x = parse_number(text);
                          if (x) *v = *x;
                          return x.has_value();
                        },
                        [&](int* v) {
                          const auto x = parse_integer(text);
                          if (x) *v = *x;
                          return x.has_value();
                        },
                        [&](bool* v) {
                          if (text != "true" && text != "false") return false;
                          *v = text == "true";
                          return true;
                        },
                        [&](std::string* v) {
                          *v = text;
                          return true;
                        },
                        [&](std::optional<double>* v) {
                          if (text == "none") {
                            v->reset();
                            return true;
                          }
                          const auto x = parse_number(text);
                          if (x) *v = *x;
                          return x.has_value();
                        },
                        [&](std::vector<double>* v) {
                          std::vector<double> values;
                          for (const std::string& part : split_list(text)) {
                            const auto x = parse_number(part);
                            if (!x) return false;
                            values.push_back(*x);
                          }
                          *v = std::move(values);
                          return true;
                        },
                        [&](std::vector<std::string>* v) {
                          *v = split_list(text);
                          return true;
                        },
                        [&](const NamedRef& r) { return r.set(text); },
                    },
                    entry.ref);
}

std::string expected_text(const OptionEntry& entry) {
  if (const auto* named = std::get_if<NamedRef>(&entry.ref)) {
    return "one of " + join(named->names, ", ");
  }
  return "a value of type " + entry.type();
}

// The YAML scalar or sequence of scalars at `node` as value_text's form; nullopt for anything
// else (a nested list or map, which would otherwise read as an empty text).
std::optional<std::string> yaml_value_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (!node.IsSequence()) return std::nullopt;
  std::vector<std::string> items;
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) return std::nullopt;
    items.push_back(node[i].Scalar());
  }
  return join(items, ",");
}

void read_yaml_map(const YAML::Node& map, const std::string& prefix, const std::string& file,
                   std::vector<Setting>* settings) {
  for (const auto& kv : map) {
    const std::string name = prefix + kv.first.as<std::string>();
    const std::string source = file + ":" + std::to_string(kv.first.Mark().line + 1);
    if (kv.second.IsMap()) {
      read_yaml_map(kv.second, name + ".", file, settings);
    } else if (const auto text = yaml_value_text(kv.second)) {
      settings->push_back({name, *text, source});
    } else {
      throw InputError(source + ": " + name + ": expected a value");
    }
  }
}

nlohmann::json value_json(const OptionRef& ref) {
  return std::visit(Overloaded{
                        [](const double* v) { return nlohmann::json(*v); },
                        [](const int* v) { return nlohmann::json(*v); },
                        [](const bool* v) { return nlohmann::json(*v); },
                        [](const std::string* v) { return nlohmann::json(*v); },
                        [](const std::optional<double>* v) {
                          return *v ? nlohmann::json(**v) : nlohmann::json(nullptr);
                        },
                        [](const std::vector<double>* v) { return nlohmann::json(*v); },
                        [](const std::vector<std::string>* v) { return nlohmann::json(*v); },
                        [](const NamedRef& r) { return nlohmann::json(r.get()); },
                    },
                    ref);
}

// The numbers an entry holds, for its bounds. The parameters are the alternatives' exact types:
// with `const double*` the catch-all `const auto&` (an exact match, no added const) would win
// for every pointer and no bound would ever be checked.
std::vector<double> numbers_of(const OptionRef& ref) {
  return std::visit(Overloaded{
                        [](double* v) { return std::vector<double>{*v}; },
                        [](int* v) { return std::vector<double>{double(*v)}; },
                        [](std::optional<double>* v) {
                          return *v ? std::vector<double>{**v} : std::vector<double>{};
                        },
                        [](std::vector<double>* v) { return *v; },
                        [](const auto&) { return std::vector<double>{}; },
                    },
                    ref);
}

}  // namespace

bool Bounds::holds(double value) const {
  if (min && !(min_open ? value > *min : value >= *min)) return false;
  if (max && !(max_open ? value < *max : value <= *max)) return false;
  return true;
}

std::string Bounds::text() const {
  std::string text;
  if (min && max) {
    text = min_open ? "in (" : "in [";
    text += number_text(*min);
    text += ", ";
    text += number_text(*max);
    text += max_open ? ")" : "]";
  } else if (min) {
    text = min_open ? "> " : ">= ";
    text += number_text(*min);
  } else if (max) {
    text = max_open ? "< " : "<= ";
    text += number_text(*max);
  }
  return text;
}

std::string OptionEntry::type() const {
  return std::visit(Overloaded{
                        [](const double*) { return "number"; },
                        [](const int*) { return "integer"; },
                        [](const bool*) { return "bool"; },
                        [](const std::string*) { return "text"; },
                        [](const std::optional<double>*) { return "number or none"; },
                        [](const std::vector<double>*) { return "numbers"; },
                        [](const std::vector<std::string>*) { return "names"; },
                        [](const NamedRef&) { return "name"; },
                    },
                    ref);
}

void OptionTable::push(const std::string& name, OptionRef ref, std::string doc, Bounds b) {
  entries_.push_back({prefix_ + name, std::move(ref), b, std::move(doc)});
}

void OptionTable::add(const std::string& name, double* v, std::string doc, Bounds b) {
  push(name, v, std::move(doc), b);
}
void OptionTable::add(const std::string& name, int* v, std::string doc, Bounds b) {
  push(name, v, std::move(doc), b);
}
void OptionTable::add(const std::string& name, bool* v, std::string doc) {
  push(name, v, std::move(doc), {});
}
void OptionTable::add(const std::string& name, std::string* v, std::string doc) {
  push(name, v, std::move(doc), {});
}
void OptionTable::add(const std::string& name, std::optional<double>* v, std::string doc,
                      Bounds b) {
  push(name, v, std::move(doc), b);
}
void OptionTable::add(const std::string& name, std::vector<double>* v, std::string doc, Bounds b) {
  push(name, v, std::move(doc), b);
}
void OptionTable::add(const std::string& name, std::vector<std::string>* v, std::string doc) {
  push(name, v, std::move(doc), {});
}

const OptionEntry* OptionTable::find(const std::string& name) const {
  for (const OptionEntry& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::string value_text(const OptionRef& ref) {
  return std::visit(Overloaded{
                        [](const double* v) { return number_text(*v); },
                        [](const int* v) { return std::to_string(*v); },
                        [](const bool* v) { return std::string(*v ? "true" : "false"); },
                        [](const std::string* v) { return *v; },
                        [](const std::optional<double>* v) {
                          return *v ? number_text(**v) : std::string("none");
                        },
                        [](const std::vector<double>* v) {
                          std::vector<std::string> items;
                          for (double x : *v) items.push_back(number_text(x));
                          return join(items, ",");
                        },
                        [](const std::vector<std::string>* v) { return join(*v, ","); },
                        [](const NamedRef& r) { return r.get(); },
                    },
                    ref);
}

void check_bounds(const OptionTable& table, const std::string& source) {
  for (const OptionEntry& e : table.entries()) {
    for (double v : numbers_of(e.ref)) {
      // No option means anything by an infinity (--set leg_length_m=inf passed "> 0").
      if (!std::isfinite(v))
        throw_input_error(source, 0, e.name,
                          "must be a finite number" +
                              (e.bounds.text().empty() ? "" : " " + e.bounds.text()) + " (got " +
                              number_text(v) + ")");
      if (!e.bounds.holds(v))
        throw_input_error(source, 0, e.name,
                          "must be " + e.bounds.text() + " (got " + number_text(v) + ")");
    }
  }
}

Setting parse_setting(const std::string& assignment, const std::string& source) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(source + ": expected NAME=VALUE, got '" + assignment + "'");
  return {assignment.substr(0, eq), assignment.substr(eq + 1), source};
}

std::vector<Setting> read_options_file(const std::filesystem::path& file) {
  // Read through the project's loader (its limits, its one-line errors), then walked here.
  const YamlField root = load_yaml_file(file);
  std::vector<Setting> settings;
  read_yaml_map(root.node(), "", file.string(), &settings);
  return settings;
}

void apply_settings(const OptionTable& table, const std::vector<Setting>& settings) {
  for (const Setting& s : settings) {
    const OptionEntry* entry = table.find(s.name);
    if (!entry) throw InputError(s.source + ": " + s.name + ": no such option (omninav options)");
    if (!assign(*entry, s.text)) {
      throw InputError(s.source + ": " + s.name + ": expected " + expected_text(*entry) +
                       ", got '" + s.text + "'");
    }
  }
}

nlohmann::json options_json(const OptionTable& table) {
  nlohmann::json doc = nlohmann::json::object();
  for (const OptionEntry& e : table.entries()) {
    nlohmann::json* node = &doc;
    std::istringstream parts(e.name);
    std::string part;
    while (std::getline(parts, part, '.')) node = &(*node)[part];
    *node = value_json(e.ref);
  }
  return doc;
}

std::string options_listing(const OptionTable& table) {
  std::ostringstream out;
  for (const OptionEntry& e : table.entries()) {
    out << e.name << " (" << e.type() << ") = " << value_text(e.ref);
    if (const std::string b = e.bounds.text(); !b.empty()) out << "  [" << b << "]";
    if (const auto* named = std::get_if<NamedRef>(&e.ref)) {
      out << "  [" << join(named->names, "|") << "]";
    }
    out << "\n    " << e.doc << "\n";
  }
  return out.str();
}

}  // namespace omninav

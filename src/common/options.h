#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace omninav {

// Options declared once, in the spirit of COLMAP's OptionManager: each options struct lists its
// fields in one function, `declare_options(OptionTable&, Struct&)` next to the struct, each with
// its name, its bounds and one line of doc; the default is the field's initializer. From that one
// list come the check of the bounds, the CLI's `--set name=value` and `--options FILE.yaml`, the
// ROS parameters, run.json's echo, the method presets and `omninav options`. A nested struct's
// fields are named with its name and a dot before theirs (`pipeline.decision.range_m`).
//
// Checks that relate several fields (a low threshold below a high one) stay in the struct's
// check(), which calls check_bounds for the rest.

// The bounds of a number: a value outside them is refused naming the option.
struct Bounds {
  std::optional<double> min, max;
  bool min_open = false, max_open = false;  // open: the bound itself is outside

  static Bounds greater(double lo) { return {lo, std::nullopt, true, false}; }
  static Bounds at_least(double lo) { return {lo, std::nullopt, false, false}; }
  static Bounds in(double lo, double hi) { return {lo, hi, false, false}; }
  // (lo, hi], [lo, hi), (lo, hi)
  static Bounds above_to(double lo, double hi) { return {lo, hi, true, false}; }
  static Bounds from_below(double lo, double hi) { return {lo, hi, false, true}; }
  static Bounds between(double lo, double hi) { return {lo, hi, true, true}; }

  bool holds(double value) const;  // false for NaN whenever there is a bound
  std::string text() const;        // "> 0", "in [0, 90)", "" when unbounded
};

// An option whose values are names (an enum): its value's name, and a setter by name that says
// whether the name was one of `names`.
struct NamedRef {
  std::vector<std::string> names;
  std::function<std::string()> get;
  std::function<bool(const std::string&)> set;
};

using OptionRef = std::variant<double*, int*, bool*, std::string*, std::optional<double>*,
                               std::vector<double>*, std::vector<std::string>*, NamedRef>;

struct OptionEntry {
  std::string name;  // dotted from the table's root
  OptionRef ref;
  Bounds bounds;             // numbers (each element of a list of numbers); unbounded otherwise
  std::string doc;           // one line
  std::string type() const;  // "number", "integer", "bool", "text", "number or none", ...
};

class OptionTable {
 public:
  OptionTable() = default;

  void add(const std::string& name, double* v, std::string doc, Bounds b = {});
  void add(const std::string& name, int* v, std::string doc, Bounds b = {});
  void add(const std::string& name, bool* v, std::string doc);
  void add(const std::string& name, std::string* v, std::string doc);
  void add(const std::string& name, std::optional<double>* v, std::string doc, Bounds b = {});
  void add(const std::string& name, std::vector<double>* v, std::string doc, Bounds b = {});
  void add(const std::string& name, std::vector<std::string>* v, std::string doc);
  // An enum field, by the names `to_string` gives `values`.
  template <typename E, typename ToString>
  void add_named(const std::string& name, E* v, std::vector<E> values, ToString to_string,
                 std::string doc) {
    NamedRef ref;
    for (const E& e : values) ref.names.push_back(to_string(e));
    ref.get = [v, to_string] { return std::string(to_string(*v)); };
    ref.set = [v, values, to_string](const std::string& text) {
      for (const E& e : values) {
        if (to_string(e) == text) {
          *v = e;
          return true;
        }
      }
      return false;
    };
    push(name, std::move(ref), std::move(doc), {});
  }
  // The fields of a nested options struct (its own declare_options), under `name.`.
  template <typename T>
  void nest(const std::string& name, T* options) {
    const std::string saved = prefix_;
    prefix_ += name + ".";
    declare_options(*this, *options);
    prefix_ = saved;
  }

  // An entry of another table, as it is (a table of some of a table's options).
  void add_entry(const OptionEntry& entry) { entries_.push_back(entry); }

  const std::vector<OptionEntry>& entries() const { return entries_; }
  const OptionEntry* find(const std::string& name) const;

 private:
  void push(const std::string& name, OptionRef ref, std::string doc, Bounds b);
  std::string prefix_;
  std::vector<OptionEntry> entries_;
};

// The table of a struct's options (its declare_options), pointing into `options`.
template <typename T>
OptionTable option_table(T* options) {
  OptionTable table;
  declare_options(table, *options);
  return table;
}

// check_bounds on a copy of `options` (a table points into a struct it may write).
template <typename T>
void check_declared(const T& options, const std::string& source) {
  T copy = options;
  check_bounds(option_table(&copy), source);
}

// An option's value as text, as `--set` takes it and `omninav options` prints it: numbers in
// full precision, "true"/"false", "none" for an unset optional, lists comma-separated.
std::string value_text(const OptionRef& ref);

// Throws InputError "<source>: <name>: must be > 0 (got -1)" for the first option outside its
// bounds.
void check_bounds(const OptionTable& table, const std::string& source);

// One setting of an option by a user, and where it came from ("--set", "opts.yaml:3").
struct Setting {
  std::string name;
  std::string text;  // value_text's forms; "inf"/"-inf" for numbers
  std::string source;
};

// `--set name=value` as a Setting; InputError naming `source` without a '='.
Setting parse_setting(const std::string& assignment, const std::string& source);

// An options file: a YAML map whose keys are the options' names, nested maps for nested names
// (`pipeline: {decision: {range_m: 3}}` or `pipeline.decision.range_m: 3`), lists as YAML
// sequences; each value a Setting whose source is the file and line.
std::vector<Setting> read_options_file(const std::filesystem::path& file);

// Sets each setting in order (a later one wins); InputError naming the setting's source and the
// option for an unknown name or a text that is not a value of its type. Bounds are not checked
// here: the options' check() does it once, after every setting.
void apply_settings(const OptionTable& table, const std::vector<Setting>& settings);

// Every option as a nested JSON object (run.json's echo): numbers, booleans, names, lists; an
// unset optional is null.
nlohmann::json options_json(const OptionTable& table);

// Every option, one per line: name, type, default (the table's current value), bounds, doc.
std::string options_listing(const OptionTable& table);

}  // namespace omninav

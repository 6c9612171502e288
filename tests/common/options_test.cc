#include "common/options.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"

namespace omninav {
namespace {

// A small options struct of every kind of field, declared as the modules declare theirs.
enum class Mode { kFast, kSlow };
std::string to_string(Mode m) {
  return m == Mode::kFast ? "fast" : "slow";
}

struct ToyInner {
  double gain = 0.5;
  int count = 3;
};
void declare_options(OptionTable& t, ToyInner& o) {
  t.add("gain", &o.gain, "inner gain", Bounds::in(0, 1));
  t.add("count", &o.count, "inner count");
}

struct Toy {
  double range_m = 2.0;
  int tries = 4;
  bool verbose = false;
  std::string label = "toy";
  std::optional<double> limit_deg;
  std::vector<double> cells_deg = {0.0, 3.0};
  std::vector<std::string> rules = {"a", "b"};
  Mode mode = Mode::kFast;
  ToyInner inner;
};
void declare_options(OptionTable& t, Toy& o) {
  t.add("range_m", &o.range_m, "range in metres", Bounds::greater(0));
  t.add("tries", &o.tries, "attempts", Bounds::at_least(1));
  t.add("verbose", &o.verbose, "say more");
  t.add("label", &o.label, "a name");
  t.add("limit_deg", &o.limit_deg, "a limit; none: no limit", Bounds::between(0, 360));
  t.add("cells_deg", &o.cells_deg, "cell sizes", Bounds::in(0, 90));
  t.add("rules", &o.rules, "rules in order");
  t.add_named(
      "mode", &o.mode, {Mode::kFast, Mode::kSlow}, [](Mode m) { return to_string(m); }, "how");
  t.nest("inner", &o.inner);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void set(const OptionTable& table, const std::string& name, const std::string& text) {
  apply_settings(table, {{name, text, "--set"}});
}

TEST(OptionTable, NamesNestedOptionsWithADot) {
  Toy toy;
  const OptionTable table = option_table(&toy);
  std::vector<std::string> names;
  for (const OptionEntry& e : table.entries()) names.push_back(e.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"range_m", "tries", "verbose", "label", "limit_deg",
                                      "cells_deg", "rules", "mode", "inner.gain", "inner.count"}));
  ASSERT_NE(table.find("inner.gain"), nullptr);
  EXPECT_EQ(table.find("inner.gain")->doc, "inner gain");
  EXPECT_EQ(table.find("gain"), nullptr);
  EXPECT_EQ(table.find("range_m")->type(), "number");
  EXPECT_EQ(table.find("tries")->type(), "integer");
  EXPECT_EQ(table.find("verbose")->type(), "bool");
  EXPECT_EQ(table.find("label")->type(), "text");
  EXPECT_EQ(table.find("limit_deg")->type(), "number or none");
  EXPECT_EQ(table.find("cells_deg")->type(), "numbers");
  EXPECT_EQ(table.find("rules")->type(), "names");
  EXPECT_EQ(table.find("mode")->type(), "name");
}

TEST(OptionTable, SetsEveryType) {
  Toy toy;
  const OptionTable table = option_table(&toy);
  set(table, "range_m", "3.5");
  EXPECT_EQ(toy.range_m, 3.5);
  set(table, "range_m", "inf");
  EXPECT_EQ(toy.range_m, std::numeric_limits<double>::infinity());
  set(table, "range_m", "-inf");
  EXPECT_EQ(toy.range_m, -std::numeric_limits<double>::infinity());
  set(table, "range_m", "1e-3");
  EXPECT_EQ(toy.range_m, 1e-3);
  set(table, "tries", "-7");
  EXPECT_EQ(toy.tries, -7);  // bounds are the check's business, not the setting's
  set(table, "verbose", "true");
  EXPECT_TRUE(toy.verbose);
  set(table, "verbose", "false");
  EXPECT_FALSE(toy.verbose);
  set(table, "label", "two words");
  EXPECT_EQ(toy.label, "two words");
  set(table, "label", "");
  EXPECT_EQ(toy.label, "");
  set(table, "limit_deg", "12.5");
  EXPECT_EQ(toy.limit_deg, 12.5);
  set(table, "limit_deg", "none");
  EXPECT_FALSE(toy.limit_deg.has_value());
  set(table, "limit_deg", "inf");
  EXPECT_EQ(toy.limit_deg, std::numeric_limits<double>::infinity());
  set(table, "cells_deg", "1,2.5,90");
  EXPECT_EQ(toy.cells_deg, (std::vector<double>{1.0, 2.5, 90.0}));
  set(table, "cells_deg", "");
  EXPECT_TRUE(toy.cells_deg.empty());
  set(table, "rules", "x,y,z");
  EXPECT_EQ(toy.rules, (std::vector<std::string>{"x", "y", "z"}));
  set(table, "rules", "");
  EXPECT_TRUE(toy.rules.empty());
  set(table, "mode", "slow");
  EXPECT_EQ(toy.mode, Mode::kSlow);
  set(table, "inner.gain", "0.25");
  EXPECT_EQ(toy.inner.gain, 0.25);
  set(table, "inner.count", "9");
  EXPECT_EQ(toy.inner.count, 9);
}

TEST(OptionTable, LaterSettingsWin) {
  Toy toy;
  const OptionTable table = option_table(&toy);
  apply_settings(table, {{"tries", "5", "a.yaml:1"}, {"tries", "6", "--set"}});
  EXPECT_EQ(toy.tries, 6);
}

TEST(OptionTable, RefusesUnknownNamesAndBadTextNamingTheOption) {
  Toy toy;
  const OptionTable table = option_table(&toy);
  EXPECT_EQ(message_of([&] { set(table, "rang_m", "3"); }),
            "--set: rang_m: no such option (omninav options)");
  EXPECT_EQ(message_of([&] { set(table, "inner", "3"); }),
            "--set: inner: no such option (omninav options)");
  EXPECT_EQ(message_of([&] { set(table, "range_m", "3m"); }),
            "--set: range_m: expected a value of type number, got '3m'");
  EXPECT_EQ(message_of([&] { set(table, "range_m", "nan"); }),
            "--set: range_m: expected a value of type number, got 'nan'");
  EXPECT_EQ(message_of([&] { set(table, "range_m", ""); }),
            "--set: range_m: expected a value of type number, got ''");
  EXPECT_EQ(message_of([&] { set(table, "tries", "2.5"); }),
            "--set: tries: expected a value of type integer, got '2.5'");
  EXPECT_EQ(message_of([&] { set(table, "tries", "99999999999"); }),
            "--set: tries: expected a value of type integer, got '99999999999'");
  EXPECT_EQ(message_of([&] { set(table, "verbose", "yes"); }),
            "--set: verbose: expected a value of type bool, got 'yes'");
  EXPECT_EQ(message_of([&] { set(table, "limit_deg", "never"); }),
            "--set: limit_deg: expected a value of type number or none, got 'never'");
  EXPECT_EQ(message_of([&] { set(table, "cells_deg", "1,x"); }),
            "--set: cells_deg: expected a value of type numbers, got '1,x'");
  EXPECT_EQ(message_of([&] { set(table, "cells_deg", "1,"); }),
            "--set: cells_deg: expected a value of type numbers, got '1,'");
  EXPECT_EQ(message_of([&] { set(table, "mode", "medium"); }),
            "--set: mode: expected one of fast, slow, got 'medium'");
  // A refused text leaves the option as it was.
  EXPECT_EQ(toy.range_m, 2.0);
  EXPECT_EQ(toy.tries, 4);
  EXPECT_EQ(toy.cells_deg, (std::vector<double>{0.0, 3.0}));
  EXPECT_EQ(toy.mode, Mode::kFast);
}

TEST(OptionTable, ParsesAssignments) {
  const Setting s = parse_setting("inner.gain=0.5", "--set");
  EXPECT_EQ(s.name, "inner.gain");
  EXPECT_EQ(s.text, "0.5");
  EXPECT_EQ(s.source, "--set");
  EXPECT_EQ(parse_setting("label=a=b", "--set").text, "a=b");
  EXPECT_EQ(parse_setting("label=", "--set").text, "");
  EXPECT_EQ(message_of([] { parse_setting("range_m", "--set"); }),
            "--set: expected NAME=VALUE, got 'range_m'");
  EXPECT_EQ(message_of([] { parse_setting("=3", "--set"); }),
            "--set: expected NAME=VALUE, got '=3'");
}

TEST(OptionTable, ChecksBoundsNamingTheOptionAndTheValue) {
  Toy toy;
  EXPECT_NO_THROW(check_declared(toy, "toy options"));  // an unset optional is not checked
  const OptionTable table = option_table(&toy);
  toy.range_m = -1;
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: range_m: must be > 0 (got -1)");
  toy.range_m = 0;
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: range_m: must be > 0 (got 0)");
  toy.range_m = std::nan("");
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: range_m: must be a finite number > 0 (got nan)");
  // No option means anything by an infinity (--set leg_length_m=inf passed "> 0").
  toy.range_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: range_m: must be a finite number > 0 (got inf)");
  toy.range_m = 2.0;
  toy.tries = 0;
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: tries: must be >= 1 (got 0)");
  toy.tries = 1;
  toy.limit_deg = 360.0;
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: limit_deg: must be in (0, 360) (got 360)");
  toy.limit_deg = 359.5;
  toy.cells_deg = {1.0, 100.0};
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: cells_deg: must be in [0, 90] (got 100)");
  toy.cells_deg = {};
  toy.inner.gain = 2.0;
  EXPECT_EQ(message_of([&] { check_bounds(table, "toy options"); }),
            "toy options: inner.gain: must be in [0, 1] (got 2)");
  // check_declared checks a copy, the struct itself is untouched (and may be const).
  const Toy bad = toy;
  EXPECT_EQ(message_of([&] { check_declared(bad, "toy options"); }),
            "toy options: inner.gain: must be in [0, 1] (got 2)");
  try {
    check_declared(bad, "toy options");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "toy options");
    EXPECT_EQ(e.field(), "inner.gain");
    EXPECT_EQ(e.problem(), "must be in [0, 1] (got 2)");
  }
}

TEST(Bounds, TextAndNaN) {
  EXPECT_EQ(Bounds::greater(0).text(), "> 0");
  EXPECT_EQ(Bounds::at_least(8).text(), ">= 8");
  EXPECT_EQ(Bounds::in(0, 90).text(), "in [0, 90]");
  EXPECT_EQ(Bounds::above_to(0, 0.5).text(), "in (0, 0.5]");
  EXPECT_EQ(Bounds::from_below(0, 90).text(), "in [0, 90)");
  EXPECT_EQ(Bounds::between(-1, 1).text(), "in (-1, 1)");
  EXPECT_EQ(Bounds{}.text(), "");
  EXPECT_TRUE(Bounds::above_to(0, 90).holds(90));
  EXPECT_FALSE(Bounds::above_to(0, 90).holds(0));
  EXPECT_TRUE(Bounds::from_below(0, 90).holds(0));
  EXPECT_FALSE(Bounds::from_below(0, 90).holds(90));
  const double nan = std::nan("");
  EXPECT_FALSE(Bounds::greater(0).holds(nan));
  EXPECT_FALSE(Bounds::in(0, 1).holds(nan));
  EXPECT_TRUE(Bounds{}.holds(nan));  // unbounded
}

TEST(OptionTable, ValueTextReadsBack) {
  double x = 0.0;
  OptionTable table;
  table.add("x", &x, "a number");
  const OptionEntry& entry = table.entries().front();
  const auto text_of = [&](double v) {
    x = v;
    return value_text(entry.ref);
  };
  // Plain decimals for everyday magnitudes, exponents far from them; never a throw.
  EXPECT_EQ(text_of(100.0), "100");
  EXPECT_EQ(text_of(1000.0), "1000");
  EXPECT_EQ(text_of(0.004), "0.004");
  EXPECT_EQ(text_of(1.25), "1.25");
  EXPECT_EQ(text_of(-0.5), "-0.5");
  EXPECT_EQ(text_of(0.0), "0");
  EXPECT_EQ(text_of(1e-5), "1e-05");
  EXPECT_EQ(text_of(1e300), "1e+300");
  EXPECT_EQ(text_of(std::numeric_limits<double>::infinity()), "inf");
  for (double v : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-7, 1e15, 123456789.125,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                   std::numeric_limits<double>::min(), -std::numeric_limits<double>::infinity()}) {
    const std::string text = text_of(v);
    x = 0.0;
    set(table, "x", text);
    EXPECT_EQ(x, v) << text;
  }
  Toy toy;
  const OptionTable toy_table = option_table(&toy);
  EXPECT_EQ(value_text(toy_table.find("verbose")->ref), "false");
  EXPECT_EQ(value_text(toy_table.find("limit_deg")->ref), "none");
  EXPECT_EQ(value_text(toy_table.find("cells_deg")->ref), "0,3");
  EXPECT_EQ(value_text(toy_table.find("rules")->ref), "a,b");
  EXPECT_EQ(value_text(toy_table.find("mode")->ref), "fast");
}

TEST(OptionTable, JsonNestsByName) {
  Toy toy;
  const OptionTable table = option_table(&toy);
  EXPECT_EQ(options_json(table), nlohmann::json::parse(R"({
    "range_m": 2.0, "tries": 4, "verbose": false, "label": "toy", "limit_deg": null,
    "cells_deg": [0.0, 3.0], "rules": ["a", "b"], "mode": "fast",
    "inner": {"gain": 0.5, "count": 3}})"));
  toy.limit_deg = 10.0;
  toy.mode = Mode::kSlow;
  const nlohmann::json j = options_json(table);
  EXPECT_EQ(j["limit_deg"], 10.0);
  EXPECT_EQ(j["mode"], "slow");
}

TEST(OptionTable, ListingShowsNameTypeDefaultBoundsAndDoc) {
  Toy toy;
  const std::string listing = options_listing(option_table(&toy));
  for (const char* expected : {
           "range_m (number) = 2  [> 0]\n    range in metres\n",
           "tries (integer) = 4  [>= 1]\n    attempts\n",
           "verbose (bool) = false\n    say more\n",
           "limit_deg (number or none) = none  [in (0, 360)]\n    a limit; none: no limit\n",
           "cells_deg (numbers) = 0,3  [in [0, 90]]\n    cell sizes\n",
           "mode (name) = fast  [fast|slow]\n    how\n",
           "inner.gain (number) = 0.5  [in [0, 1]]\n    inner gain\n",
           "inner.count (integer) = 3\n    inner count\n",
       }) {
    EXPECT_NE(listing.find(expected), std::string::npos) << expected << "\nin:\n" << listing;
  }
}

class OptionsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("omninav_options_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& text) {
    const std::filesystem::path file = dir_ / "opts.yaml";
    std::ofstream(file) << text;
    return file;
  }
  std::filesystem::path dir_;
};

TEST_F(OptionsFile, SetsNestedMapsAndDottedKeys) {
  const auto file = write(
      "range_m: 3\n"
      "inner:\n"
      "  gain: 0.25\n"
      "inner.count: 9\n"
      "cells_deg: [1, 2.5]\n"
      "rules: [x, y]\n"
      "mode: slow\n"
      "verbose: true\n"
      "label: hello\n"
      "limit_deg: none\n");
  const std::vector<Setting> settings = read_options_file(file);
  ASSERT_EQ(settings.size(), 9u);
  EXPECT_EQ(settings[1].name, "inner.gain");
  EXPECT_EQ(settings[1].source, file.string() + ":3");
  EXPECT_EQ(settings[2].name, "inner.count");
  EXPECT_EQ(settings[3].text, "1,2.5");
  Toy toy;
  toy.limit_deg = 5.0;
  apply_settings(option_table(&toy), settings);
  EXPECT_EQ(toy.range_m, 3.0);
  EXPECT_EQ(toy.inner.gain, 0.25);
  EXPECT_EQ(toy.inner.count, 9);
  EXPECT_EQ(toy.cells_deg, (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(toy.rules, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(toy.mode, Mode::kSlow);
  EXPECT_TRUE(toy.verbose);
  EXPECT_EQ(toy.label, "hello");
  EXPECT_FALSE(toy.limit_deg.has_value());
}

TEST_F(OptionsFile, RefusesUnknownKeysAndBadValuesAtTheirLine) {
  Toy toy;
  const OptionTable table = option_table(&toy);
  auto file = write("range_m: 3\ninner:\n  gain: 0.25\n  bogus: 1\n");
  EXPECT_EQ(message_of([&] { apply_settings(table, read_options_file(file)); }),
            file.string() + ":4: inner.bogus: no such option (omninav options)");
  file = write("range_m: 3\ntries: many\n");
  EXPECT_EQ(message_of([&] { apply_settings(table, read_options_file(file)); }),
            file.string() + ":2: tries: expected a value of type integer, got 'many'");
  // A nested list is no value (it once read as an empty list).
  file = write("cells_deg: [[1, 2]]\n");
  EXPECT_EQ(message_of([&] { read_options_file(file); }),
            file.string() + ":1: cells_deg: expected a value");
  file = write("label:\n");
  EXPECT_EQ(message_of([&] { read_options_file(file); }),
            file.string() + ":1: label: expected a value");
  // The file itself: a YAML map.
  file = write("- range_m\n");
  EXPECT_NE(message_of([&] { read_options_file(file); }).find("must be a YAML map"),
            std::string::npos);
}

}  // namespace
}  // namespace omninav

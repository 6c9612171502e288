#include "common/yaml_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_write.h"
#include "common/error.h"

namespace omninav {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlField, ReportsLinesOfNestedFields) {
  const YamlField root = load_yaml_string("a: 1\nb:\n  c: [1, 2]\n  d: x\n", "f.yaml");
  EXPECT_EQ(root["b"]["c"].line(), 3);
  EXPECT_EQ(message_of([&] { root["b"]["d"].as_double(); }),
            "f.yaml:4: b.d: expected a finite number, got 'x'");
  EXPECT_EQ(message_of([&] { root["b"]["c"].as_vec3(); }),
            "f.yaml:3: b.c: expected [x, y, z], got a list");
  EXPECT_EQ(message_of([&] { root.check_keys({"a"}); }), "f.yaml:2: b: unknown key (allowed: a)");
  EXPECT_EQ(message_of([&] {
              root.check_keys({"a", "b", "e"});
            }),
            "f.yaml:1: e: missing required key");
  EXPECT_EQ(message_of([&] { root["a"].require(false, "nope"); }), "f.yaml:1: a: nope");
}

TEST(YamlField, NumbersAreStrict) {
  const YamlField root = load_yaml_string("a: 1.5x\nb: -1\nc: 2.5\nd: .inf\n", "f.yaml");
  EXPECT_NE(message_of([&] { root["a"].as_double(); }).find("expected a finite number"),
            std::string::npos);
  EXPECT_NE(message_of([&] { root["b"].as_positive(); }).find("must be > 0"), std::string::npos);
  EXPECT_NE(message_of([&] { root["c"].as_int(); }).find("expected an integer"), std::string::npos);
  EXPECT_NE(message_of([&] { root["d"].as_double(); }).find("expected a finite number"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(root["c"].as_double(), 2.5);
}

TEST(AtomicWrite, LeavesNothingBehindOnFailure) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("omninav_atomic_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.txt";
  EXPECT_THROW(write_file_atomically(target,
                                     [](const fs::path& tmp) {
                                       std::ofstream(tmp) << "partial";
                                       return false;
                                     }),
               InputError);
  EXPECT_TRUE(fs::is_empty(dir));
  write_text_atomically(target, "done\n");
  std::ifstream in(target);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "done");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_THROW(write_text_atomically(dir / "missing" / "x.txt", "x"), InputError);
  // The rename fails (the target is a directory holding a file): the message says why, not
  // "Success" (the error code was once cleared before it was printed), and no temporary is left.
  fs::create_directories(dir / "taken");
  std::ofstream(dir / "taken" / "f") << "x";
  try {
    write_text_atomically(dir / "taken", "x");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot write file: "), std::string::npos) << what;
    EXPECT_EQ(what.find("Success"), std::string::npos) << what;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omninav

namespace omninav {
namespace {
TEST(YamlField, ComplexKeysAreInputErrors) {
  const YamlField root = load_yaml_string("? [a, b]\n: 1\n", "k.yaml");
  try {
    root.check_keys({"a"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k.yaml:1"), std::string::npos) << e.what();
  }
}
}  // namespace
}  // namespace omninav

#include "common/yaml_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_write.h"
#include "common/error.h"
#include "common/text_parse.h"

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

namespace omninav {
namespace {

// yaml-cpp keeps both entries of a repeated key and answers with the first: an override further
// down a file would silently lose. Refused wherever it occurs, with both lines.
TEST(YamlField, KeyGivenTwiceIsRefused) {
  EXPECT_EQ(message_of([] { load_yaml_string("a: 1\nb: 2\na: 3\n", "d.yaml"); }),
            "d.yaml:3: a: key given twice (first at line 1)");
  EXPECT_EQ(message_of([] { load_yaml_string("m:\n  r: 0.25\n  s: 1\n  r: 0.3\n", "d.yaml"); }),
            "d.yaml:4: m.r: key given twice (first at line 2)");
  EXPECT_EQ(message_of([] { load_yaml_string("l:\n  - {x: 1, x: 2}\n", "d.yaml"); }),
            "d.yaml:2: l[0].x: key given twice (first at line 2)");
  EXPECT_EQ(load_yaml_string("l:\n  - {x: 1}\n  - {x: 2}\n", "d.yaml")["l"].size(), 2u);
}

// Text a user writes is UTF-8 without NUL bytes: a NUL once cut a scalar in two silently, and a
// stray byte in a world's name reached the JSON writer as an internal error.
TEST(PlainText, NulBytesAndBrokenUtf8AreRefusedWithTheirLine) {
  EXPECT_EQ(message_of([] { load_yaml_string(std::string("a: 1\nb: x\0y\n", 11), "t.yaml"); }),
            "t.yaml:2: contains a NUL byte: not a text file");
  for (const char* bad : {"\xff", "\xc3", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80",
                          "\xf4\x90\x80\x80", "\xf8\x88\x80\x80\x80", "\x80"}) {
    SCOPED_TRACE(::testing::PrintToString(std::string(bad)));
    EXPECT_EQ(message_of([&] { check_plain_text("ok\nname: x" + std::string(bad) + "\n", "t"); }),
              "t:2: not UTF-8 text");
  }
  // Real UTF-8 (two, three and four bytes) is text.
  EXPECT_NO_THROW(check_plain_text("name: Café ☃ 𝄞 über\n", "t"));
  EXPECT_EQ(load_yaml_string("name: Café ☃\n", "t")["name"].as_string(), "Café ☃");
}

// A batch of outputs lands all or nothing: a failure on its second file leaves the first
// target as the previous run wrote it, and no temporary behind.
TEST(OutputBatch, AllOrNothing) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("omninav_batch_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto read = [](const fs::path& f) {
    std::ifstream in(f);
    std::string s;
    std::getline(in, s);
    return s;
  };
  write_text_atomically(dir / "a.txt", "old a");
  write_text_atomically(dir / "stale.txt", "old stale");
  {
    OutputBatch batch;
    batch.add_text(dir / "a.txt", "new a");
    EXPECT_THROW(batch.add(dir / "b.txt",
                           [](const fs::path& tmp) {
                             std::ofstream(tmp) << "partial";
                             return false;
                           }),
                 InputError);
  }
  EXPECT_EQ(read(dir / "a.txt"), "old a");
  EXPECT_FALSE(fs::exists(dir / "b.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  {
    OutputBatch batch;
    batch.add_text(dir / "a.txt", "new a");
    batch.add_text(dir / "b.txt", "new b");
    batch.remove_stale(dir / "stale.txt");
    EXPECT_EQ(read(dir / "a.txt"), "old a");  // nothing lands before commit()
    batch.commit();
  }
  EXPECT_EQ(read(dir / "a.txt"), "new a");
  EXPECT_EQ(read(dir / "b.txt"), "new b");
  EXPECT_FALSE(fs::exists(dir / "stale.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

// An alias is refused before any node is built: nine nested levels of ten aliases (the
// "billion laughs", reliability case D01) hung every walk over the tree.
TEST(YamlUtil, AliasesAreRefusedAtOnce) {
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    laughs += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", " : "") + prev;
    laughs += "]\n";
  }
  std::string what;
  try {
    load_yaml_string(laughs, "laughs.yaml");
  } catch (const InputError& e) {
    what = e.what();
  }
  EXPECT_EQ(what, "laughs.yaml:2: YAML aliases (*name) are not accepted: write the value out");
  // An anchor alone is harmless.
  EXPECT_NO_THROW(load_yaml_string("a: &x 1\nb: 2\n", "anchor.yaml"));
}

// A second document (reliability case D22: it held max_stops: -5) is refused, not ignored; so is
// a NUL in a double-quoted value (D11), which would cut every message and file name made of it.
TEST(YamlUtil, SecondDocumentsAndNulsAreRefused) {
  const auto error_of = [](const std::string& text) {
    try {
      load_yaml_string(text, "d.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("a: 1\n---\nmax_stops: -5\n"),
            "d.yaml:2: a second YAML document (---) is not accepted");
  EXPECT_EQ(error_of("a: 1\nname: \"x\\0y\"\n"), "d.yaml:2: a NUL character in a value");
  EXPECT_EQ(error_of("a: 1\n"), "");
}

}  // namespace
}  // namespace omninav

#include "common/text_parse.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>

#include "common/error.h"

namespace omninav {
namespace {

TEST(ParseNumbers, AcceptsCommasAndBlanks) {
  const auto v = parse_numbers(" 1.5, -2,3e-2 ", 3);
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ((*v)[0], 1.5);
  EXPECT_DOUBLE_EQ((*v)[1], -2.0);
  EXPECT_DOUBLE_EQ((*v)[2], 0.03);
  const auto w = parse_numbers("+4 5", 2);
  ASSERT_TRUE(w.has_value());
  EXPECT_DOUBLE_EQ((*w)[0], 4.0);
}

TEST(ParseNumbers, RejectsWrongCountAndGarbage) {
  EXPECT_FALSE(parse_numbers("1,2", 3).has_value());
  EXPECT_FALSE(parse_numbers("1,2,3,4", 3).has_value());
  EXPECT_FALSE(parse_numbers("1,x,3", 3).has_value());
  EXPECT_FALSE(parse_numbers("1,2,", 2).has_value());
  EXPECT_FALSE(parse_numbers("1;2", 2).has_value());
  EXPECT_FALSE(parse_numbers("nan,1", 2).has_value());
  EXPECT_FALSE(parse_numbers("", 1).has_value());
}

// Reliability case D11: a world's name with a newline, a comma or a quote broke eval.csv's rows.
TEST(CsvField, QuotesWhatWouldBreakARow) {
  EXPECT_EQ(csv_field("gen_0001_S"), "gen_0001_S");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field(""), "");
}

// Reliability case D10: a world named ../../escaped or /abs/path made eval write outside --out.
TEST(SafeFileName, NeverLeavesTheFolder) {
  EXPECT_EQ(safe_file_name("gen_0001_S.yaml"), "gen_0001_S.yaml");
  EXPECT_EQ(safe_file_name("../../escaped"), "___.._escaped");
  EXPECT_EQ(safe_file_name("/tmp/abs"), "_tmp_abs");
  EXPECT_EQ(safe_file_name(".."), "__");
  EXPECT_EQ(safe_file_name(".hidden"), "_hidden");
  EXPECT_EQ(safe_file_name(""), "_");
  EXPECT_EQ(safe_file_name(std::string("a\0b c", 5)), "a_b_c");
  for (const std::string name : {"../../escaped", "/tmp/abs", "..", "a/b/../../.."}) {
    const std::filesystem::path p = std::filesystem::path("out") / safe_file_name(name);
    EXPECT_EQ(p.parent_path(), "out") << name;
    EXPECT_NE(p.filename().string().front(), '.') << name;
  }
}

// A FIFO would block the open until something writes (the audit's `camera info --calib f.yaml` and
// `worlds check f.yaml` hung); a link to itself is no file. Both are a one-line error naming it.
TEST(ReadTextFile, FifoAndLinkLoopAreErrorsNamingTheFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("omninav_text_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path fifo = dir / "f.yaml", loop = dir / "l.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(loop, loop);
  for (const auto& [file, needle] :
       {std::pair{fifo, "not a regular file"}, {loop, "Too many levels of symbolic links"}}) {
    try {
      read_text_file(file);
      ADD_FAILURE() << file << " was read";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(file.string(), 0), 0u) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omninav

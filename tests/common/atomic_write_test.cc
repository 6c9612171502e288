#include "common/atomic_write.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

size_t entries(const fs::path& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

class OutputCommit : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omninav_commit_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// An earlier run whose second file became a directory: the commit refuses before touching any
// file, so the folder keeps the earlier run whole (it ended with the new first file beside the
// earlier rest).
TEST_F(OutputCommit, ADirectoryWhereAFileGoesLeavesTheEarlierRunWhole) {
  write_text_atomically(dir_ / "run.json", "old run");
  fs::create_directories(dir_ / "topview.svg");
  write_text_atomically(dir_ / "z_last.txt", "old last");
  {
    OutputBatch batch;
    batch.add_text(dir_ / "run.json", "new run");
    batch.add_text(dir_ / "topview.svg", "new svg");
    batch.add_text(dir_ / "z_last.txt", "new last");
    try {
      batch.commit();
      FAIL() << "committed over a directory";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("topview.svg: cannot write file: it is a directory"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(read(dir_ / "run.json"), "old run");
  EXPECT_EQ(read(dir_ / "z_last.txt"), "old last");
  EXPECT_TRUE(fs::is_directory(dir_ / "topview.svg"));
  EXPECT_EQ(entries(dir_), 3u);  // no temporary, no backup
}

// Replacing an earlier run: the new files land and no backup stays.
TEST_F(OutputCommit, ReplacesTheEarlierFilesAndLeavesNoBackup) {
  write_text_atomically(dir_ / "a.txt", "old a");
  OutputBatch batch;
  batch.add_text(dir_ / "a.txt", "new a");
  batch.add_text(dir_ / "b.txt", "new b");
  batch.commit();
  EXPECT_EQ(read(dir_ / "a.txt"), "new a");
  EXPECT_EQ(read(dir_ / "b.txt"), "new b");
  EXPECT_EQ(entries(dir_), 2u);
}

// Directories made for a batch are removed with it unless it commits (`worlds generate --clutter
// 21 --out newdir` left newdir/ behind).
TEST_F(OutputCommit, DirectoriesMadeGoWithAFailedBatch) {
  const fs::path deep = dir_ / "new" / "deeper";
  {
    OutputBatch batch;
    batch.make_directories(deep);
    batch.add_text(deep / "x.txt", "x");
    EXPECT_TRUE(fs::is_directory(deep));
  }  // never committed
  EXPECT_FALSE(fs::exists(dir_ / "new"));
  {
    OutputBatch batch;
    batch.make_directories(deep);
    batch.add_text(deep / "x.txt", "x");
    batch.commit();
  }
  EXPECT_EQ(read(deep / "x.txt"), "x");
  // A directory that was there already is not removed by a failed batch.
  {
    OutputBatch batch;
    batch.make_directories(deep);
  }
  EXPECT_TRUE(fs::is_directory(deep));
  // A file where the directory goes is an error naming it.
  write_text_atomically(dir_ / "file", "f");
  OutputBatch batch;
  EXPECT_THROW(batch.make_directories(dir_ / "file" / "sub"), InputError);
}

// Killed by a signal mid-write: the handlers remove the temporaries and the new directories, and
// the process still dies of the signal. Each case in a child process (a death test).
TEST_F(OutputCommit, ASignalLeavesNoTemporaryOrNewDirectory) {
  // Fork only: the child keeps dir_ (a re-executed one ran a SetUp of its own, leaving its folder).
  GTEST_FLAG_SET(death_test_style, "fast");
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const fs::path out = dir_ / ("out_" + std::to_string(signal_number));
    EXPECT_EXIT(
        {
          remove_outputs_on_signals();
          OutputBatch batch;
          batch.make_directories(out / "runs");
          batch.add_text(out / "runs" / "run.json", "half");
          batch.add_text(out / "eval.md", "half");
          std::raise(signal_number);
        },
        ::testing::KilledBySignal(signal_number), "");
    EXPECT_FALSE(fs::exists(out)) << signal_number;
  }
  EXPECT_EQ(entries(dir_), 0u);
}

}  // namespace
}  // namespace omninav

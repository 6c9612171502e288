#include "report/run_outputs.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <opencv2/core.hpp>

#include "common/error.h"

namespace omninav::report {
namespace {

namespace fs = std::filesystem;

// Files may grow to `bytes` while it lives: writes beyond fail as on a full disk (EFBIG, with
// SIGXFSZ ignored), without root or a small filesystem.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = old_;
    small.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &small);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit old_{};
  void (*previous_)(int) = nullptr;
};

// A PNG that does not fit on the disk is an error naming it, and nothing is left: the target is
// neither created nor emptied (cv::imwrite missed the short write and reported an empty file as
// written), and no temporary stays.
TEST(RunOutputs, PngOnAFullDiskIsAnErrorAndLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("omninav_png_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 256);  // incompressible: some 300 kB of PNG
  const fs::path target = dir / "image.png";
  {
    OutputBatch first;
    add_png(first, target, cv::Mat(8, 8, CV_8UC1, cv::Scalar(7)));
    first.commit();
  }
  const auto before = fs::file_size(target);
  {
    const FileSizeLimit limit(16 * 1024);
    OutputBatch batch;
    try {
      add_png(batch, target, noise);
      FAIL() << "a PNG beyond the disk's room was written";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("image.png"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(fs::file_size(target), before);  // the earlier file untouched
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  {
    OutputBatch batch;  // with room, the same image is written whole
    add_png(batch, target, noise);
    batch.commit();
  }
  EXPECT_GT(fs::file_size(target), 16u * 1024);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omninav::report

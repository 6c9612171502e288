#include "camera/image.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"

namespace omninav {
namespace {

namespace fs = std::filesystem;

std::string encoded(const cv::Mat& image, const std::string& ext) {
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

cv::Mat gradient(int type) {
  cv::Mat m(48, 64, type);
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) {
      if (type == CV_8UC1) m.at<uchar>(r, c) = static_cast<uchar>(3 * r + c);
      if (type == CV_16UC1) m.at<uint16_t>(r, c) = static_cast<uint16_t>(1000 * r + 7 * c);
      if (type == CV_8UC3) m.at<cv::Vec3b>(r, c) = cv::Vec3b(r, c, 100);
    }
  }
  return m;
}

class ImageFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omninav_image_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  std::string error_of(const fs::path& file) const {
    try {
      read_grey_image(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

// Every prefix of a PNG is refused by omninav before libpng sees it (libpng printed its own
// "libpng error: Read Error" line on stderr, and a PNG header alone was "cannot decode").
TEST_F(ImageFile, EveryTruncatedPngIsNamedAsSuch) {
  const std::string png = encoded(gradient(CV_8UC1), ".png");
  ASSERT_EQ(image_bytes_problem(png), "");
  for (size_t n = 1; n < png.size(); ++n) {
    const std::string problem = image_bytes_problem(png.substr(0, n));
    if (n < 8) continue;  // not even the signature: the decoder's "cannot decode"
    EXPECT_EQ(problem.rfind("truncated PNG", 0), 0u) << n << ": " << problem;
  }
  const fs::path header_only = write("header.png", png.substr(0, 8));
  EXPECT_EQ(error_of(header_only),
            header_only.string() + ": truncated PNG (it ends before its IEND chunk)");
}

TEST_F(ImageFile, DamagedPngChunkIsACrcError) {
  std::string png = encoded(gradient(CV_8UC1), ".png");
  const size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  png[idat + 10] = static_cast<char>(png[idat + 10] ^ 0x40);
  EXPECT_EQ(image_bytes_problem(png), "damaged PNG (the CRC of its 'IDAT' chunk does not match)");
}

// A PNG whose compressed image data is damaged under a valid CRC (reliability case D18): told in
// one line by omninav, not by libpng's "IDAT: invalid block type" on stderr first.
TEST_F(ImageFile, DamagedPngDataUnderAValidCrcIsNamed) {
  std::string png = encoded(gradient(CV_8UC1), ".png");
  const size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  const auto u32 = [&](size_t at) {
    return (uint32_t(uint8_t(png[at])) << 24) | (uint32_t(uint8_t(png[at + 1])) << 16) |
           (uint32_t(uint8_t(png[at + 2])) << 8) | uint32_t(uint8_t(png[at + 3]));
  };
  const uint32_t length = u32(idat - 4);
  png[idat + 6] = static_cast<char>(png[idat + 6] | 0x06);  // the first block's type: 3, invalid
  const uLong crc =
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(&png[idat]), length + 4);
  for (int k = 0; k < 4; ++k) png[idat + 4 + length + k] = static_cast<char>(crc >> (24 - 8 * k));
  EXPECT_EQ(image_bytes_problem(png),
            "damaged PNG (its image data does not inflate: invalid block type)");
  ::testing::internal::CaptureStderr();
  const fs::path file = write("bad_zlib.png", png);
  EXPECT_EQ(error_of(file),
            file.string() + ": damaged PNG (its image data does not inflate: invalid block type)");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");  // nothing from libpng
}

// A chunk (length, type, data, CRC) as a PNG holds it.
std::string png_chunk(const std::string& type, const std::string& data) {
  std::string c;
  for (int k = 3; k >= 0; --k) c += static_cast<char>(data.size() >> (8 * k));
  c += type + data;
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(c.data() + 4),
                          static_cast<uInt>(type.size() + data.size()));
  for (int k = 3; k >= 0; --k) c += static_cast<char>(crc >> (8 * k));
  return c;
}

// What libpng itself finds (the audit of session 22: its own lines reached stderr before
// omninav's, and an IDAT with more data than the image was decoded): damage is one line, and an
// ancillary chunk's fault (a truncated colour profile) leaves the pixels read, silently.
TEST_F(ImageFile, WhatLibpngFindsIsOneLineAndAncillaryFaultsAreQuiet) {
  const cv::Mat grey = gradient(CV_8UC1);
  const std::string png = encoded(grey, ".png");
  const size_t idat = png.find("IDAT") - 4;
  // An unknown critical chunk before the image data.
  const std::string critical = png.substr(0, idat) + png_chunk("ABCD", "xyz") + png.substr(idat);
  // IHDR says one row fewer than the data holds.
  std::string shorter = png;
  shorter[8 + 8 + 7] = static_cast<char>(shorter[8 + 8 + 7] - 1);  // the height's low byte
  const uLong ihdr_crc =
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(&shorter[12]), 17);
  for (int k = 0; k < 4; ++k) shorter[29 + k] = static_cast<char>(ihdr_crc >> (24 - 8 * k));
  ::testing::internal::CaptureStderr();
  for (const auto& [name, bytes, problem] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"critical.png", critical, "damaged PNG (ABCD: unhandled critical chunk)"},
           {"shorter.png", shorter, "damaged PNG (IDAT: Too much image data)"}}) {
    const fs::path file = write(name, bytes);
    EXPECT_EQ(error_of(file), file.string() + ": " + problem);
  }
  // A colour profile too short to be one: the image reads as without it.
  const std::string profile = png.substr(0, idat) + png_chunk("iCCP", "p") + png.substr(idat);
  const cv::Mat read = read_grey_image(write("profile.png", profile));
  EXPECT_EQ(cv::norm(read, grey, cv::NORM_INF), 0.0);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");  // nothing from libpng
}

// A plain (ASCII) PGM: valid without whitespace after its last sample (OpenCV failed on it, with
// its own message on stderr; the audit of session 22), and short or out-of-range ones are one line.
TEST_F(ImageFile, PlainPgmIsReadOrRefusedInOneLine) {
  ::testing::internal::CaptureStderr();
  const cv::Mat read = read_grey_image(write("plain.pgm", "P2\n3 2\n255\n1 2 3\n4 5 6"));
  ASSERT_EQ(read.size(), cv::Size(3, 2));
  EXPECT_EQ(read.at<uchar>(1, 2), 6);
  const fs::path shorter = write("short.pgm", "P2\n3 2\n255\n1 2 3\n");
  EXPECT_EQ(error_of(shorter),
            shorter.string() + ": truncated PGM (fewer samples than its header)");
  const fs::path beyond = write("beyond.pgm", "P2\n3 2\n255\n1 2 3\n4 5 300\n");
  EXPECT_EQ(error_of(beyond), beyond.string() + ": malformed PGM (a sample beyond its maxval)");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// Another format's content under an image's name is refused before any decoder sniffs it (an HDR
// header in a .png made OpenCV try a 10.8 GB allocation; BMP, TIFF and EXR printed their own
// messages), while the content its name says is read.
TEST_F(ImageFile, ContentOfAnotherFormatThanItsNameIsRefused) {
  const std::string bmp = encoded(gradient(CV_8UC1), ".bmp");
  const std::string pgm = encoded(gradient(CV_8UC1), ".pgm");
  const std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 99999 +X 99999\n";
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"bmp.png", bmp}, {"pgm.png", pgm}, {"hdr.png", hdr}}) {
    ::testing::internal::CaptureStderr();
    const fs::path file = write(name, bytes);
    EXPECT_EQ(error_of(file),
              file.string() + ": not a PNG file (its first bytes are not PNG's signature)");
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
  const fs::path as_jpeg = write("png.jpg", encoded(gradient(CV_8UC1), ".png"));
  EXPECT_EQ(error_of(as_jpeg),
            as_jpeg.string() + ": not a JPEG file (its first bytes are not JPEG's signature)");
  EXPECT_EQ(read_grey_image(write("ok.bmp", bmp)).size(), gradient(CV_8UC1).size());
  EXPECT_EQ(read_grey_image(write("ok.pgm", pgm)).size(), gradient(CV_8UC1).size());
}

TEST_F(ImageFile, TruncatedJpegAndPgmAreRefused) {
  const std::string jpeg = encoded(gradient(CV_8UC1), ".jpg");
  EXPECT_EQ(image_bytes_problem(jpeg), "");
  EXPECT_EQ(image_bytes_problem(jpeg.substr(0, jpeg.size() / 2)),
            "truncated JPEG (no end-of-image marker)");
  const std::string pgm = encoded(gradient(CV_8UC1), ".pgm");
  EXPECT_EQ(image_bytes_problem(pgm), "");
  EXPECT_EQ(image_bytes_problem(pgm.substr(0, pgm.size() - 1)),
            "truncated PGM (fewer pixels than its header)");
  EXPECT_EQ(image_bytes_problem("P5 64 x 255\n"),
            "malformed PGM header (expected 'P5 width height maxval')");
}

// A JPEG whose scan data is damaged is refused with libjpeg's reason, not decoded with grey in
// the gap (and libjpeg's "Corrupt JPEG data" warning no longer reaches stderr).
TEST_F(ImageFile, DamagedJpegIsRefusedNotPapered) {
  const std::string jpeg = encoded(gradient(CV_8UC3), ".jpg");
  EXPECT_EQ(decode_grey_image(jpeg, "ok.jpg").type(), CV_8UC1);
  std::string damaged = jpeg;
  const size_t scan = damaged.find("\xFF\xDA");
  ASSERT_NE(scan, std::string::npos);
  // Markers inside the entropy-coded data: libjpeg skips them with a warning.
  for (size_t k = scan + 40; k < scan + 60 && k + 1 < damaged.size() - 2; k += 4) {
    damaged[k] = '\xFF';
    damaged[k + 1] = '\xC4';
  }
  ASSERT_EQ(image_bytes_problem(damaged), "");  // structurally still a JPEG
  try {
    decode_grey_image(damaged, "bad.jpg");
    ADD_FAILURE() << "a damaged JPEG was decoded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.jpg: damaged JPEG (", 0), 0u) << e.what();
  }
}

TEST_F(ImageFile, OneLineErrorsForWhatIsNotAnImage) {
  EXPECT_EQ(error_of(dir_ / "missing.png"), (dir_ / "missing.png").string() + ": no such file");
  EXPECT_EQ(error_of(write("empty.png", "")), (dir_ / "empty.png").string() + ": empty file");
  EXPECT_EQ(
      error_of(write("text.png", "hello\n")),
      (dir_ / "text.png").string() + ": not a PNG file (its first bytes are not PNG's signature)");
  EXPECT_EQ(error_of(write("text.gif", "hello\n")),
            (dir_ / "text.gif").string() + ": cannot decode image");
  EXPECT_EQ(error_of(dir_), dir_.string() + ": no such file");  // a directory
}

std::string file_name_for(int type) {
  std::string name = "g";  // appended piecewise: GCC 12 warns (-Wrestrict) on "g" + string
  name += std::to_string(type);
  name += ".png";
  return name;
}

// Grey, 16-bit and colour files all arrive as 8-bit grey.
TEST_F(ImageFile, ReadsGreySixteenBitAndColourAsEightBitGrey) {
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3}) {
    const fs::path file = write(file_name_for(type), encoded(gradient(type), ".png"));
    const cv::Mat image = read_grey_image(file);
    EXPECT_EQ(image.type(), CV_8UC1);
    EXPECT_EQ(image.cols, 64);
    EXPECT_EQ(image.rows, 48);
  }
  const cv::Mat sixteen = read_grey_image(dir_ / file_name_for(CV_16UC1));
  EXPECT_EQ(sixteen.at<uchar>(47, 63), (1000 * 47 + 7 * 63) >> 8);
}

}  // namespace
}  // namespace omninav

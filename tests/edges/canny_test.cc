#include "edges/canny.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace omninav {
namespace {

// A shaded 200x200 image (a smooth ramp and a vertical step of 60 grey levels at column 100) with
// Gaussian noise of `sigma`.
cv::Mat step_image(double sigma, int seed) {
  cv::Mat image(200, 200, CV_32F);
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      image.at<float>(row, col) = 80.0f + 0.2f * row + (col >= 100 ? 60.0f : 0.0f);
    }
  }
  cv::Mat noise(image.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat out;
  cv::Mat(image + noise).convertTo(out, CV_8U);
  return out;
}

TEST(ImageNoise, MeasuresTheNoiseIgnoringShadingAndEdges) {
  for (const double sigma : {1.0, 3.0, 6.0}) {
    EXPECT_NEAR(image_noise_sigma(step_image(sigma, 1)), sigma, 0.1 * sigma) << sigma;
  }
  // Only inside the region: the left half noisy, the right half flat.
  cv::Mat image = step_image(4.0, 2);
  image.colRange(100, 200).setTo(cv::Scalar(128));
  cv::Mat left(image.size(), CV_8UC1, cv::Scalar(0));
  left.colRange(0, 99).setTo(cv::Scalar(255));
  EXPECT_NEAR(image_noise_sigma(image, left), 4.0, 0.4);
  EXPECT_LT(image_noise_sigma(image, 255 - left), 0.5);
}

TEST(CannyEdgeMap, KeepsTheStepAndDropsTheNoise) {
  for (const double sigma : {1.0, 3.0, 5.0}) {
    const cv::Mat edges = canny_edge_map(step_image(sigma, 3), 10.0, 30.0, cv::Mat());
    const int on_step = cv::countNonZero(edges.colRange(98, 102));
    const int elsewhere = cv::countNonZero(edges) - on_step;
    EXPECT_GE(on_step, 190) << "sigma " << sigma;    // the step, row after row
    EXPECT_LT(elsewhere, 200) << "sigma " << sigma;  // < 0.5 % of the image
  }
  // With the thresholds fixed at the clean image's values, noise of 5 grey levels floods the map.
  const cv::Mat noisy = step_image(5.0, 3);
  cv::Mat fixed;
  cv::Canny(noisy, fixed, 10.0, 30.0, 3, true);
  EXPECT_GT(cv::countNonZero(fixed), 2000);
}

}  // namespace
}  // namespace omninav

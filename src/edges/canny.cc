#include "edges/canny.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "camera/image.h"

namespace omninav {

namespace {

// The 3x3 Sobel kernel's gain on white noise, per axis: sqrt(1 + 4 + 1 + 1 + 4 + 1).
const double kSobelNoiseGain = std::sqrt(12.0);
// Rayleigh tail exp(-k^2 / 2): k = 4.29 leaves 1e-4 of noise pixels above the high threshold
// (seeds of false edges), k = 2.5 leaves 4 % above the low one (too few to chain into paths).
constexpr double kHighNoiseSigmas = 4.29;
constexpr double kLowNoiseSigmas = 2.5;

}  // namespace

double image_noise_sigma(const cv::Mat& gray, const cv::Mat& region) {
  const cv::Mat kernel = (cv::Mat_<float>(3, 3) << 1, -2, 1, -2, 4, -2, 1, -2, 1);
  cv::Mat response;
  cv::filter2D(gray, response, CV_32F, kernel);
  std::vector<float> magnitudes;
  magnitudes.reserve(gray.total());
  for (int row = 1; row + 1 < gray.rows; ++row) {
    const float* r = response.ptr<float>(row);
    const unsigned char* in = region.empty() ? nullptr : region.ptr<unsigned char>(row);
    for (int col = 1; col + 1 < gray.cols; ++col) {
      if (!in || in[col]) magnitudes.push_back(std::abs(r[col]));
    }
  }
  if (magnitudes.empty()) return 0.0;
  const auto mid = magnitudes.begin() + magnitudes.size() / 2;
  std::nth_element(magnitudes.begin(), mid, magnitudes.end());
  return *mid / (0.6745 * 6.0);
}

namespace {

// The noise the Sobel operator sees, per axis. Compression (JPEG) smooths noise into blotches a
// few pixels wide that the full-resolution estimate misses but the gradient still sees: the
// larger of the estimates at full and half resolution (2 x 2 means halve white noise, hence the
// factor 2; for white noise both agree).
double sobel_noise(const cv::Mat& gray, const cv::Mat& region) {
  cv::Mat half, half_region;
  cv::resize(gray, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  if (!region.empty()) cv::resize(region, half_region, half.size(), 0.0, 0.0, cv::INTER_NEAREST);
  return kSobelNoiseGain *
         std::max(image_noise_sigma(gray, region), 2.0 * image_noise_sigma(half, half_region));
}

}  // namespace

cv::Mat canny_edge_map(const cv::Mat& image, double low, double high, const cv::Mat& noise_region,
                       const cv::Mat& valid) {
  const cv::Mat gray = to_gray8(image);
  const double noise = sobel_noise(gray, noise_region);
  cv::Mat edges;
  cv::Canny(gray, edges, std::max(low, kLowNoiseSigmas * noise),
            std::max(high, kHighNoiseSigmas * noise), 3, true);
  if (!valid.empty()) cv::bitwise_and(edges, valid, edges);
  return edges;
}

cv::Mat without_short_chains(const cv::Mat& edges, int min_pixels) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(edges, labels, stats, centroids, 8, CV_32S);
  cv::Mat out = edges.clone();
  for (int row = 0; row < out.rows; ++row) {
    const int* label = labels.ptr<int>(row);
    unsigned char* e = out.ptr<unsigned char>(row);
    for (int col = 0; col < out.cols; ++col) {
      if (e[col] && label[col] < count &&
          stats.at<int>(label[col], cv::CC_STAT_AREA) < min_pixels) {
        e[col] = 0;
      }
    }
  }
  return out;
}

}  // namespace omninav

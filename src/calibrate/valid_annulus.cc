#include "calibrate/valid_annulus.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "common/error.h"
#include "common/stats.h"

namespace omninav {

void AnnulusOptions::check() const {
  if (!(margin_px >= 0.0)) throw_input_error("annulus options", 0, "margin_px", "must be >= 0");
  if (!(edge_fraction > 0.0 && edge_fraction < 1.0)) {
    throw_input_error("annulus options", 0, "edge_fraction", "must be in (0, 1)");
  }
  if (!(min_edge_contrast >= 1.0)) {
    throw_input_error("annulus options", 0, "min_edge_contrast", "must be >= 1");
  }
}

cv::Mat mean_image(const std::vector<cv::Mat>& grays) {
  CV_Assert(!grays.empty());
  cv::Mat sum = cv::Mat::zeros(grays[0].size(), CV_32FC1);
  for (const cv::Mat& g : grays) {
    CV_Assert(g.type() == CV_8UC1 && g.size() == sum.size());
    cv::accumulate(g, sum);
  }
  return sum / static_cast<double>(grays.size());
}

std::vector<double> radial_gradient_profile(const cv::Mat& mean, const Eigen::Vector2d& center_px) {
  cv::Mat smooth, gx, gy;
  cv::GaussianBlur(mean, smooth, cv::Size(0, 0), 1.0);  // JPEG blocks would otherwise dominate
  cv::Sobel(smooth, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(smooth, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  const double corner_dist =
      std::max({std::hypot(center_px.x(), center_px.y()),
                std::hypot(mean.cols - center_px.x(), center_px.y()),
                std::hypot(center_px.x(), mean.rows - center_px.y()),
                std::hypot(mean.cols - center_px.x(), mean.rows - center_px.y())});
  const int bins = static_cast<int>(std::ceil(corner_dist)) + 2;
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  for (int row = 1; row + 1 < mean.rows; ++row) {
    const float* gx_row = gx.ptr<float>(row);
    const float* gy_row = gy.ptr<float>(row);
    for (int col = 1; col + 1 < mean.cols; ++col) {
      const double dx = col - center_px.x(), dy = row - center_px.y();
      const double r = std::hypot(dx, dy);
      if (r < 1.0) continue;
      const int bin = static_cast<int>(std::lround(r));
      sum[bin] += (gx_row[col] * dx + gy_row[col] * dy) / r;
      count[bin] += 1.0;
    }
  }
  std::vector<double> profile(bins, std::numeric_limits<double>::quiet_NaN());
  for (int r = 1; r < bins; ++r) {
    if (count[r] >= 0.1 * 2.0 * M_PI * r) profile[r] = sum[r] / count[r];
  }
  return profile;
}

namespace {

// The median |gradient| over all radii: the level of what the scene leaves in the mean image.
double background_level(const std::vector<double>& profile) {
  std::vector<double> magnitudes;
  for (const double g : profile) {
    if (std::isfinite(g)) magnitudes.push_back(std::abs(g));
  }
  return median(std::move(magnitudes));  // 0 for none
}

// The strongest edge in profile[lo, hi) (sign > 0: brightening outward only, 0: either), if it
// stands out from the background level.
std::optional<int> strongest_edge(const std::vector<double>& profile, int lo, int hi, int sign,
                                  double background, const AnnulusOptions& options) {
  const auto strength = [&](int r) { return sign > 0 ? profile[r] : std::abs(profile[r]); };
  std::optional<int> best;
  for (int r = std::max(lo, 1); r < std::min<int>(hi, static_cast<int>(profile.size())); ++r) {
    if (std::isfinite(profile[r]) && (!best || strength(r) > strength(*best))) best = r;
  }
  if (!best || !(strength(*best) > options.min_edge_contrast * background)) return std::nullopt;
  return best;
}

// From an edge's peak, the last radius (stepping by `step`) where |gradient| is still above the
// edge fraction of the peak: where the edge begins as seen from the annulus.
int edge_start(const std::vector<double>& profile, int peak, int step,
               const AnnulusOptions& options) {
  const double threshold = options.edge_fraction * std::abs(profile[peak]);
  int r = peak;
  while (r + step >= 1 && r + step < static_cast<int>(profile.size()) &&
         std::isfinite(profile[r + step]) && std::abs(profile[r + step]) > threshold) {
    r += step;
  }
  return r;
}

// The largest radius at which any pixel of the image is seen.
double image_reach_px(const cv::Mat& image, const Eigen::Vector2d& c) {
  const double w = image.cols - 1.0, h = image.rows - 1.0;
  return std::max({c.norm(), std::hypot(w - c.x(), c.y()), std::hypot(c.x(), h - c.y()),
                   std::hypot(w - c.x(), h - c.y())});
}

}  // namespace

AnnulusEstimate estimate_annulus(const cv::Mat& mean, const Eigen::Vector2d& center_px,
                                 double corners_inner_px, double corners_outer_px,
                                 const AnnulusOptions& options) {
  options.check();
  const std::vector<double> profile = radial_gradient_profile(mean, center_px);
  AnnulusEstimate est;
  est.annulus.center_px = center_px;
  est.annulus.outer_px = image_reach_px(mean, center_px);
  const double background = background_level(profile);
  const int corners_outer = static_cast<int>(std::ceil(corners_outer_px));
  if (const auto rim = strongest_edge(profile, corners_outer, static_cast<int>(profile.size()), 0,
                                      background, options)) {
    est.rim_found = true;
    est.rim_px = *rim;
    est.annulus.outer_px = edge_start(profile, *rim, -1, options) - options.margin_px;
  }
  const int corners_inner = static_cast<int>(std::floor(corners_inner_px));
  if (const auto blob = strongest_edge(profile, 1, corners_inner, +1, background, options)) {
    est.blob_found = true;
    est.blob_px = *blob;
    est.annulus.inner_px = edge_start(profile, *blob, +1, options) + options.margin_px;
  }
  est.annulus.inner_px = std::clamp(est.annulus.inner_px, 0.0, corners_inner_px);
  est.annulus.outer_px = std::max(est.annulus.outer_px, corners_outer_px);
  return est;
}

}  // namespace omninav

#include "places/place_descriptor.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/stats.h"

namespace omninav {

void declare_options(OptionTable& t, PlaceOptions& o) {
  t.add("azimuth_bins", &o.azimuth_bins, "the place panorama's columns over 360 degrees",
        Bounds::in(16, 4096));
  t.add("elevation_bins", &o.elevation_bins, "its rows", Bounds::in(1, 512));
  t.add("min_elevation_deg", &o.min_elevation_deg, "its lowest elevation",
        Bounds::between(-90.0, 90.0));
  t.add("max_elevation_deg", &o.max_elevation_deg, "its highest elevation",
        Bounds::between(-90.0, 90.0));
  t.add("blur_bins", &o.blur_bins, "its blur along the azimuth, bins (Gaussian sigma)",
        Bounds::in(0.0, 64.0));
}

void PlaceOptions::check() const {
  check_declared(*this, "place options");
  if (!(max_elevation_deg > min_elevation_deg))
    throw_input_error("place options", 0, "max_elevation_deg", "must be > min_elevation_deg");
}

namespace {

// A row needs this share of valid cells to count; fewer, and it is left out (all 0).
constexpr double kMinValidShare = 0.5;

// Fills the invalid cells of each row with its valid cells' mean, blurs along the azimuth
// (wrapping round), then makes each row zero-mean and unit-norm over its valid cells.
cv::Mat normalised_rows(const cv::Mat& panorama, const cv::Mat& valid, double blur_bins) {
  cv::Mat rows = panorama.clone();
  std::vector<bool> used(rows.rows, false);
  for (int r = 0; r < rows.rows; ++r) {
    const int n = cv::countNonZero(valid.row(r));
    if (n < kMinValidShare * rows.cols) continue;
    used[r] = true;
    const double mean = cv::mean(rows.row(r), valid.row(r))[0];
    rows.row(r).setTo(mean, valid.row(r) == 0);
  }
  if (blur_bins > 0.0) {
    const int half = static_cast<int>(std::ceil(3.0 * blur_bins));
    cv::Mat padded, blurred;
    cv::copyMakeBorder(rows, padded, 0, 0, half, half, cv::BORDER_WRAP);
    cv::GaussianBlur(padded, blurred, cv::Size(2 * half + 1, 1), blur_bins, 0.0,
                     cv::BORDER_REPLICATE);
    rows = blurred.colRange(half, half + rows.cols).clone();
  }
  for (int r = 0; r < rows.rows; ++r) {
    cv::Mat row = rows.row(r);
    if (!used[r]) {
      row.setTo(0.0f);
      continue;
    }
    row -= cv::mean(row, valid.row(r))[0];
    row.setTo(0.0f, valid.row(r) == 0);
    const double norm = cv::norm(row);
    if (norm > 1e-9) {
      row /= norm;
    } else {
      row.setTo(0.0f);  // a flat row says nothing
    }
  }
  return rows;
}

}  // namespace

PanoramaSampler::PanoramaSampler(const Calibration& calib, const PlaceOptions& options)
    : options_(options), image_size_(calib.camera.width_px(), calib.camera.height_px()) {
  options_.check();
  const int rows = options_.elevation_bins, cols = options_.azimuth_bins;
  map_x_.create(rows, cols, CV_32F);
  map_y_.create(rows, cols, CV_32F);
  const Eigen::Matrix3d cam_from_robot = calib.mount.robot_from_cam().rotation.transpose();
  const double lo = options_.min_elevation_deg * M_PI / 180.0;
  const double hi = options_.max_elevation_deg * M_PI / 180.0;
  for (int r = 0; r < rows; ++r) {
    const double elevation = hi - (r + 0.5) * (hi - lo) / rows;
    for (int c = 0; c < cols; ++c) {
      const double azimuth = 2.0 * M_PI * c / cols;
      const Eigen::Vector3d ray(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const auto pixel = calib.camera.project(cam_from_robot * ray);
      map_x_.at<float>(r, c) = pixel ? static_cast<float>(pixel->x()) : -1.0f;
      map_y_.at<float>(r, c) = pixel ? static_cast<float>(pixel->y()) : -1.0f;
    }
  }
}

cv::Mat PanoramaSampler::sample(const cv::Mat& image, cv::Mat* valid) const {
  if (image.empty() || image.size() != image_size_)
    throw InputError("place panorama: the image is not of the calibration's size");
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  cv::Mat grey_f, panorama;
  grey.convertTo(grey_f, CV_32F);
  cv::remap(grey_f, panorama, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0.0);
  if (valid) *valid = map_x_ >= 0.0f;
  return panorama;
}

PlaceDescriptor describe_place(const cv::Mat& image, const PanoramaSampler& sampler) {
  cv::Mat valid;
  const cv::Mat panorama = sampler.sample(image, &valid);
  PlaceDescriptor d;
  d.rows = normalised_rows(panorama, valid, sampler.options().blur_bins);
  cv::dft(d.rows, d.spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  return d;
}

PlaceMatch match_places(const PlaceDescriptor& a, const PlaceDescriptor& b) {
  if (a.empty() || b.empty() || a.rows.size() != b.rows.size())
    throw InputError("place match: the descriptors are empty or of different sizes");
  cv::Mat product, summed, correlation;
  cv::mulSpectrums(a.spectrum, b.spectrum, product, cv::DFT_ROWS, /*conjB=*/true);
  cv::reduce(product, summed, 0, cv::REDUCE_SUM, CV_32FC2);
  // c(s) = sum over rows and x of a(x + s) b(x): what b sees at x, a saw at x + s.
  cv::idft(summed, correlation, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  int rows_used = 0;
  for (int r = 0; r < a.rows.rows; ++r)
    rows_used += cv::countNonZero(a.rows.row(r)) > 0 && cv::countNonZero(b.rows.row(r)) > 0;
  PlaceMatch m;
  if (rows_used == 0) return m;
  cv::Point best;
  double peak = 0.0;
  cv::minMaxLoc(correlation, nullptr, &peak, nullptr, &best);
  const int n = correlation.cols;
  const int s = best.x;
  // The peak between bins: a parabola through it and its neighbours.
  const double offset = parabola_peak_offset(correlation.at<float>(0, (s + n - 1) % n), peak,
                                             correlation.at<float>(0, (s + 1) % n));
  double yaw = 2.0 * M_PI * (s + offset) / n;
  yaw = std::remainder(yaw, 2.0 * M_PI);
  if (yaw <= -M_PI) yaw += 2.0 * M_PI;
  m.score = peak / rows_used;
  m.yaw_rad = yaw;
  return m;
}

}  // namespace omninav

#include "camera/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common/stats.h"

namespace omninav {
namespace {

// A pixel belongs to the model's domain when its ray projects back onto it: this rules out the
// places where a model is undefined or folds over (two pixels for one ray).
constexpr double kRoundTripTolerancePx = 1e-3;

// Grid step for the median local scale: dense enough for a stable median, cheap at any size.
constexpr int kScaleSampleStepPx = 8;

template <typename F>
decltype(auto) visit_model(const Camera::Model& model, F&& f) {
  return std::visit(std::forward<F>(f), model);
}

}  // namespace

bool Annulus::contains(const Eigen::Vector2d& pixel) const {
  const double r2 = (pixel - center_px).squaredNorm();
  return r2 >= inner_px * inner_px && r2 <= outer_px * outer_px;
}

Camera::Camera(Model model, int width_px, int height_px, std::optional<Annulus> annulus,
               cv::Mat usable_mask)
    : model_(std::move(model)), width_px_(width_px), height_px_(height_px), annulus_(annulus) {
  build_valid_mask(usable_mask);
}

std::string_view Camera::model_name() const {
  struct Name {
    std::string_view operator()(const HyperboloidModel&) const { return "hyperboloid"; }
    std::string_view operator()(const MeiModel&) const { return "mei"; }
    std::string_view operator()(const OcamModel&) const { return "ocam"; }
  };
  return std::visit(Name{}, model_);
}

Eigen::Vector2d Camera::center_px() const {
  return visit_model(model_, [](const auto& m) { return m.center_px(); });
}

bool Camera::in_valid_region(const Eigen::Vector2d& pixel) const {
  if (!(pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_px_ - 0.5 &&
        pixel.y() < height_px_ - 0.5)) {
    return false;
  }
  if (annulus_ && !annulus_->contains(pixel)) return false;
  // The nearest pixel centre; floor(x + 0.5) keeps x = -0.5 on pixel 0.
  const int col = static_cast<int>(std::floor(pixel.x() + 0.5));
  const int row = static_cast<int>(std::floor(pixel.y() + 0.5));
  return usable_.at<unsigned char>(row, col) != 0;
}

std::optional<Eigen::Vector3d> Camera::unproject(const Eigen::Vector2d& pixel) const {
  if (!in_valid_region(pixel)) return std::nullopt;
  return visit_model(model_, [&](const auto& m) { return m.unproject(pixel); });
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& point,
                                               Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  const std::optional<Eigen::Vector2d> pixel =
      visit_model(model_, [&](const auto& m) { return m.project(point, d_pixel_d_point); });
  if (!pixel || !in_valid_region(*pixel)) return std::nullopt;
  return pixel;
}

cv::Mat Camera::valid_mask(double margin_px) const {
  if (!(margin_px > 0.0)) return valid_.clone();
  // Distance from each valid pixel to the nearest invalid one (the image's outside counts as
  // invalid): a one-pixel zero border, then the exact Euclidean distance transform.
  cv::Mat padded;
  cv::copyMakeBorder(valid_, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat dist;
  cv::distanceTransform(padded, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat mask = dist(cv::Rect(1, 1, width_px_, height_px_)) > margin_px;
  return mask;
}

std::optional<double> Camera::pixels_per_radian(const Eigen::Vector2d& pixel) const {
  const std::optional<Eigen::Vector3d> ray = unproject(pixel);
  if (!ray) return std::nullopt;
  Eigen::Matrix<double, 2, 3> J;
  if (!visit_model(model_, [&](const auto& m) { return m.project(*ray, &J).has_value(); })) {
    return std::nullopt;
  }
  const Eigen::Vector3d t1 = ray->unitOrthogonal();
  const Eigen::Vector3d t2 = ray->cross(t1);
  Eigen::Matrix2d tangent;
  tangent.col(0) = J * t1;
  tangent.col(1) = J * t2;
  return std::sqrt(std::abs(tangent.determinant()));
}

double Camera::median_pixels_per_radian() const {
  return median_pixels_per_radian_;
}

double Camera::pixel_scale() const {
  return pixel_scale_for(median_pixels_per_radian_);
}

void Camera::build_valid_mask(const cv::Mat& usable_mask) {
  usable_ = cv::Mat(std::max(height_px_, 0), std::max(width_px_, 0), CV_8UC1, cv::Scalar(0));
  valid_ = usable_.clone();
  const bool has_mask = !usable_mask.empty();
#pragma omp parallel for schedule(dynamic, 16)
  for (int row = 0; row < height_px_; ++row) {
    unsigned char* usable = usable_.ptr<unsigned char>(row);
    unsigned char* valid = valid_.ptr<unsigned char>(row);
    const unsigned char* given = has_mask ? usable_mask.ptr<unsigned char>(row) : nullptr;
    for (int col = 0; col < width_px_; ++col) {
      const Eigen::Vector2d pixel(col, row);
      if (given != nullptr && given[col] == 0) continue;
      const bool round_trip = visit_model(model_, [&](const auto& m) {
        const auto ray = m.unproject(pixel);
        if (!ray) return false;
        const auto back = m.project(*ray);
        return back && (*back - pixel).norm() <= kRoundTripTolerancePx;
      });
      if (!round_trip) continue;
      usable[col] = 255;
      valid[col] = !annulus_ || annulus_->contains(pixel) ? 255 : 0;
    }
  }
  std::vector<double> scales;
  for (int row = kScaleSampleStepPx / 2; row < height_px_; row += kScaleSampleStepPx) {
    for (int col = kScaleSampleStepPx / 2; col < width_px_; col += kScaleSampleStepPx) {
      if (const auto s = pixels_per_radian(Eigen::Vector2d(col, row))) scales.push_back(*s);
    }
  }
  if (!scales.empty()) median_pixels_per_radian_ = median(std::move(scales));
}

}  // namespace omninav

#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string_view>
#include <variant>

#include "camera/hyperboloid_model.h"
#include "camera/mei_model.h"
#include "camera/ocam_model.h"
#include "camera/pixel_scale.h"

namespace omninav {

// An annulus of valid pixels around a centre: where the mirror is seen.
struct Annulus {
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();
  double inner_px = 0.0;
  double outer_px = 0.0;

  bool contains(const Eigen::Vector2d& pixel) const;
};

// The one camera interface every perception stage, the floor boundary, the navigator and the
// renderer use: pixel <-> unit ray in the camera frame (x along the image column, y along the row,
// the image centre looking down, -z; docs/design/cameras.md), and the image's valid region.
//
// A Camera is a small value: one of the models (each a value type with its own formulas, tests
// and toolbox conventions), the image size, and the valid region, which is the intersection of
//   - the image,
//   - the annulus, when the calibration gives one (`valid_radius_px`),
//   - the mask, when the calibration gives one (non-zero = usable: the robot's own body, struts
//     and cables are zero),
//   - the model's domain: pixels whose ray projects back to the same pixel (within 1e-3 px).
// The region is computed once per camera as an 8-bit mask (255 = valid), shared between copies.
//
// Dispatch on the model is one switch per call; hot loops over many pixels use `valid_mask()`
// rather than calling `in_valid_region` per pixel.
class Camera {
 public:
  // Adding a camera model:
  //  1. camera/xxx_model.{h,cc}: a value type with named parameters and defaults; the formulas,
  //     the toolbox's conventions and the frame flip to ours (above) in the header comment, the
  //     domain documented next to the formula.
  //  2. The members every model has: center_px(); unproject(pixel) -> unit ray; project(point,
  //     d_pixel_d_point = nullptr) -> pixel with the analytic 2x3 Jacobian; find_problem(...).
  //     Outside the domain they return nullopt (never NaN), and project is one-to-one: it stops
  //     where a distortion folds over rather than give two rays one pixel.
  //  3. To be fitted by calibrate/: `enum Param {..., kNumParams}`, params() / from_params(), and
  //     the projection written once, `template <typename T> static project_with(const T* params,
  //     point, J)`, which project() calls and the cost functions autodiff (calibrate/board_fit.cc;
  //     no second copy of the formula). Jet-safe code only: `using std::sqrt; sqrt(x)`, branches
  //     only for the domain. (OcamModel is not: its project is a root search on a polynomial of
  //     any degree, and nothing fits it.)
  //  4. The variant below and model_name() (a compile error until done); the YAML in
  //     camera/calibration.cc (parse and write), a toolbox's file in camera/foreign_calibration.cc.
  //  5. Tests: contract_cases<XxxModel>() (its domain from the formulas) and the type in
  //     AllModels (and ScalarTemplatedModels for 3.) of tests/camera/camera_model_contract_test.cc;
  //     and the model against the toolbox or paper that defines it.
  using Model = std::variant<HyperboloidModel, MeiModel, OcamModel>;

  Camera() = default;  // an empty camera: 0 x 0 pixels, nothing valid
  Camera(Model model, int width_px, int height_px, std::optional<Annulus> annulus = {},
         cv::Mat usable_mask = {});

  const Model& model() const { return model_; }
  std::string_view model_name() const;  // "hyperboloid", "mei" or "ocam"
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  const std::optional<Annulus>& annulus() const { return annulus_; }
  Eigen::Vector2d center_px() const;  // where the model's axis meets the image

  // pixel -> unit ray, or nullopt outside the valid region.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;
  // point (any non-zero vector along the ray) -> pixel, or nullopt when the ray has no pixel in
  // the valid region. `d_pixel_d_point` receives the 2x3 Jacobian (ignored on failure).
  std::optional<Eigen::Vector2d> project(
      const Eigen::Vector3d& point, Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr) const;

  // Subpixel positions: inside the image and the annulus (exactly), and the mask at the nearest
  // pixel.
  bool in_valid_region(const Eigen::Vector2d& pixel) const;
  // The valid region (255 = valid, CV_8UC1, width x height); with margin_px > 0, shrunk by that
  // many pixels (a pixel is kept when every pixel within margin_px is valid).
  cv::Mat valid_mask(double margin_px = 0.0) const;

  // The local scale at a pixel: pixels per radian of ray angle (the geometric mean over
  // directions), or nullopt outside the valid region.
  std::optional<double> pixels_per_radian(const Eigen::Vector2d& pixel) const;
  // The median of pixels_per_radian over the valid region (sampled on a grid): one number to
  // scale pixel-sized parameters by.
  double median_pixels_per_radian() const;
  // The factor pixel-sized extents in the options are multiplied by: pixel_scale_for(median
  // pixels per radian) (camera/pixel_scale.h); 1 for an empty camera.
  double pixel_scale() const;

 private:
  void build_valid_mask(const cv::Mat& usable_mask);

  Model model_;
  int width_px_ = 0;
  int height_px_ = 0;
  std::optional<Annulus> annulus_;
  cv::Mat usable_;  // CV_8UC1, 255 = in the mask and the model's domain (annulus not applied)
  cv::Mat valid_;   // usable_ and, at pixel centres, the annulus
  double median_pixels_per_radian_ = 0.0;
};

}  // namespace omninav

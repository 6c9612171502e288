#include "edges/edge_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "camera/image.h"
#include "common/error.h"
#include "edges/canny.h"
#include "edges/edge_steps.h"

namespace omninav {

void EdgeOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw_input_error("edge options", 0, field, why);
  };
  if (!(canny_low > 0.0 && canny_high >= canny_low))
    bad("canny_low", "need 0 < canny_low <= canny_high");
  if (pixel_step < 1) bad("pixel_step", "must be >= 1");
  if (!(mask_margin_px >= 0.0)) bad("mask_margin_px", "must be >= 0");
  if (patch_radius_px < 1 || patch_radius_px > 10) bad("patch_radius_px", "must be in [1, 10]");
  if (!(min_depth_m > 0.0 && max_depth_m > min_depth_m))
    bad("min_depth_m", "need 0 < min_depth_m < max_depth_m");
  if (!(sample_spacing_px > 0.0)) bad("sample_spacing_px", "must be > 0");
  if (!(search_px > 0.0)) bad("search_px", "must be > 0");
  if (!(min_score > -1.0 && min_score < 1.0)) bad("min_score", "must be in (-1, 1)");
  if (!(ambiguity_margin >= 0.0)) bad("ambiguity_margin", "must be >= 0");
  if (!(hypothesis_margin >= 0.0)) bad("hypothesis_margin", "must be >= 0");
  if (!(ambiguity_separation_px > 0.0)) bad("ambiguity_separation_px", "must be > 0");
  if (max_hypotheses < 1) bad("max_hypotheses", "must be >= 1");
  if (!(min_edge_curve_angle_deg >= 0.0 && min_edge_curve_angle_deg < 90.0)) {
    bad("min_edge_curve_angle_deg", "must be in [0, 90)");
  }
  if (!(min_parallax_deg >= 0.0)) bad("min_parallax_deg", "must be >= 0");
  if (min_frames < 2) bad("min_frames", "must be >= 2");
  if (!(localization_sigma_px > 0.0)) bad("localization_sigma_px", "must be > 0");
  if (!(motion_angle_sigma_deg >= 0.0 && motion_angle_sigma_deg < 90.0)) {
    bad("motion_angle_sigma_deg", "must be in [0, 90)");
  }
}

EdgeOptions EdgeOptions::at_scale(double s) const {
  EdgeOptions o = *this;
  o.pixel_step = scale_px(pixel_step, s, 1);
  o.mask_margin_px = scale_px(mask_margin_px, s);
  o.patch_radius_px = std::clamp(scale_px(patch_radius_px, s, 1), 1, 10);
  o.sample_spacing_px = scale_px(sample_spacing_px, s);
  o.search_px = scale_px(search_px, s);
  o.ambiguity_separation_px = scale_px(ambiguity_separation_px, s);
  return o;
}

namespace {

using edge_steps::FramePose;

// The gradient directions use the 3x3 Sobel kernel, the one Canny's noise model assumes.
constexpr int kSobelAperture = 3;

void check_image_sizes(const std::vector<cv::Mat>& images, const Camera& camera) {
  for (const cv::Mat& image : images) {
    if (!image.empty() && (image.cols != camera.width_px() || image.rows != camera.height_px())) {
      throw_input_error("edge stage", 0, "image",
                        "the image is " + std::to_string(image.cols) + "x" +
                            std::to_string(image.rows) + ", the camera " +
                            std::to_string(camera.width_px()) + "x" +
                            std::to_string(camera.height_px()));
    }
  }
}

// The frames after frame 0 that have an image and a motion, in order.
std::vector<FramePose> frame_poses(const std::vector<cv::Mat>& images,
                                   const std::vector<std::optional<Rigid3d>>& cam0_from_camk) {
  std::vector<FramePose> poses;
  for (size_t k = 1; k < images.size(); ++k) {
    if (cam0_from_camk[k] && !images[k].empty()) {
      poses.push_back({static_cast<int>(k), cam0_from_camk[k]->inverse()});
    }
  }
  return poses;
}

// Frame 0 in grey 8-bit (what Canny needs), and every frame in float (what the templates sample).
struct LegFrames {
  cv::Mat gray0;
  std::vector<cv::Mat> frames;
};

LegFrames leg_frames(const std::vector<cv::Mat>& images) {
  LegFrames leg;
  leg.frames.resize(images.size());
  for (size_t k = 0; k < images.size(); ++k) {
    if (images[k].empty()) continue;
    const cv::Mat gray = to_gray8(images[k]);
    gray.convertTo(leg.frames[k], CV_32F);
    if (k == 0) leg.gray0 = gray;
  }
  return leg;
}

// Canny edge pixels of frame 0 inside the valid region shrunk by mask_margin_px, every
// pixel_step-th in row-major order.
std::vector<Eigen::Vector2i> edge_candidates(const cv::Mat& gray0, const Camera& camera,
                                             const EdgeOptions& options) {
  const cv::Mat edges =
      canny_edge_map(gray0, options.canny_low, options.canny_high, camera.valid_mask());
  const cv::Mat valid = camera.valid_mask(options.mask_margin_px);
  std::vector<Eigen::Vector2i> candidates;
  int seen = 0;
  for (int row = 0; row < edges.rows; ++row) {
    const unsigned char* e = edges.ptr<unsigned char>(row);
    const unsigned char* ok = valid.ptr<unsigned char>(row);
    for (int col = 0; col < edges.cols; ++col) {
      if (!e[col] || !ok[col]) continue;
      if (seen++ % options.pixel_step == 0) candidates.emplace_back(col, row);
    }
  }
  return candidates;
}

// What every edge pixel of one leg is measured against.
struct LegContext {
  const Camera& camera;
  const std::vector<cv::Mat>& frames;  // CV_32F
  const std::vector<std::optional<Rigid3d>>& cam0_from_camk;
  std::vector<FramePose> poses;
  cv::Mat gx, gy;             // Sobel gradients of frame 0
  Eigen::Vector3d baseline;   // the last camera's centre in frame 0
  double rho_min, rho_max;    // inverse depths searched
  double min_sin_edge_curve;  // rule 0's threshold
  double min_parallax_rad;
  const EdgeOptions& options;  // at the camera's scale
};

// One edge pixel of frame 0: the geometry check (rule 0), following it through the leg (rules
// 1-3), then its depth and parallax. `point` is written when the pixel was followed through
// min_frames frames (outcome kKept or kLowParallax).
EdgeOutcome measure_pixel(const LegContext& leg, const Eigen::Vector2i& pixel,
                          edge_steps::Patch* templ, edge_steps::FollowScratch* scratch,
                          EdgePoint* point) {
  using edge_steps::CurveGeometry;
  const Eigen::Vector2d p0 = pixel.cast<double>();
  const auto ray0 = leg.camera.unproject(p0);
  Eigen::Vector2d grad(leg.gx.at<float>(pixel.y(), pixel.x()),
                       leg.gy.at<float>(pixel.y(), pixel.x()));
  if (!ray0 || grad.norm() <= 0.0 || !templ->sample(leg.frames[0], p0)) return EdgeOutcome::kLost;
  grad.normalize();
  switch (edge_steps::edge_curve_geometry(leg.camera, p0, *ray0, grad, leg.baseline,
                                          leg.min_sin_edge_curve)) {
    case CurveGeometry::kAlongBaseline:
      return EdgeOutcome::kLowParallax;
    case CurveGeometry::kOffImage:
      return EdgeOutcome::kLost;
    case CurveGeometry::kAlongCurve:
      return EdgeOutcome::kAlongCurve;
    case CurveGeometry::kCrosses:
      break;
  }
  const edge_steps::Track track =
      edge_steps::follow_edge(leg.camera, leg.frames, leg.poses, *ray0, *templ, leg.rho_min,
                              leg.rho_max, leg.options, scratch);
  if (track.ambiguous) return EdgeOutcome::kAmbiguous;
  if (!track.best || track.best->matched + 1 < leg.options.min_frames || !(track.best->rho > 0.0))
    return EdgeOutcome::kLost;
  const Eigen::Vector3d& last_centre = leg.cam0_from_camk[track.best->last_frame]->translation;
  *point = edge_steps::edge_point(p0, grad, *ray0, *track.best, last_centre, leg.options);
  return edge_steps::parallax_rad(*ray0, point->position, last_centre) < leg.min_parallax_rad
             ? EdgeOutcome::kLowParallax
             : EdgeOutcome::kKept;
}

// Sorts the measured pixels into the result: the kept points, the unmeasured rays and the counts.
void tally(const std::vector<Eigen::Vector2i>& candidates, const std::vector<EdgeOutcome>& outcome,
           const std::vector<EdgePoint>& found, const Camera& camera, EdgeResult* result) {
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (outcome[c] == EdgeOutcome::kAmbiguous || outcome[c] == EdgeOutcome::kAlongCurve)
      ++result->ambiguous;
    if (outcome[c] != EdgeOutcome::kKept) {
      if (const auto ray = camera.unproject(candidates[c].cast<double>())) {
        result->unmeasured_rays.push_back(*ray);
        result->unmeasured_pixels.push_back(candidates[c].cast<double>());
        result->unmeasured_outcomes.push_back(outcome[c]);
      }
    }
    if (outcome[c] == EdgeOutcome::kKept || outcome[c] == EdgeOutcome::kLowParallax) {
      if (found[c].num_frames > 0) ++result->matched;
    }
    if (outcome[c] == EdgeOutcome::kKept) result->points.push_back(found[c]);
  }
  result->triangulated = static_cast<int>(result->points.size());
}

}  // namespace

EdgeResult measure_edges(const std::vector<cv::Mat>& images, const Camera& camera,
                         const std::vector<std::optional<Rigid3d>>& cam0_from_camk,
                         const EdgeOptions& reference_options) {
  reference_options.check();
  const EdgeOptions options = reference_options.at_scale(camera.pixel_scale());
  const auto start = std::chrono::steady_clock::now();
  EdgeResult result;
  if (images.empty() || images[0].empty() || cam0_from_camk.size() != images.size()) return result;
  check_image_sizes(images, camera);
  std::vector<FramePose> poses = frame_poses(images, cam0_from_camk);
  if (poses.empty()) return result;
  const Eigen::Vector3d baseline = cam0_from_camk[poses.back().frame]->translation;
  if (baseline.norm() <= 0.0) return result;

  const LegFrames frames = leg_frames(images);
  const std::vector<Eigen::Vector2i> candidates = edge_candidates(frames.gray0, camera, options);
  result.detected = static_cast<int>(candidates.size());
  cv::Mat gx, gy;
  cv::Sobel(frames.frames[0], gx, CV_32F, 1, 0, kSobelAperture);
  cv::Sobel(frames.frames[0], gy, CV_32F, 0, 1, kSobelAperture);
  const LegContext leg{camera,
                       frames.frames,
                       cam0_from_camk,
                       std::move(poses),
                       gx,
                       gy,
                       baseline,
                       1.0 / options.max_depth_m,
                       1.0 / options.min_depth_m,
                       std::sin(options.min_edge_curve_angle_deg * M_PI / 180.0),
                       options.min_parallax_deg * M_PI / 180.0,
                       options};

  std::vector<EdgeOutcome> outcome(candidates.size(), EdgeOutcome::kLost);
  std::vector<EdgePoint> found(candidates.size());
#pragma omp parallel
  {
    edge_steps::Patch templ(options.patch_radius_px);
    edge_steps::FollowScratch scratch(options.patch_radius_px);
#pragma omp for schedule(dynamic, 64)
    for (size_t c = 0; c < candidates.size(); ++c) {
      outcome[c] = measure_pixel(leg, candidates[c], &templ, &scratch, &found[c]);
    }
  }
  tally(candidates, outcome, found, camera, &result);
  result.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace omninav

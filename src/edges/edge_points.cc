#include "edges/edge_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "camera/image.h"
#include "common/error.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "edges/canny.h"
#include "edges/edge_steps.h"

namespace omninav {

void declare_options(OptionTable& t, EdgeOptions& o) {
  t.add("canny_low", &o.canny_low, "Canny hysteresis low threshold on the Sobel gradient magnitude",
        Bounds::above_to(0, 1000));
  t.add("canny_high", &o.canny_high, "Canny hysteresis high threshold (>= canny_low)",
        Bounds::above_to(0, 1000));
  t.add("pixel_step", &o.pixel_step, "use every n-th edge pixel (row-major), bounding the cost",
        Bounds::in(1, 64));
  t.add("mask_margin_px", &o.mask_margin_px,
        "edge pixels this close to the annulus edges are ignored (px, reference scale)",
        Bounds::in(0, 1000));
  t.add("patch_radius_px", &o.patch_radius_px, "matching template radius r: (2r+1)^2 pixels",
        Bounds::in(1, 10));
  t.add("min_depth_m", &o.min_depth_m, "nearest depth searched along the epipolar curve",
        Bounds::above_to(0, 1000));
  t.add("max_depth_m", &o.max_depth_m,
        "farthest depth searched along the epipolar curve (> min_depth_m)",
        Bounds::above_to(0, 10000));
  t.add("sample_spacing_px", &o.sample_spacing_px,
        "spacing of the candidate positions along the curve", Bounds::in(0.05, 10));
  t.add("search_px", &o.search_px, "after the first match, the search window along the curve",
        Bounds::above_to(0, 50));
  t.add("min_score", &o.min_score, "ZNCC below this ends the point's track",
        Bounds::between(-1, 1));
  t.add("hypothesis_margin", &o.hypothesis_margin,
        "first frame: every peak within this of the best is followed", Bounds::in(0, 10));
  t.add("max_hypotheses", &o.max_hypotheses,
        "more such peaks than this: ambiguous (repetitive pattern)", Bounds::in(1, 100));
  t.add("ambiguity_margin", &o.ambiguity_margin,
        "later frames: a second peak within this of the best is ambiguous", Bounds::in(0, 10));
  t.add("ambiguity_separation_px", &o.ambiguity_separation_px,
        "... when at least this far from the best along the curve", Bounds::above_to(0, 100));
  t.add("min_edge_curve_angle_deg", &o.min_edge_curve_angle_deg,
        "edges closer than this to the epipolar curve are ambiguous", Bounds::from_below(0, 90));
  t.add("min_parallax_deg", &o.min_parallax_deg, "between the first and the last supporting ray",
        Bounds::from_below(0, 180));
  t.add("min_frames", &o.min_frames, "frames a point must be followed through", Bounds::in(2, 200));
  t.add("localization_sigma_px", &o.localization_sigma_px,
        "matching precision, for the depth uncertainty", Bounds::above_to(0, 100));
  t.add("motion_angle_sigma_deg", &o.motion_angle_sigma_deg,
        "angular uncertainty of the estimated motion, for the depth uncertainty",
        Bounds::from_below(0, 90));
  t.add("running_curve_tolerance_px", &o.running_curve_tolerance_px,
        "streaming: an edge followed along the running motion's curves is kept when the final "
        "curves pass within this of them",
        Bounds::in(0, 100));
}

void EdgeOptions::check() const {
  check_declared(*this, "edge options");
  // Relations between fields:
  if (!(canny_high >= canny_low)) {
    throw_input_error("edge options", 0, "canny_low", "need 0 < canny_low <= canny_high");
  }
  if (!(max_depth_m > min_depth_m)) {
    throw_input_error("edge options", 0, "min_depth_m", "need 0 < min_depth_m < max_depth_m");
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
// During the leg, rule 0 screens the edge pixels against the running motion's direction of
// travel (the first frame's), which the final one (the last frame's) may turn by a degree or two:
// pixels within this much of the threshold are followed anyway, and finish() applies the rule
// with the final direction (a pixel the screening left out that passes it is followed then).
constexpr double kRunningRuleZeroMarginDeg = 3.0;
// finish() follows every pixel again when more than this fraction of the stream's winners
// disagree with the final motion (EdgeOptions::running_curve_tolerance_px). One running pose off
// by a degree and a half (of ten) made 31 % disagree on a corridor leg, a running heading off by a
// degree 81 %; legs whose running motion serves them stay under 6 %.
constexpr double kMaxRunningDisagreement = 0.5;

void check_image_size(const cv::Mat& image, const Camera& camera) {
  if (!image.empty() && (image.cols != camera.width_px() || image.rows != camera.height_px())) {
    throw_input_error("edge stage", 0, "image",
                      "the image is " + std::to_string(image.cols) + "x" +
                          std::to_string(image.rows) + ", the camera " +
                          std::to_string(camera.width_px()) + "x" +
                          std::to_string(camera.height_px()));
  }
}

// The frames after frame 0 that have an image and a motion, in order.
std::vector<FramePose> frame_poses(const std::vector<cv::Mat>& frames,
                                   const std::vector<std::optional<Rigid3d>>& cam0_from_camk) {
  std::vector<FramePose> poses;
  for (size_t k = 1; k < frames.size(); ++k) {
    if (cam0_from_camk[k] && !frames[k].empty()) {
      poses.push_back({static_cast<int>(k), cam0_from_camk[k]->inverse()});
    }
  }
  return poses;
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

// One edge pixel of frame 0 and its following through the leg.
struct Candidate {
  Candidate(const Eigen::Vector2i& p, int patch_radius) : pixel(p), templ(patch_radius) {}
  Eigen::Vector2i pixel;
  Eigen::Vector3d ray0 = Eigen::Vector3d::Zero();
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  // unit
  edge_steps::Patch templ;                             // the appearance in frame 0
  bool usable = false;    // a ray, a gradient and a template that is not flat
  bool followed = false;  // followed during the leg (rule 0's screening passed)
  edge_steps::EdgeFollower follower;
};

// Sorts the measured pixels into the result: the kept points, the unmeasured rays and the counts.
void tally(const std::vector<Candidate>& candidates, const std::vector<EdgeOutcome>& outcome,
           const std::vector<EdgePoint>& found, const Camera& camera, EdgeResult* result) {
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (outcome[c] == EdgeOutcome::kAmbiguous || outcome[c] == EdgeOutcome::kAlongCurve)
      ++result->ambiguous;
    if (outcome[c] != EdgeOutcome::kKept) {
      const Eigen::Vector2d pixel = candidates[c].pixel.cast<double>();
      if (const auto ray = camera.unproject(pixel)) {
        result->unmeasured_rays.push_back(*ray);
        result->unmeasured_pixels.push_back(pixel);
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

// The options checked (InputError), then at the camera's pixel scale.
EdgeOptions checked_at_scale(const EdgeOptions& reference, double pixel_scale) {
  reference.check();
  return reference.at_scale(pixel_scale);
}

}  // namespace

struct EdgeStream::State {
  State(const Camera& cam, const EdgeOptions& reference)
      : camera(&cam),
        options(checked_at_scale(reference, cam.pixel_scale())),
        rho_min(1.0 / options.max_depth_m),
        rho_max(1.0 / options.min_depth_m),
        min_sin_edge_curve(std::sin(options.min_edge_curve_angle_deg * kRadPerDeg)),
        min_sin_screening(
            std::sin(std::max(0.0, options.min_edge_curve_angle_deg - kRunningRuleZeroMarginDeg) *
                     kRadPerDeg)),
        min_parallax_rad(options.min_parallax_deg * kRadPerDeg) {}

  void prepare(const cv::Mat& gray0);
  void screen(const Eigen::Vector3d& running_baseline);
  void follow_into(int k);
  // Where the final motion `final_poses` (per frame) takes the leg's frames: `poses` every frame
  // with one, in order (as measure_edges follows them), `tail` those the stream did not reach, and
  // whether the stream's frames are the final motion's (`streamed`).
  struct FinalFrames {
    std::vector<FramePose> poses, tail;
    bool streamed = true;
  };
  FinalFrames final_frames(const std::vector<std::optional<Rigid3d>>& final_poses) const;
  // One edge pixel after the leg: rule 0 with the final direction of travel, the stream's
  // follower carried through the tail and settled (settle), or, when it cannot be, the pixel
  // followed again along the final curves (`refollowed`); then the depth and parallax into
  // `point` (written for kKept and kLowParallax).
  EdgeOutcome finish_pixel(Candidate& cand, const FinalFrames& ff,
                           const std::vector<std::optional<Rigid3d>>& final_poses,
                           edge_steps::FollowScratch* scratch, bool* refollowed,
                           EdgePoint* point) const;
  // The stream's winner `h` of `cand` under the final motion: false when the final curve passes
  // farther than running_curve_tolerance_px from the running one at one of its streamed
  // matches, or its last match, when streamed, is lost matched again along the final curve;
  // a second peak alike there makes `track` ambiguous.
  bool settle(const Candidate& cand, const std::vector<std::optional<Rigid3d>>& final_poses,
              edge_steps::FollowScratch* scratch, edge_steps::Track* track) const;
  // Whether the final motion's curve passes within running_curve_tolerance_px of the running
  // one at every streamed match of `h`.
  bool agrees(const Candidate& cand, const edge_steps::Hypothesis& h,
              const std::vector<std::optional<Rigid3d>>& final_poses) const;
  // The fraction of the stream's winners (before the tail) that do not agree.
  double disagreement(const std::vector<std::optional<Rigid3d>>& final_poses) const;

  const Camera* camera;
  EdgeOptions options;  // at the camera's scale
  double rho_min, rho_max;
  double min_sin_edge_curve;  // rule 0's threshold
  double min_sin_screening;   // ... less the screening's margin
  double min_parallax_rad;
  std::vector<cv::Mat> frames;                  // CV_32F; empty where missing
  std::vector<std::optional<Rigid3d>> running;  // cam0_from_camk per frame
  std::vector<Candidate> candidates;
  bool screened = false;
  // The stream follows frames in order while they have a running pose: the first image without
  // one ends it (the frames from there on are followed after the leg, along the final curves).
  int streamed_until = 0;  // the last frame it followed or skipped (without an image)
  bool finished = false;
  double during_leg_ms = 0.0;
};

void EdgeStream::State::prepare(const cv::Mat& gray0) {
  cv::Mat gx, gy;
  cv::Sobel(frames[0], gx, CV_32F, 1, 0, kSobelAperture);
  cv::Sobel(frames[0], gy, CV_32F, 0, 1, kSobelAperture);
  for (const Eigen::Vector2i& pixel : edge_candidates(gray0, *camera, options))
    candidates.emplace_back(pixel, options.patch_radius_px);
#pragma omp parallel for schedule(dynamic, 256)
  for (size_t c = 0; c < candidates.size(); ++c) {
    Candidate& cand = candidates[c];
    const Eigen::Vector2d p0 = cand.pixel.cast<double>();
    const auto ray0 = camera->unproject(p0);
    const Eigen::Vector2d grad(gx.at<float>(cand.pixel.y(), cand.pixel.x()),
                               gy.at<float>(cand.pixel.y(), cand.pixel.x()));
    if (!ray0 || grad.norm() <= 0.0 || !cand.templ.sample(frames[0], p0)) continue;
    cand.ray0 = *ray0;
    cand.gradient = grad.normalized();
    cand.usable = true;
  }
}

void EdgeStream::State::screen(const Eigen::Vector3d& running_baseline) {
  screened = true;
  const bool moved = running_baseline.norm() > 0.0;
  for (Candidate& cand : candidates) {
    cand.followed =
        cand.usable &&
        (!moved || edge_steps::edge_curve_geometry(
                       *camera, cand.pixel.cast<double>(), cand.ray0, cand.gradient,
                       running_baseline, min_sin_screening) == edge_steps::CurveGeometry::kCrosses);
  }
}

void EdgeStream::State::follow_into(int k) {
  const FramePose fp{k, running[k]->inverse()};
#pragma omp parallel
  {
    edge_steps::FollowScratch scratch(options.patch_radius_px);
#pragma omp for schedule(dynamic, 64)
    for (size_t c = 0; c < candidates.size(); ++c) {
      Candidate& cand = candidates[c];
      if (!cand.followed) continue;
      edge_steps::follow_frame(*camera, frames[k], fp, cand.ray0, cand.templ, rho_min, rho_max,
                               options, &scratch, &cand.follower);
    }
  }
}

EdgeStream::State::FinalFrames EdgeStream::State::final_frames(
    const std::vector<std::optional<Rigid3d>>& final_poses) const {
  FinalFrames ff;
  ff.poses = frame_poses(frames, final_poses);
  for (const FramePose& fp : ff.poses) {
    if (fp.frame > streamed_until) ff.tail.push_back(fp);
  }
  // Up to streamed_until every frame with an image had a running pose: the final motion must
  // have one for each of them too.
  for (int k = 1; k <= streamed_until; ++k)
    ff.streamed = ff.streamed && (frames[k].empty() || final_poses[k]);
  return ff;
}

bool EdgeStream::State::agrees(const Candidate& cand, const edge_steps::Hypothesis& h,
                               const std::vector<std::optional<Rigid3d>>& final_poses) const {
  for (const auto& [k, rho] : h.matches) {
    if (k > streamed_until) break;
    const edge_steps::EpipolarCurve running_curve(*camera, cand.ray0, running[k]->inverse());
    const edge_steps::EpipolarCurve final_curve(*camera, cand.ray0, final_poses[k]->inverse());
    const auto offset = edge_steps::curve_offset_px(running_curve, final_curve, rho);
    if (!offset || *offset > options.running_curve_tolerance_px) return false;
  }
  return true;
}

double EdgeStream::State::disagreement(
    const std::vector<std::optional<Rigid3d>>& final_poses) const {
  int winners = 0, disagreeing = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : winners, disagreeing)
  for (size_t c = 0; c < candidates.size(); ++c) {
    const Candidate& cand = candidates[c];
    if (!cand.followed) continue;
    const edge_steps::Track track = edge_steps::follower_track(cand.follower);
    if (!track.best) continue;
    ++winners;
    disagreeing += !agrees(cand, *track.best, final_poses);
  }
  return winners > 0 ? static_cast<double>(disagreeing) / winners : 0.0;
}

bool EdgeStream::State::settle(const Candidate& cand,
                               const std::vector<std::optional<Rigid3d>>& final_poses,
                               edge_steps::FollowScratch* scratch, edge_steps::Track* track) const {
  edge_steps::Hypothesis& h = *track->best;
  if (!agrees(cand, h, final_poses)) return false;
  if (h.last_frame > streamed_until) return true;  // matched along the final curve already
  const edge_steps::EpipolarCurve curve(*camera, cand.ray0, final_poses[h.last_frame]->inverse());
  switch (edge_steps::rematch_last(curve, frames[h.last_frame], rho_min, rho_max, options, scratch,
                                   &h)) {
    case edge_steps::WindowMatch::kMatched:
      return true;
    case edge_steps::WindowMatch::kAmbiguous:
      *track = {true, std::nullopt};
      return true;
    case edge_steps::WindowMatch::kLost:
      return false;
  }
  return false;
}

EdgeOutcome EdgeStream::State::finish_pixel(Candidate& cand, const FinalFrames& ff,
                                            const std::vector<std::optional<Rigid3d>>& final_poses,
                                            edge_steps::FollowScratch* scratch, bool* refollowed,
                                            EdgePoint* point) const {
  using edge_steps::CurveGeometry;
  if (!cand.usable) return EdgeOutcome::kLost;
  const Eigen::Vector2d p0 = cand.pixel.cast<double>();
  const Eigen::Vector3d& baseline = final_poses[ff.poses.back().frame]->translation;
  switch (edge_steps::edge_curve_geometry(*camera, p0, cand.ray0, cand.gradient, baseline,
                                          min_sin_edge_curve)) {
    case CurveGeometry::kAlongBaseline:
      return EdgeOutcome::kLowParallax;
    case CurveGeometry::kOffImage:
      return EdgeOutcome::kLost;
    case CurveGeometry::kAlongCurve:
      return EdgeOutcome::kAlongCurve;
    case CurveGeometry::kCrosses:
      break;
  }
  edge_steps::Track track;
  bool again = !ff.streamed || !cand.followed;
  if (!again) {
    for (const FramePose& fp : ff.tail) {
      edge_steps::follow_frame(*camera, frames[fp.frame], fp, cand.ray0, cand.templ, rho_min,
                               rho_max, options, scratch, &cand.follower);
    }
    track = edge_steps::follower_track(cand.follower);
    if (track.best) again = !settle(cand, final_poses, scratch, &track);
  }
  if (again) {
    *refollowed = true;
    track = edge_steps::follow_edge(*camera, frames, ff.poses, cand.ray0, cand.templ, rho_min,
                                    rho_max, options, scratch);
  }
  if (track.ambiguous) return EdgeOutcome::kAmbiguous;
  if (!track.best || track.best->matched + 1 < options.min_frames || !(track.best->rho > 0.0))
    return EdgeOutcome::kLost;
  const Eigen::Vector3d& last_centre = final_poses[track.best->last_frame]->translation;
  *point = edge_steps::edge_point(p0, cand.gradient, cand.ray0, *track.best, last_centre, options);
  return edge_steps::parallax_rad(cand.ray0, point->position, last_centre) < min_parallax_rad
             ? EdgeOutcome::kLowParallax
             : EdgeOutcome::kKept;
}

EdgeStream::EdgeStream(const Camera& camera, const EdgeOptions& options)
    : state_(std::make_unique<State>(camera, options)) {}
EdgeStream::~EdgeStream() = default;
EdgeStream::EdgeStream(EdgeStream&&) noexcept = default;
EdgeStream& EdgeStream::operator=(EdgeStream&&) noexcept = default;

int EdgeStream::frames() const {
  return static_cast<int>(state_->frames.size());
}
double EdgeStream::during_leg_ms() const {
  return state_->during_leg_ms;
}

void EdgeStream::add(const cv::Mat& image, const std::optional<Rigid3d>& running_cam0_from_camk) {
  State& s = *state_;
  const auto start = std::chrono::steady_clock::now();
  check_image_size(image, *s.camera);
  const int k = static_cast<int>(s.frames.size());
  cv::Mat gray, frame;
  if (!image.empty()) {
    gray = to_gray8(image);
    gray.convertTo(frame, CV_32F);
  }
  s.frames.push_back(frame);
  s.running.push_back(k == 0 ? std::optional<Rigid3d>(Rigid3d{})
                             : (frame.empty() ? std::nullopt : running_cam0_from_camk));
  if (k == 0) {
    if (!frame.empty()) s.prepare(gray);
  } else if (s.streamed_until == k - 1 && (frame.empty() || s.running[k])) {
    s.streamed_until = k;  // followed, or skipped without an image
    if (s.running[k] && !s.candidates.empty()) {
      if (!s.screened) s.screen(s.running[k]->translation);
      s.follow_into(k);
    }
  }
  s.during_leg_ms += ms_since(start);
}

EdgeResult EdgeStream::finish(const std::vector<std::optional<Rigid3d>>& cam0_from_camk) {
  State& s = *state_;
  if (cam0_from_camk.size() != s.frames.size() || s.finished) {  // the caller's bug
    throw std::invalid_argument("EdgeStream::finish: " + std::to_string(cam0_from_camk.size()) +
                                " poses for " + std::to_string(s.frames.size()) +
                                " images, or finished twice");
  }
  s.finished = true;
  const auto start = std::chrono::steady_clock::now();
  EdgeResult result;
  result.during_leg_ms = s.during_leg_ms;
  State::FinalFrames ff = s.final_frames(cam0_from_camk);
  if (s.frames.empty() || s.frames[0].empty() || ff.poses.empty() ||
      cam0_from_camk[ff.poses.back().frame]->translation.norm() <= 0.0) {
    result.ms = ms_since(start);
    return result;
  }
  // A running motion that most of the stream's winners disagree with did not serve this leg:
  // the pixels it lost may have been lost to its errors, so every pixel is followed again.
  if (ff.streamed && s.disagreement(cam0_from_camk) > kMaxRunningDisagreement) ff.streamed = false;
  const size_t n = s.candidates.size();
  result.detected = static_cast<int>(n);
  std::vector<EdgeOutcome> outcome(n, EdgeOutcome::kLost);
  std::vector<EdgePoint> found(n);
  std::vector<char> refollowed(n, 0);
#pragma omp parallel
  {
    edge_steps::FollowScratch scratch(s.options.patch_radius_px);
#pragma omp for schedule(dynamic, 64)
    for (size_t c = 0; c < n; ++c) {
      bool again = false;
      outcome[c] = s.finish_pixel(s.candidates[c], ff, cam0_from_camk, &scratch, &again, &found[c]);
      refollowed[c] = again;
    }
  }
  tally(s.candidates, outcome, found, *s.camera, &result);
  result.refollowed = static_cast<int>(std::count(refollowed.begin(), refollowed.end(), 1));
  result.ms = ms_since(start);
  return result;
}

EdgeResult measure_edges(const std::vector<cv::Mat>& images, const Camera& camera,
                         const std::vector<std::optional<Rigid3d>>& cam0_from_camk,
                         const EdgeOptions& options) {
  EdgeStream stream(camera, options);  // checks the options
  if (images.empty() || cam0_from_camk.size() != images.size()) return {};
  for (size_t k = 0; k < images.size(); ++k) stream.add(images[k], cam0_from_camk[k]);
  EdgeResult result = stream.finish(cam0_from_camk);
  result.ms += result.during_leg_ms;  // all of it after the fact
  result.during_leg_ms = 0.0;
  return result;
}

}  // namespace omninav

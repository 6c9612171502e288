#include "motion/leg_motion.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "common/error.h"
#include "common/stats.h"
#include "common/stopwatch.h"
#include "geometry/bearing.h"
#include "geometry/essential.h"
#include "geometry/feature_count.h"
#include "motion/leg_motion_steps.h"

namespace omninav {

void declare_options(OptionTable& t, FeatureCountOptions& o) {
  t.add("automatic", &o.automatic,
        "choose how many of the strongest features to use from the outlier curve's slope (seed "
        "001 Eq. (5)-(6)); false: all of them");
  t.add("step", &o.step, "the outlier curve is sampled every this many features",
        Bounds::in(1, 1000));
  t.add("window_a", &o.window_a, "a of Eq. (5), in features (>= step)", Bounds::in(1, 100000));
  t.add("slope_t", &o.slope_t, "t of Eq. (6), outliers per extra feature",
        Bounds::above_to(0, 100));
}

void FeatureCountOptions::check() const {
  // Named as within MotionOptions, as its messages always have.
  FeatureCountOptions copy = *this;
  OptionTable table;
  table.nest("feature_count", &copy);
  check_bounds(table, "motion options");
  if (window_a < step) {
    throw_input_error("motion options", 0, "feature_count.window_a", "must be >= step");
  }
}

void set_motion_solver(RelativePoseSolver solver, MotionOptions* options) {
  options->solver = solver;
  options->floor_prior = solver != RelativePoseSolver::kEightPoint;
}

void declare_options(OptionTable& t, MotionOptions& o) {
  t.nest("tracker", &o.tracker);
  t.nest("ransac", &o.ransac);
  t.add_named(
      "solver", &o.solver,
      {RelativePoseSolver::kEightPoint, RelativePoseSolver::kPlanar, RelativePoseSolver::kAuto},
      [](RelativePoseSolver s) { return to_string(s); },
      "two-view motion (--motion): 8point (the papers'), planar 2-point, or auto (planar, refit "
      "with the 8-point when it explains clearly more pairs)");
  t.add("eight_point_min_inliers", &o.eight_point_min_inliers,
        "auto: with fewer pairs than this, planar only", Bounds::in(8, 100000));
  t.add("eight_point_min_gain", &o.eight_point_min_gain,
        "auto: the 8-point estimate is kept when its inliers exceed the planar's by this fraction",
        Bounds::in(0, 100));
  t.add("floor_prior", &o.floor_prior,
        "bundle adjustment keeps every frame level with frame 0 and at its height (within the "
        "floor_* tolerances)");
  t.add("floor_tilt_sigma_deg", &o.floor_tilt_sigma_deg, "floor prior: 1 sigma of a frame's tilt",
        Bounds::above_to(0, 90));
  t.add("floor_height_sigma", &o.floor_height_sigma,
        "floor prior: 1 sigma of a frame's height, per unit of the scale frame's distance",
        Bounds::above_to(0, 10));
  t.add("level_model", &o.level_model,
        "with the floor prior, also adjust as a planar motion (the level_* tolerances) and keep it "
        "unless the free model is clearly better");
  t.add("level_tilt_sigma_deg", &o.level_tilt_sigma_deg, "level model: 1 sigma of a frame's tilt",
        Bounds::above_to(0, 90));
  t.add("level_height_sigma", &o.level_height_sigma,
        "level model: 1 sigma of a frame's height, per unit of the scale frame's distance",
        Bounds::above_to(0, 10));
  t.add("level_max_rms_excess", &o.level_max_rms_excess,
        "the level model is kept unless the free one lowers the final RMS by more than this "
        "fraction",
        Bounds::in(0, 100));
  t.nest("feature_count", &o.feature_count);
  t.nest("bundle", &o.bundle);
  t.add("min_tracks", &o.min_tracks, "tracks spanning frame 0 and the anchor frame, at least",
        Bounds::in(8, 100000));
  t.add("min_parallax_deg", &o.min_parallax_deg,
        "median rotation-compensated ray angle; below: no translation", Bounds::from_below(0, 180));
  t.add("unusable_stddev", &o.unusable_stddev,
        "a frame whose annulus has a smaller grey-level spread is unusable (finite)",
        Bounds::in(0, 65535));
  t.add("outlier_angle_rad", &o.outlier_angle_rad,
        "after bundle adjustment, observations worse than this are dropped",
        Bounds::above_to(0, 3.14159));
  t.add("bundle_adjustment", &o.bundle_adjustment, "adjust the leg's poses and points (Ceres)");
  t.add("max_direction_deviation_deg", &o.max_direction_deviation_deg,
        "the estimated translation may deviate this much from the direction of travel",
        Bounds::above_to(0, 180));
  t.add("track_precision_px", &o.track_precision_px,
        "quality gate: tracking precision, 1 sigma per image axis (px, finite)",
        Bounds::above_to(0, 100));
  t.add("max_rms_noise_ratio", &o.max_rms_noise_ratio,
        "quality gate: final RMS at most this multiple of the tracking noise",
        Bounds::above_to(0, 1e6));
  t.add("max_rms_growth", &o.max_rms_growth,
        "quality gate: final RMS at most this multiple of the initial RMS",
        Bounds::above_to(0, 1e6));
  t.add("min_last_frame_inliers", &o.min_last_frame_inliers,
        "quality gate: the last frame's inlier rays, at least", Bounds::in(0, 100000));
  t.add("min_ray_spread_deg", &o.min_ray_spread_deg,
        "quality gate: RMS angle of those rays from their best-fitting plane through the camera, "
        "at least",
        Bounds::from_below(0, 90));
  t.add("max_progress_error", &o.max_progress_error,
        "quality gate: largest error of a frame's distance from frame 0, fraction of the leg",
        Bounds::above_to(0, 100));
  t.add("max_lateral_error", &o.max_lateral_error,
        "quality gate: largest distance of a frame from the line of travel, fraction of the leg",
        Bounds::above_to(0, 100));
  // not options: up_direction, forward_direction (set from the mount by process_leg)
}

void MotionOptions::check() const {
  // The nested options first, under their own names (tracker options, ...).
  tracker.check();
  ransac.check();
  feature_count.check();
  bundle.check();
  check_declared(*this, "motion options");
  // What Bounds cannot say:
  if (forward_direction && !(forward_direction->norm() > 0.0)) {
    throw_input_error("motion options", 0, "forward_direction", "must be non-zero");
  }
  if (!std::isfinite(unusable_stddev)) {
    throw_input_error("motion options", 0, "unusable_stddev", "must be a number >= 0");
  }
  if (!std::isfinite(track_precision_px)) {
    throw_input_error("motion options", 0, "track_precision_px", "must be a number > 0");
  }
  relative_pose_options(*this).check();
}

RelativePoseOptions relative_pose_options(const MotionOptions& options) {
  RelativePoseOptions out;
  out.solver = options.solver;
  out.ransac = options.ransac;
  out.up_cam = options.up_direction;
  out.eight_point_min_inliers = options.eight_point_min_inliers;
  out.eight_point_min_gain = options.eight_point_min_gain;
  return out;
}

std::string to_string(MotionStatus status) {
  switch (status) {
    case MotionStatus::kOk:
      return "ok";
    case MotionStatus::kTooFewTracks:
      return "too_few_tracks";
    case MotionStatus::kInsufficientTranslation:
      return "insufficient_translation";
    case MotionStatus::kUnusableFrame:
      return "unusable_frame";
    case MotionStatus::kNoEstimate:
      return "no_estimate";
    case MotionStatus::kInconsistentMotion:
      return "inconsistent_motion";
    case MotionStatus::kNotConverged:
      return "not_converged";
    case MotionStatus::kResidualTooLarge:
      return "residual_too_large";
    case MotionStatus::kPoorCoverage:
      return "poor_coverage";
    case MotionStatus::kPointsBelowFloor:
      return "points_below_floor";
    case MotionStatus::kScaleInconsistent:
      return "scale_inconsistent";
  }
  return "unknown";
}

std::string to_string(FloorModel model) {
  switch (model) {
    case FloorModel::kNone:
      return "none";
    case FloorModel::kFree:
      return "free";
    case FloorModel::kLevel:
      return "level";
  }
  return "unknown";
}

std::string to_string(ImageProblem problem) {
  switch (problem) {
    case ImageProblem::kMissing:
      return "missing";
    case ImageProblem::kFlat:
      return "flat";
    case ImageProblem::kRepeated:
      return "repeated";
  }
  return "unknown";
}

namespace motion_steps {

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size() != b.size() || a.type() != b.type()) return false;
  cv::Mat differ;
  cv::compare(a.reshape(1), b.reshape(1), differ, cv::CMP_NE);
  return cv::countNonZero(differ) == 0;
}

std::optional<ImageProblem> image_problem_in(const cv::Mat& image, const cv::Mat& previous,
                                             const cv::Mat& valid_mask, double min_stddev) {
  if (image.empty() || image.size() != valid_mask.size()) return ImageProblem::kMissing;
  cv::Mat gray = image;
  if (gray.channels() != 1) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(gray, mean, stddev, valid_mask);
  if (stddev[0] < min_stddev) return ImageProblem::kFlat;
  if (same_pixels(image, previous)) return ImageProblem::kRepeated;
  return std::nullopt;
}

}  // namespace motion_steps

std::optional<ImageProblem> image_problem(const cv::Mat& image, const cv::Mat& previous,
                                          const Camera& camera, double min_stddev) {
  return motion_steps::image_problem_in(image, previous, camera.valid_mask(), min_stddev);
}

namespace motion_steps {

using Clock = std::chrono::steady_clock;

// The relative pose of two frames by the chosen solver (MotionOptions::solver).
std::optional<RelativePose> two_view_motion(const Bearings& r0, const Bearings& r1,
                                            const MotionOptions& options,
                                            RelativePoseSolver* used = nullptr) {
  auto solved = estimate_relative_pose(r0, r1, relative_pose_options(options));
  if (!solved) return std::nullopt;
  if (used) *used = solved->used;
  return std::move(solved->pose);
}

// Bearing pairs of the given tracks between frames a and b.
void pairs_between(const std::vector<Track>& tracks, const std::vector<int>& ids, int a, int b,
                   Bearings* ra, Bearings* rb) {
  ra->clear();
  rb->clear();
  for (int id : ids) {
    const Track& t = tracks[id];
    ra->push_back(t.bearings[t.index_of(a)]);
    rb->push_back(t.bearings[t.index_of(b)]);
  }
}

double median_parallax_deg(const RelativePose& rel, const Bearings& r0, const Bearings& r1) {
  std::vector<double> angles;
  for (size_t i = 0; i < r0.size(); ++i) {
    if (rel.report.inlier_mask[i]) {
      angles.push_back(angle_between(r1[i], rel.cam1_from_cam0.rotation * r0[i]));
    }
  }
  return median(angles) * 180.0 / M_PI;
}

// The translation of a leg must point the way the robot drove (within the allowed deviation).
bool consistent_with_forward(const Eigen::Vector3d& translation, const MotionOptions& options) {
  if (!options.forward_direction) return true;
  return angle_between(translation, *options.forward_direction) <=
         options.max_direction_deviation_deg * M_PI / 180.0;
}

// Pairs a chained step's two-view motion needs (the 8-point's minimum; the planar solver's RANSAC
// asks as many inliers).
constexpr int kMinChainPairs = 8;

// Fallback initialisation when too few features survive from frame 0 to any anchor frame (very
// textureless stretches): chain the relative rotations of consecutive usable frames, which share
// many more tracks, and place the cameras along the mean of the step directions where the
// odometry puts them.
bool chained_initialization(const std::vector<Track>& tracks, const std::vector<char>& usable,
                            int last, double scale, const std::vector<double>& along,
                            const MotionOptions& options, std::vector<Rigid3d>* init) {
  Eigen::Matrix3d cam0_from_prev = Eigen::Matrix3d::Identity();
  Eigen::Vector3d direction_sum = Eigen::Vector3d::Zero();
  std::vector<Eigen::Matrix3d> rotations(init->size(), Eigen::Matrix3d::Identity());
  int prev = 0;
  for (int k = 1; k <= last; ++k) {
    if (!usable[k]) continue;
    std::vector<int> ids;
    for (size_t i = 0; i < tracks.size(); ++i) {
      if (tracks[i].spans(prev, k)) ids.push_back(static_cast<int>(i));
    }
    if (static_cast<int>(ids.size()) < kMinChainPairs) return false;
    Bearings a, b;
    pairs_between(tracks, ids, prev, k, &a, &b);
    const auto rel = two_view_motion(a, b, options);
    if (!rel) return false;
    const Eigen::Matrix3d prev_from_k = rel->cam1_from_cam0.rotation.transpose();
    if (median_parallax_deg(*rel, a, b) >= 0.5 * options.min_parallax_deg) {
      // Camera k's centre in the previous frame is -R^T t.
      direction_sum += cam0_from_prev * (-(prev_from_k * rel->cam1_from_cam0.translation));
    }
    cam0_from_prev = cam0_from_prev * prev_from_k;
    rotations[k] = cam0_from_prev;
    prev = k;
  }
  if (direction_sum.norm() < 1e-9) return false;
  const Eigen::Vector3d direction = direction_sum.normalized();
  for (int k = 1; k < static_cast<int>(init->size()); ++k) {
    (*init)[k].rotation = rotations[std::min(k, last)];
    (*init)[k].translation = (along[k] / along[last]) * scale * direction;
  }
  return true;
}

double rms(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / values.size());
}

// The tracks' angular noise: their precision in pixels over the camera's median resolution.
double expected_noise_rad(const Camera& camera, const MotionOptions& options) {
  return options.track_precision_px / camera.median_pixels_per_radian();
}

// RMS angle between unit rays and the plane through the centre that fits them best: the smallest
// eigenvalue of their second-moment matrix is the least mean squared sine of that angle. Small
// when the rays bunch in one direction or one great circle (points nearly coplanar with the
// camera centre).
double ray_spread_deg(const Bearings& rays) {
  if (rays.empty()) return 0.0;
  Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& r : rays) moments += r * r.transpose();
  const double least =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moments / rays.size(), Eigen::EigenvaluesOnly)
          .eigenvalues()(0);
  return std::asin(std::sqrt(std::clamp(least, 0.0, 1.0))) * 180.0 / M_PI;
}

// The quality gate's measurements on an estimated leg. `residuals` are the final
// problem's angular residuals; `leg_length` is the distance from frame 0 to frame n - 1 in the
// leg's units, `along[k]` where frame k was as a fraction of it (LegPositions).
MotionQuality measure_quality(const LegMotion& motion, const BundleProblem& problem,
                              const std::vector<double>& residuals, const Camera& camera, int last,
                              double leg_length, const std::vector<double>& along,
                              const MotionOptions& options) {
  MotionQuality q;
  q.expected_noise_rad = expected_noise_rad(camera, options);
  q.rms_rad = rms(residuals);
  q.rms_noise_ratio = q.rms_rad / q.expected_noise_rad;
  if (motion.bundle.initial_rms_rad > 0.0) q.rms_growth = q.rms_rad / motion.bundle.initial_rms_rad;

  Bearings last_inliers;
  for (size_t o = 0; o < residuals.size(); ++o) {
    const BundleObservation& obs = problem.observations[o];
    if (obs.frame == last && residuals[o] < options.outlier_angle_rad) {
      last_inliers.push_back(obs.bearing);
    }
  }
  q.last_frame_inliers = static_cast<int>(last_inliers.size());
  q.ray_spread_deg = ray_spread_deg(last_inliers);

  // Where the odometry puts frame k: along[k] of the leg along the forward direction.
  const int n = static_cast<int>(motion.frames.size());
  for (int k = 1; k < n; ++k) {
    if (!motion.frames[k].cam0_from_camk) continue;
    const Eigen::Vector3d& t = motion.frames[k].cam0_from_camk->translation;
    const double expected = leg_length * along[k];
    q.progress_error = std::max(q.progress_error, std::abs(t.norm() - expected) / leg_length);
    if (options.forward_direction) {
      const Eigen::Vector3d f = options.forward_direction->normalized();
      q.lateral_error = std::max(q.lateral_error, (t - t.dot(f) * f).norm() / leg_length);
    }
  }
  if (options.forward_direction && motion.frames[last].cam0_from_camk) {
    q.direction_deviation_deg =
        angle_between(motion.frames[last].cam0_from_camk->translation, *options.forward_direction) *
        180.0 / M_PI;
  }
  return q;
}

LegProblem build_problem(const std::vector<Track>& tracks, const std::vector<char>& skip,
                         const std::vector<Rigid3d>& cam0_from_camk, int last, double scale,
                         int scale_frame, const MotionOptions& options) {
  constexpr double kMinParallaxRad = 0.25 * M_PI / 180.0;  // below, the depth is mostly noise
  constexpr double kMaxDepthPerScale = 50.0;               // farther: no parallax to speak of
  constexpr double kMaxInitialMiss = 4.0;  // x outlier_angle_rad: the initial poses are rough
  LegProblem out;
  out.problem.cam0_from_camk = cam0_from_camk;
  out.problem.scale_frame = scale_frame;
  out.problem.scale_distance = scale;
  for (size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    if (skip[i] || t.pixels.size() < 2 || t.last_frame() > last) continue;
    const int a = t.first_frame(), b = t.last_frame();
    const Rigid3d b_from_a = cam0_from_camk[b].inverse() * cam0_from_camk[a];
    double da, db;
    if (!triangulate_depths(b_from_a, t.bearings.front(), t.bearings.back(), &da, &db)) continue;
    const double parallax =
        angle_between(t.bearings.back(), b_from_a.rotation * t.bearings.front());
    if (!(da > 0.0 && db > 0.0) || parallax < kMinParallaxRad || da > kMaxDepthPerScale * scale) {
      continue;
    }
    const Eigen::Vector3d x0 = cam0_from_camk[a] * (da * t.bearings.front());
    bool consistent = true;
    for (size_t j = 0; j < t.bearings.size() && consistent; ++j) {
      const Eigen::Vector3d p = cam0_from_camk[t.frames[j]].inverse() * x0;
      consistent = angle_between(p, t.bearings[j]) < kMaxInitialMiss * options.outlier_angle_rad;
    }
    if (!consistent) continue;
    const int id = static_cast<int>(out.problem.points.size());
    out.problem.points.push_back(x0);
    out.point_track.push_back(static_cast<int>(i));
    for (size_t j = 0; j < t.bearings.size(); ++j) {
      out.problem.observations.push_back({t.frames[j], id, t.bearings[j]});
    }
  }
  return out;
}

// The floor prior at the given tolerances, or none.
std::optional<FloorPrior> floor_prior(const MotionOptions& options, const Camera& camera,
                                      double tilt_sigma_deg, double height_sigma) {
  if (!options.floor_prior) return std::nullopt;
  return FloorPrior{options.up_direction, tilt_sigma_deg * M_PI / 180.0, height_sigma,
                    expected_noise_rad(camera, options)};
}

AdjustedLeg adjust_leg(const std::vector<Track>& tracks, const std::vector<char>& rejected,
                       const std::vector<Rigid3d>& init, int last, double scale, int scale_frame,
                       const Camera& camera, const MotionOptions& options, LegMotion* out) {
  BundleOptions bundle = options.bundle;
  out->scale_frame = scale_frame;
  bundle.floor_prior =
      floor_prior(options, camera, options.floor_tilt_sigma_deg, options.floor_height_sigma);
  out->floor_model = bundle.floor_prior ? FloorModel::kFree : FloorModel::kNone;

  AdjustedLeg free;
  static_cast<LegProblem&>(free) =
      build_problem(tracks, rejected, init, last, scale, scale_frame, options);
  if (!options.bundle_adjustment || free.problem.observations.empty()) return free;
  free.adjusted = true;
  free.report = bundle_adjust(&free.problem, bundle);
  const std::vector<double> residuals = angular_residuals(free.problem);
  std::vector<char> skip = rejected;
  for (size_t o = 0; o < residuals.size(); ++o) {
    if (residuals[o] > options.outlier_angle_rad) {
      skip[free.point_track[free.problem.observations[o].point]] = 1;
    }
  }
  const std::vector<Rigid3d> adjusted_poses = free.problem.cam0_from_camk;
  static_cast<LegProblem&>(free) =
      build_problem(tracks, skip, adjusted_poses, last, scale, scale_frame, options);
  AdjustedLeg level = free;
  const auto finish = [](const BundleOptions& bundle_options, AdjustedLeg* leg) {
    const BundleReport second = bundle_adjust(&leg->problem, bundle_options);
    leg->report.converged = second.converged;
    leg->report.iterations += second.iterations;
    leg->report.final_rms_rad = second.final_rms_rad;
  };
  if (!bundle.floor_prior || !options.level_model) {
    finish(bundle, &free);
    out->bundle = free.report;
    return free;
  }
  // Both models, from the same start: the level one beside the free one (they share nothing).
  BundleOptions level_bundle = bundle;
  level_bundle.floor_prior =
      floor_prior(options, camera, options.level_tilt_sigma_deg, options.level_height_sigma);
  auto level_done = std::async(std::launch::async, finish, level_bundle, &level);
  finish(bundle, &free);
  level_done.get();
  out->bundle = free.report;
  out->level_rms_rad = level.report.final_rms_rad;
  out->free_rms_rad = free.report.final_rms_rad;
  if (level.report.converged && level.report.final_rms_rad <= (1.0 + options.level_max_rms_excess) *
                                                                  free.report.final_rms_rad) {
    out->floor_model = FloorModel::kLevel;
    out->bundle = level.report;
    return level;
  }
  return free;
}

// The gate's verdict: the first check the leg fails, or kOk.
MotionStatus judge_leg(const MotionQuality& q, const BundleReport& bundle, bool adjusted,
                       const MotionOptions& options) {
  if (adjusted && !bundle.converged) return MotionStatus::kNotConverged;
  if (q.rms_noise_ratio > options.max_rms_noise_ratio) return MotionStatus::kResidualTooLarge;
  if (adjusted && q.rms_growth > options.max_rms_growth) return MotionStatus::kResidualTooLarge;
  if (q.last_frame_inliers < options.min_last_frame_inliers ||
      q.ray_spread_deg < options.min_ray_spread_deg) {
    return MotionStatus::kPoorCoverage;
  }
  if (q.direction_deviation_deg > options.max_direction_deviation_deg ||
      q.lateral_error > options.max_lateral_error) {
    return MotionStatus::kInconsistentMotion;
  }
  if (q.progress_error > options.max_progress_error) return MotionStatus::kScaleInconsistent;
  return MotionStatus::kOk;
}

// A leg that is not trusted keeps no poses (frame 0, the reference, stays the identity); its
// points stay, for diagnosis.
void withdraw_poses(LegMotion* motion) {
  for (size_t k = 1; k < motion->frames.size(); ++k) {
    FrameMotion& f = motion->frames[k];
    if (f.cam0_from_camk) f = {std::nullopt, f.inliers, motion->status};
  }
}

}  // namespace motion_steps

namespace motion_steps {

// A frame's pose rests on at least this many rays of adjusted points (fewer hardly fix its six
// degrees of freedom against the points' own).
constexpr int kMinFrameSupport = 8;

// The tracks seen in frames 0 and `frame`.
std::vector<int> spanning_tracks(const std::vector<Track>& tracks, int frame) {
  std::vector<int> ids;
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (tracks[i].spans(0, frame)) ids.push_back(static_cast<int>(i));
  }
  return ids;
}

Anchor choose_anchor(const std::vector<Track>& tracks, const std::vector<char>& usable, int last,
                     const MotionOptions& options) {
  Anchor out{last, {}};
  for (int m = last; m >= 1 && 2 * m >= last; --m) {
    if (!usable[m]) continue;
    std::vector<int> ids = spanning_tracks(tracks, m);
    if (static_cast<int>(ids.size()) < options.min_tracks) continue;
    std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) {
      return tracks[a].strength_rank < tracks[b].strength_rank;
    });
    return {m, std::move(ids)};
  }
  return out;
}

// Whether the anchor pair gives a model that enough of its features support and that points the
// way the robot drove; otherwise the poses are chained frame to frame.
bool anchor_model_holds(const std::vector<Track>& tracks, const Anchor& anchor,
                        const MotionOptions& options) {
  if (static_cast<int>(anchor.spanning.size()) < options.min_tracks) return false;
  Bearings a, b;
  pairs_between(tracks, anchor.spanning, 0, anchor.frame, &a, &b);
  const auto rel = two_view_motion(a, b, options);
  return rel && rel->report.num_inliers >= options.min_tracks &&
         consistent_with_forward(rel->cam1_from_cam0.inverse().translation, options);
}

int feature_count(const std::vector<Track>& tracks, const Anchor& anchor,
                  const MotionOptions& options, LegMotion* out) {
  const int available = static_cast<int>(anchor.spanning.size());
  const FeatureCountOptions& fc = options.feature_count;
  if (!fc.automatic || available < fc.window_a + fc.step) return available;
  Bearings r0, rl;
  for (int count = fc.step; count <= available; count += fc.step) {
    const std::vector<int> first(anchor.spanning.begin(), anchor.spanning.begin() + count);
    pairs_between(tracks, first, 0, anchor.frame, &r0, &rl);
    const auto rel = two_view_motion(r0, rl, options);
    out->feature_counts.push_back(count);
    out->outlier_counts.push_back(rel ? count - rel->report.num_inliers : count);
  }
  const auto choice =
      choose_feature_count(out->feature_counts, out->outlier_counts, fc.window_a, fc.slope_t);
  return choice && *choice >= options.min_tracks ? *choice : available;
}

void rotation_only_frames(const std::vector<Track>& tracks, const std::vector<int>& inlier_tracks,
                          const std::vector<char>& usable, LegMotion* out) {
  for (size_t k = 1; k < usable.size(); ++k) {
    if (!usable[k]) continue;
    std::vector<int> ids;
    for (int id : inlier_tracks) {
      if (tracks[id].spans(0, static_cast<int>(k))) ids.push_back(id);
    }
    if (static_cast<int>(ids.size()) < kMinRotationRays) continue;
    Bearings a, b;
    pairs_between(tracks, ids, 0, static_cast<int>(k), &a, &b);
    const Eigen::Matrix3d camk_from_cam0 = rotation_from_bearings(a, b, {});
    out->frames[k] = {Rigid3d{camk_from_cam0.transpose(), Eigen::Vector3d::Zero()},
                      static_cast<int>(ids.size()), MotionStatus::kInsufficientTranslation};
  }
  out->status = MotionStatus::kInsufficientTranslation;
}

std::optional<FrameFromZero> two_view_from_frame0(const std::vector<Track>& tracks,
                                                  const std::vector<char>& rejected, int k,
                                                  const MotionOptions& options) {
  std::vector<int> ids;
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (!rejected[i] && tracks[i].first_frame() == 0 && tracks[i].seen_in(k)) {
      ids.push_back(static_cast<int>(i));
    }
  }
  if (static_cast<int>(ids.size()) < options.min_tracks) return std::nullopt;
  Bearings a, b;
  pairs_between(tracks, ids, 0, k, &a, &b);
  const auto rel = two_view_motion(a, b, options);
  if (!rel || rel->report.num_inliers < options.min_tracks) return std::nullopt;
  return FrameFromZero{rel->cam1_from_cam0.inverse(),
                       median_parallax_deg(*rel, a, b) >= options.min_parallax_deg};
}

std::vector<Rigid3d> initial_poses(const std::vector<Track>& tracks,
                                   const std::vector<char>& rejected,
                                   const std::vector<char>& usable, int last, int anchor,
                                   const Rigid3d& cam0_from_anchor, double scale,
                                   const std::vector<double>& along, const MotionOptions& options) {
  const int n = static_cast<int>(usable.size());
  std::vector<Rigid3d> init(n);
  init[anchor] = cam0_from_anchor;
  const Eigen::Quaterniond q_anchor(cam0_from_anchor.rotation);
  for (int k = 1; k < n; ++k) {
    if (k == anchor) continue;
    const double fraction = along[k] / along[anchor];  // > 1 beyond the anchor
    init[k].rotation =
        Eigen::Quaterniond::Identity().slerp(std::min(fraction, 1.0), q_anchor).toRotationMatrix();
    init[k].translation = fraction * cam0_from_anchor.translation;
    if (!usable[k] || k > last) continue;
    const auto from_0 = two_view_from_frame0(tracks, rejected, k, options);
    if (!from_0) continue;
    init[k].rotation = from_0->cam0_from_camk.rotation;
    if (from_0->translation_measured) {
      init[k].translation = fraction * scale * from_0->cam0_from_camk.translation;
    }
  }
  return init;
}

std::optional<Rigid3d> running_cam0_from_camk(const std::vector<Track>& tracks, int k,
                                              double distance_m, const MotionOptions& options) {
  if (!(distance_m > kMinOdometryDistanceM)) return std::nullopt;
  const auto from_0 = two_view_from_frame0(tracks, std::vector<char>(tracks.size(), 0), k, options);
  if (!from_0) return std::nullopt;
  Rigid3d cam0_from_k = from_0->cam0_from_camk;
  if (!from_0->translation_measured) {
    // Too little parallax for the direction: the way the robot drives, if known.
    if (!options.forward_direction) return std::nullopt;
    cam0_from_k.translation = options.forward_direction->normalized();
  }
  cam0_from_k.translation *= distance_m;
  return cam0_from_k;
}

// The adjusted leg into `out`: a pose for every usable frame up to `last` that kMinFrameSupport
// rays support (kNoEstimate otherwise), the points, and the leg's status before the gate (kOk
// when the last usable frame has a pose).
void publish_adjusted(const AdjustedLeg& adjusted, const std::vector<char>& usable, int last,
                      LegMotion* out) {
  const BundleProblem& problem = adjusted.problem;
  const int n = static_cast<int>(usable.size());
  std::vector<int> support(n, 0);
  std::vector<int> frames_of_point(problem.points.size(), 0);
  for (const BundleObservation& obs : problem.observations) {
    ++support[obs.frame];
    ++frames_of_point[obs.point];
  }
  for (int k = 1; k < n; ++k) {
    if (!usable[k] || k > last) continue;
    if (support[k] >= kMinFrameSupport) {
      out->frames[k] = {problem.cam0_from_camk[k], support[k], MotionStatus::kOk};
    } else {
      out->frames[k] = {std::nullopt, support[k], MotionStatus::kNoEstimate};
    }
  }
  out->frames[0].inliers = support[0];
  for (size_t p = 0; p < problem.points.size(); ++p) {
    out->points.push_back({problem.points[p], adjusted.point_track[p], frames_of_point[p]});
  }
  out->status = out->frames[last].status == MotionStatus::kOk ? MotionStatus::kOk
                                                              : MotionStatus::kTooFewTracks;
}

LegPositions leg_positions(const std::vector<double>& odometry_m, int n) {
  LegPositions p;
  if (odometry_m.empty()) {
    for (int k = 0; k < n; ++k) p.along.push_back(n > 1 ? static_cast<double>(k) / (n - 1) : 0.0);
    return p;
  }
  const auto bad = [](const std::string& problem) {
    throw_input_error("odometry", 0, "distance per image", problem);
  };
  if (static_cast<int>(odometry_m.size()) != n) bad("one value per image");
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(odometry_m[k])) bad("must be finite");
    if (k > 0 && odometry_m[k] < odometry_m[k - 1]) bad("must not decrease (a forward leg)");
  }
  p.metric = true;
  p.length_m = odometry_m.back() - odometry_m.front();
  if (!(p.length_m > 0.0)) bad("the last image must be farther than the first");
  for (double d : odometry_m) p.along.push_back((d - odometry_m.front()) / p.length_m);
  return p;
}

// Too few features span the leg for one two-view pair (textureless stretches): poses chained
// frame to frame, the last frame the gauge. nullopt: no start (status in `out`, as it was).
std::optional<LegStart> chained_start(const std::vector<Track>& tracks,
                                      const std::vector<char>& usable, int last,
                                      const LegPositions& positions, const MotionOptions& options) {
  LegStart start{std::vector<Rigid3d>(usable.size()), std::vector<char>(tracks.size(), 0), last,
                 positions.distance_to(last)};
  if (!positions.placed(last) || !chained_initialization(tracks, usable, last, start.scale,
                                                         positions.along, options, &start.init)) {
    return std::nullopt;
  }
  return start;
}

std::optional<LegStart> anchored_start(const std::vector<Track>& tracks,
                                       const std::vector<char>& usable, int last,
                                       const Anchor& anchor, const LegPositions& positions,
                                       const MotionOptions& options, LegMotion* out) {
  const int chosen = feature_count(tracks, anchor, options, out);
  out->chosen_feature_count = chosen;
  const std::vector<int> used(anchor.spanning.begin(), anchor.spanning.begin() + chosen);
  Bearings r0, rl;
  pairs_between(tracks, used, 0, anchor.frame, &r0, &rl);
  RelativePoseSolver used_solver;
  const auto rel = two_view_motion(r0, rl, options, &used_solver);
  if (!rel || rel->report.num_inliers < options.min_tracks) return std::nullopt;
  out->anchor_solver = used_solver;
  out->ransac_inliers = rel->report.num_inliers;
  LegStart start{
      {}, std::vector<char>(tracks.size(), 0), anchor.frame, positions.distance_to(anchor.frame)};
  for (size_t i = 0; i < used.size(); ++i) start.rejected[used[i]] = !rel->report.inlier_mask[i];
  // Frame-0 corners weaker than the chosen count are not used ([IAS-12] §3.3).
  for (size_t i = chosen; i < anchor.spanning.size(); ++i) start.rejected[anchor.spanning[i]] = 1;

  if (median_parallax_deg(*rel, r0, rl) < options.min_parallax_deg) {
    std::vector<int> inlier_tracks;
    for (size_t i = 0; i < used.size(); ++i) {
      if (rel->report.inlier_mask[i]) inlier_tracks.push_back(used[i]);
    }
    rotation_only_frames(tracks, inlier_tracks, usable, out);
    return std::nullopt;
  }
  if (!positions.placed(anchor.frame)) return std::nullopt;
  const Rigid3d cam0_from_anchor =
      Rigid3d{rel->cam1_from_cam0.rotation, start.scale * rel->cam1_from_cam0.translation}
          .inverse();
  start.init = initial_poses(tracks, start.rejected, usable, last, anchor.frame, cam0_from_anchor,
                             start.scale, positions.along, options);
  return start;
}

}  // namespace motion_steps

using namespace motion_steps;  // NOLINT: the steps of this file's public functions

namespace {

// estimate_leg_motion expects options MotionOptions::check passed. Most values it refuses only
// make legs fail, and the tracker's, RANSAC's, the two-view solver's and the bundle adjustment's
// options are refused by those stages; these would hang the feature count (a step below 1) or
// let a wrong leg through the quality gate (a NaN threshold or direction compares false, a
// precision that is not a positive number makes any residual look small).
void expect_checked_options(const MotionOptions& o) {
  constexpr const char* kFunction = "estimate_leg_motion";
  expect_checked(o.feature_count.step >= 1, kFunction, "feature_count.step");
  expect_checked(o.track_precision_px > 0.0 && std::isfinite(o.track_precision_px), kFunction,
                 "track_precision_px");
  expect_checked(!o.forward_direction || o.forward_direction->norm() > 0.0, kFunction,
                 "forward_direction");
  const std::pair<double, const char*> thresholds[] = {
      {o.max_rms_noise_ratio, "max_rms_noise_ratio"},
      {o.max_rms_growth, "max_rms_growth"},
      {o.min_ray_spread_deg, "min_ray_spread_deg"},
      {o.max_direction_deviation_deg, "max_direction_deviation_deg"},
      {o.max_lateral_error, "max_lateral_error"},
      {o.max_progress_error, "max_progress_error"}};
  for (const auto& [value, field] : thresholds)
    expect_checked(!std::isnan(value), kFunction, field);
}

}  // namespace

LegMotion estimate_leg_motion(const std::vector<cv::Mat>& images, const Camera& camera,
                              std::optional<double> distance_m, const MotionOptions& options) {
  if (distance_m && !(*distance_m > 0.0)) {
    throw_input_error("odometry", 0, "distance", "must be > 0");
  }
  const int n = static_cast<int>(images.size());
  const std::vector<double> odometry_m =
      distance_m && n >= 2 ? equally_spaced_odometry(*distance_m, n) : std::vector<double>{};
  return estimate_leg_motion(images, camera, odometry_m, options);
}

int LegMotion::frames_estimated() const {
  return static_cast<int>(std::count_if(frames.begin(), frames.end(), [](const FrameMotion& f) {
    return f.cam0_from_camk.has_value();
  }));
}

void reject_leg_motion(LegMotion* motion, MotionStatus status) {
  motion->status = status;
  withdraw_poses(motion);
}

std::vector<double> equally_spaced_odometry(double distance_m, int num_images) {
  std::vector<double> odometry_m;
  for (int k = 0; k < num_images; ++k) {
    odometry_m.push_back(num_images > 1 ? distance_m * k / (num_images - 1) : 0.0);
  }
  return odometry_m;
}

LegMotionStream::LegMotionStream(const Camera& camera, const MotionOptions& options)
    : camera_(&camera), options_(options), tracker_(camera, options.tracker) {
  expect_checked_options(options_);
}

void LegMotionStream::add(const cv::Mat& image, std::optional<double> odometry_m) {
  const auto t_track = Clock::now();
  if (valid_mask_.empty()) valid_mask_ = camera_->valid_mask();
  usable_.push_back(!image_problem_in(image, previous_, valid_mask_, options_.unusable_stddev));
  previous_ = image;
  tracker_.add(image, usable_.back());
  const int k = frames() - 1;
  if (k == 0) first_odometry_m_ = odometry_m;
  running_pose_.reset();
  if (k > 0 && usable_[0] && usable_.back() && odometry_m && first_odometry_m_) {
    running_pose_ = running_cam0_from_camk(tracker_.result().tracks, k,
                                           *odometry_m - *first_odometry_m_, options_);
  }
  tracking_ms_ += ms_since(t_track);
}

LegMotion LegMotionStream::finish(const std::vector<double>& odometry_m) {
  const int n = static_cast<int>(usable_.size());
  const LegPositions positions = leg_positions(odometry_m, n);
  const std::vector<double>& along = positions.along;
  const MotionOptions& options = options_;
  const Camera& camera = *camera_;
  const std::vector<char>& usable = usable_;
  LegMotion out;
  out.frames.resize(n);
  out.metric = positions.metric;
  if (n < 2) return out;
  for (int k = 0; k < n; ++k) {
    if (!usable[k]) out.frames[k].status = MotionStatus::kUnusableFrame;
  }
  if (!usable[0]) {
    out.status = MotionStatus::kUnusableFrame;  // frame 0 is the reference: nothing to anchor to
    return out;
  }
  out.frames[0] = {Rigid3d{}, 0, MotionStatus::kOk};
  out.tracking = tracker_.take();
  out.tracking_ms = tracking_ms_;  // during the leg, frame by frame
  const std::vector<Track>& tracks = out.tracking.tracks;

  int last = n - 1;
  while (last > 0 && !usable[last]) --last;
  if (last == 0) return out;  // too few tracks: no second usable frame

  const auto t_ransac = Clock::now();
  const Anchor anchor = choose_anchor(tracks, usable, last, options);
  const bool anchored = anchor_model_holds(tracks, anchor, options);
  out.anchor_frame = anchored ? anchor.frame : -1;  // -1: chained initialisation
  const std::optional<LegStart> start =
      anchored ? anchored_start(tracks, usable, last, anchor, positions, options, &out)
               : chained_start(tracks, usable, last, positions, options);
  out.ransac_ms = ms_since(t_ransac);
  if (!start) return out;

  const auto t_ba = Clock::now();
  const AdjustedLeg adjusted = adjust_leg(tracks, start->rejected, start->init, last, start->scale,
                                          start->scale_frame, camera, options, &out);
  out.bundle_adjustment_ms = ms_since(t_ba);
  publish_adjusted(adjusted, usable, last, &out);
  if (out.status == MotionStatus::kOk) {
    // The scale frame lies along[scale frame] of the leg from frame 0, at `scale`.
    const double leg_length = start->scale / along[start->scale_frame];
    out.quality = measure_quality(out, adjusted.problem, angular_residuals(adjusted.problem),
                                  camera, last, leg_length, along, options);
    out.status = judge_leg(out.quality, out.bundle, adjusted.adjusted, options);
  }
  // A wrong solution is worse than none: report it, keep no poses.
  if (out.status != MotionStatus::kOk) withdraw_poses(&out);
  return out;
}

LegMotion estimate_leg_motion(const std::vector<cv::Mat>& images, const Camera& camera,
                              const std::vector<double>& odometry_m, const MotionOptions& options) {
  LegMotionStream stream(camera, options);
  for (const cv::Mat& image : images) stream.add(image);
  return stream.finish(odometry_m);
}

}  // namespace omninav

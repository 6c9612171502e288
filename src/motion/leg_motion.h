#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "common/options.h"
#include "geometry/planar_motion.h"
#include "geometry/ransac.h"
#include "geometry/rigid3.h"
#include "motion/bundle_adjustment.h"
#include "tracking/tracker.h"

namespace omninav {

// [IAS-12] §3.3: choose how many of the strongest features to use from the slope of the outlier
// count (Eq. (5)-(6)).
struct FeatureCountOptions {
  bool automatic = true;
  int step = 10;          // the outlier curve is sampled every `step` features
  int window_a = 40;      // a of Eq. (5), in features
  double slope_t = 0.25;  // t of Eq. (6), outliers per extra feature

  void check() const;
};
void declare_options(OptionTable& t, FeatureCountOptions& o);

struct MotionOptions {
  TrackerOptions tracker;
  RansacOptions ransac;
  // Two-view motion (geometry/planar_motion.h, `--motion`): kAuto draws planar 2-point hypotheses
  // (the robot drives on a floor) and refits six degrees of freedom with the 8-point on their
  // inliers when there are at least eight_point_min_inliers, kept when it explains at least
  // eight_point_min_gain more of the pairs (the motion was not planar); kEightPoint is the papers'
  // path.
  RelativePoseSolver solver = RelativePoseSolver::kAuto;
  int eight_point_min_inliers = 30;
  double eight_point_min_gain = 0.1;
  // The vertical in the camera frame (the camera is mounted z-up; process_leg sets it from the
  // mount), the axis of the planar solver's rotation.
  Eigen::Vector3d up_direction = Eigen::Vector3d::UnitZ();
  // Bundle adjustment knows the robot drives on a floor (motion/bundle_adjustment.h FloorPrior):
  // every frame level with frame 0 and at its height, within these 1-sigma tolerances. Legs with
  // few features otherwise tilt (a mei_640x480 leg angled toward a wall: 0.79 deg off, 0.78 of it
  // tilt). A robot driving straight on an indoor floor pitches and rolls far less within a leg.
  bool floor_prior = true;
  double floor_tilt_sigma_deg = kFloorTiltSigmaDeg;
  double floor_height_sigma = kFloorHeightSigma;  // per unit of the scale frame's distance
  // With the floor prior, the leg is also adjusted as a planar motion (every frame level and at
  // height within these much tighter tolerances), and that level model is kept unless the free
  // one (the tolerances above) lowers the final RMS by more than level_max_rms_excess. Tracks
  // sliding along edges (the aperture problem; corridor corners and door frames) pull the free
  // model's tilt by tenths of a degree for a few percent of RMS; a camera that really tilted
  // leaves the level model's residuals far above its noise.
  bool level_model = true;
  double level_tilt_sigma_deg = 0.02;
  double level_height_sigma = 0.001;
  double level_max_rms_excess = 0.1;
  FeatureCountOptions feature_count;
  BundleOptions bundle;
  int min_tracks = 12;            // spanning frame 0 and the anchor frame
  double min_parallax_deg = 0.3;  // median rotation-compensated ray angle; below: no translation
  double unusable_stddev =
      2.0;  // a frame whose annulus has a smaller grey-level spread is unusable
  double outlier_angle_rad =
      0.008;  // after bundle adjustment, observations worse than this are dropped
  bool bundle_adjustment = true;
  // The robot advances straight during a leg (odometry): the direction it drives in, in the
  // camera frame (from the mount), and how far the estimated translation may deviate from it.
  // Unset: no check.
  std::optional<Eigen::Vector3d> forward_direction;
  double max_direction_deviation_deg = 15.0;
  // Quality gate, applied to every estimated leg; a leg failing a check gets the
  // check's status and no poses. Thresholds calibrated on rendered legs of several cameras
  // (docs/design/motion.md, "The quality gate").
  // Tracking precision (1 sigma per image axis, pixels): over the camera's median px/rad, the
  // angular noise the bundle adjustment's residuals are compared with.
  double track_precision_px = 0.3;
  // Final RMS above this multiple of that noise: the rays are not explained by the poses.
  double max_rms_noise_ratio = 5.0;
  // Final RMS above this multiple of the initial RMS: the adjustment wandered off.
  double max_rms_growth = 1.0;
  // The last frame's inlier rays (residual under outlier_angle_rad): at least this many (fewer
  // say little about their spread), and not all near one plane through the camera centre (the
  // points would then be nearly coplanar with it, the 8-point algorithm's degenerate case):
  // their RMS angle from the best-fitting such plane.
  int min_last_frame_inliers = 8;
  double min_ray_spread_deg = 3.5;
  // Images are taken at equal spacing while driving straight: frame k lies k / (n - 1) of the
  // leg's length from frame 0 (the odometry distance; without it the length the scale frame
  // implies), along forward_direction. Largest allowed deviations, as fractions of the leg's
  // length: of the distance from frame 0, and from the line of travel (with forward_direction).
  double max_progress_error = 0.1;
  double max_lateral_error = 0.1;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, MotionOptions& o);

// The two-view solver's options within MotionOptions.
RelativePoseOptions relative_pose_options(const MotionOptions& options);

// Chooses the solver (`--motion`, `--method seeds`) with the floor prior that goes with it: the
// planar paths (kAuto, kPlanar) know the robot drives on a floor, the papers' 8-point path does
// not.
void set_motion_solver(RelativePoseSolver solver, MotionOptions* options);

enum class MotionStatus {
  kOk,
  kTooFewTracks,             // not enough features survive from the first to the last frame
  kInsufficientTranslation,  // no measurable parallax: rotation only, translation unknown
  kUnusableFrame,            // this frame was missing, blank or repeated (per frame; image_problem)
  kNoEstimate,               // this frame had no observations (per frame)
  kInconsistentMotion,       // the estimate contradicts the odometry (not driving forward, or a
                             // frame off the line of travel)
  // Quality gate (MotionOptions): the leg was estimated but is not trusted; no poses are given.
  kNotConverged,       // bundle adjustment stopped before converging
  kResidualTooLarge,   // final RMS too large for the noise, or above its start
  kPoorCoverage,       // the last frame has too few inlier rays, or all near one plane
  kScaleInconsistent,  // a frame's distance from frame 0 contradicts the odometry spacing
  // Set by the pipeline after the edges (pipeline/floor_check.h): the leg's points lie below the
  // floor, so the odometry counted more distance than was driven (wheel slip).
  kPointsBelowFloor,
};
std::string to_string(MotionStatus status);

struct FrameMotion {
  std::optional<Rigid3d> cam0_from_camk;  // nullopt when not estimated
  int inliers = 0;                        // feature observations supporting this frame
  MotionStatus status = MotionStatus::kNoEstimate;
};

// A triangulated feature point (frame 0) kept after bundle adjustment, with its observations.
struct MotionPoint {
  Eigen::Vector3d position_cam0;
  int track = 0;  // index into tracking.tracks
  int num_frames = 0;
};

// What the quality gate measured on a leg (all zero when no leg was estimated).
struct MotionQuality {
  double expected_noise_rad = 0.0;  // track_precision_px / the camera's median px per radian
  double rms_rad = 0.0;             // RMS angular residual of the final poses and points
  double rms_noise_ratio = 0.0;     // rms_rad / expected_noise_rad
  double rms_growth = 0.0;          // rms_rad / bundle.initial_rms_rad (0: no adjustment)
  int last_frame_inliers = 0;       // the last frame's observations under outlier_angle_rad
  double ray_spread_deg = 0.0;      // RMS angle from the best-fit plane through the centre
  double progress_error = 0.0;      // largest |distance from frame 0 - k/(n-1) of the leg| / leg
  double lateral_error = 0.0;       // largest distance from the line of travel / leg
  double direction_deviation_deg = 0.0;  // last frame's translation from forward_direction
};

// Which floor model the leg's bundle adjustment kept (MotionOptions::level_model).
enum class FloorModel { kNone, kFree, kLevel };
std::string to_string(FloorModel model);

struct LegMotion {
  int frames_estimated() const;  // frames whose cam0_from_camk was estimated
  MotionStatus status = MotionStatus::kTooFewTracks;
  bool metric = false;  // translation in metres (odometry given) or a unit direction
  std::vector<FrameMotion> frames;
  TrackingResult tracking;
  std::vector<MotionPoint> points;
  // Feature-count selection ([IAS-12] Eq. (5)-(6)): the sampled curve and the choice.
  std::vector<int> feature_counts;
  std::vector<int> outlier_counts;
  int chosen_feature_count = 0;
  int anchor_frame = 0;    // the frame paired with frame 0 for the essential matrix;
                           // -1: too few features for any pair, poses chained frame to frame
  int scale_frame = 0;     // the frame held at its odometry distance (the scale gauge)
  int ransac_inliers = 0;  // of that pair
  // The solver whose estimate of that pair was used (kAuto resolves to kPlanar or kEightPoint);
  // unset when the pair gave none (chained initialisation, or no estimate).
  std::optional<RelativePoseSolver> anchor_solver;
  BundleReport bundle;
  FloorModel floor_model = FloorModel::kNone;
  double level_rms_rad = 0.0, free_rms_rad = 0.0;  // both models' final RMS, when both ran
  MotionQuality quality;
  double tracking_ms = 0, ransac_ms = 0, bundle_adjustment_ms = 0;
};

// Why an image carries no motion information: missing (empty), flat (the valid region's
// grey-level spread below `min_stddev`: black, covered, saturated), or repeated (the very pixels
// of `previous`: a stuck camera driver hands out its last image again; two real exposures never
// agree in every pixel, sensor noise sees to that). nullopt: the image is usable.
enum class ImageProblem { kMissing, kFlat, kRepeated };
std::string to_string(ImageProblem problem);
std::optional<ImageProblem> image_problem(const cv::Mat& image, const cv::Mat& previous,
                                          const Camera& camera, double min_stddev);

// Camera motion over one leg: frames cam0_from_camk for every image (frame 0 = identity), from
// tracked features, the 8-point algorithm with RANSAC between the first and last usable frames,
// per-frame initial estimates, and bundle adjustment over the whole leg. With `odometry_m` (per
// image, the distance driven since the first one: metres, not decreasing, the last farther than
// the first) translations are metric and each frame's place along the leg is known (a bump cuts
// the last step short); empty, the images are taken as equally spaced and the scale frame's
// translation is a unit vector. Degenerate input gives a status; so
// does an estimate failing the quality gate (MotionOptions), checked in this order: bundle
// adjustment converged, residuals (kResidualTooLarge), coverage, direction of travel and line of
// travel (kInconsistentMotion), spacing (kScaleInconsistent). A leg that is not kOk keeps no
// poses, except kInsufficientTranslation (rotations only).
// Expects checked options (MotionOptions::check, where they entered: common/error.h
// expect_checked); the odometry is checked here (InputError).
LegMotion estimate_leg_motion(const std::vector<cv::Mat>& images, const Camera& camera,
                              const std::vector<double>& odometry_m, const MotionOptions& options);
// The same, frame by frame as the images arrive (the navigator feeds it during the leg): each
// image's check (image_problem, against the one before it) and its tracking happen in add();
// finish() estimates the motion from them, with the odometry of every frame added, as
// estimate_leg_motion does (which is this stream fed the whole leg). `camera` must outlive it;
// the options are expected checked.
class LegMotionStream {
 public:
  LegMotionStream(const Camera& camera, const MotionOptions& options);
  // The next image, with the odometry's reading when it was taken (metres driven, any origin),
  // if known.
  void add(const cv::Mat& image, std::optional<double> odometry_m = std::nullopt);
  int frames() const { return static_cast<int>(usable_.size()); }
  // The running motion: the last image's pose in frame 0 (cam0_from_camk) from the tracks it
  // shares with frame 0 (the two-view solver, as the final motion initialises its frames) and
  // the odometry's distance, for the work done during the leg (EdgeStream). Not checked like the
  // final motion: whatever uses it checks it against finish()'s. nullopt for frame 0, without
  // odometry or movement, and when too few tracks agree (min_tracks).
  const std::optional<Rigid3d>& running_pose() const { return running_pose_; }
  // Once: the tracks are moved into the result.
  LegMotion finish(const std::vector<double>& odometry_m);

 private:
  const Camera* camera_;
  MotionOptions options_;
  FeatureTracker tracker_;
  cv::Mat valid_mask_;
  cv::Mat previous_;          // the last image added (a repeat of it is unusable)
  std::vector<char> usable_;  // per image added
  std::optional<double> first_odometry_m_;
  std::optional<Rigid3d> running_pose_;
  double tracking_ms_ = 0.0;  // the checks, the tracking and the running poses so far
};
// Below a centimetre the odometry says the robot did not move: no scale to give.
inline constexpr double kMinOdometryDistanceM = 0.01;

// A later stage's verdict on an estimated leg: `status` (not kOk) and no poses, as a leg the
// quality gate rejects.
void reject_leg_motion(LegMotion* motion, MotionStatus status);
// Odometry for images taken at equal spacing over `distance_m` (first to last image).
std::vector<double> equally_spaced_odometry(double distance_m, int num_images);
// The same with images equally spaced over `distance_m` (driven from the first image to the
// last), or at unit scale without it; it too expects checked options.
LegMotion estimate_leg_motion(const std::vector<cv::Mat>& images, const Camera& camera,
                              std::optional<double> distance_m, const MotionOptions& options);

}  // namespace omninav

#pragma once

// The named steps of estimate_leg_motion (leg_motion.cc), declared for their unit tests. Not an
// interface for other modules: use estimate_leg_motion.

#include <optional>
#include <vector>

#include "motion/leg_motion.h"

namespace omninav::motion_steps {

// A scale frame closer to frame 0 than this fraction of the leg (by the odometry) has no
// baseline to scale the motion by: the robot stopped (a bump) before reaching it.
constexpr double kMinAlongFraction = 1e-3;

// Where each image was taken along the leg, as fractions of the whole leg (0 at frame 0, 1 at
// the last): from the odometry per image, or equal spacing without it (unit scale).
struct LegPositions {
  std::vector<double> along;
  bool metric = false;
  double length_m = 0.0;  // the odometry's distance from the first image to the last

  // The odometry's distance from frame 0 to frame k: the scale when k is the scale frame (1
  // without odometry: unit scale).
  double distance_to(int k) const { return metric ? length_m * along[k] : 1.0; }
  // Whether frame k is away from frame 0's place: a scale frame that is not gives no scale (the
  // robot did not move, a bump).
  bool placed(int k) const { return along[k] > kMinAlongFraction; }
};
// Throws InputError naming the odometry on one value per image missing, a value not finite, a
// decreasing one, or a last image no farther than the first.
LegPositions leg_positions(const std::vector<double>& odometry_m, int n);

// image_problem with the camera's valid region given (computed once per leg).
std::optional<ImageProblem> image_problem_in(const cv::Mat& image, const cv::Mat& previous,
                                             const cv::Mat& valid_mask, double min_stddev);

// The frame paired with frame 0 for the two-view motion: the last usable frame, or, when too few
// features survive that long (textureless stretches), the farthest usable frame in the second
// half of the leg that keeps min_tracks of them; with the tracks spanning the pair, strongest (at
// detection) first (empty when no frame keeps enough).
struct Anchor {
  int frame = 0;
  std::vector<int> spanning;
};
Anchor choose_anchor(const std::vector<Track>& tracks, const std::vector<char>& usable, int last,
                     const MotionOptions& options);

// [IAS-12] §3.3: how many of the anchor's strongest spanning features to use, from the slope of
// the outlier count (Eq. (5)-(6)), sampled every feature_count.step features; all of them when
// the count is not automatic, the curve too short, or it gives no choice of min_tracks or more.
// The sampled curve goes to `out`.
int feature_count(const std::vector<Track>& tracks, const Anchor& anchor,
                  const MotionOptions& options, LegMotion* out);

// The bundle adjustment's starting point: every frame's initial pose, the tracks left out, and
// the scale gauge (the frame held at the odometry's distance `scale`).
struct LegStart {
  std::vector<Rigid3d> init;
  std::vector<char> rejected;
  int scale_frame = 0;
  double scale = 1.0;
};

// Frame k's motion from frame 0 by the two-view solver on the tracks seen in both and not
// `rejected` (min_tracks of them, and as many agreeing): cam0_from_camk with a unit translation,
// and whether the parallax (min_parallax_deg) measures that translation's direction.
struct FrameFromZero {
  Rigid3d cam0_from_camk;
  bool translation_measured = false;
};
std::optional<FrameFromZero> two_view_from_frame0(const std::vector<Track>& tracks,
                                                  const std::vector<char>& rejected, int k,
                                                  const MotionOptions& options);

// The running motion of frame k (LegMotionStream::running_pose): the two-view solver on the tracks
// frame k shares with frame 0 (min_tracks of them agreeing), its translation direction (the
// forward direction when the parallax is below min_parallax_deg) at the odometry's `distance_m`
// from frame 0. nullopt below kMinOdometryDistanceM or with too few tracks.
std::optional<Rigid3d> running_cam0_from_camk(const std::vector<Track>& tracks, int k,
                                              double distance_m, const MotionOptions& options);

// Rays a rotation-only frame is fitted to (Kabsch needs 2; one more to check itself).
constexpr int kMinRotationRays = 3;

// No measurable translation: every usable frame that sees kMinRotationRays of the anchor pair's
// inlier tracks gets its rotation (Kabsch on their rays) and no made-up translation; those frames
// and the leg get kInsufficientTranslation.
void rotation_only_frames(const std::vector<Track>& tracks, const std::vector<int>& inlier_tracks,
                          const std::vector<char>& usable, LegMotion* out);

// Initial poses from the anchor's: frames interpolated along the leg at constant speed (beyond
// the anchor, extrapolated), each replaced by its own two-view motion with frame 0 where enough
// unrejected frame-0 tracks support one (its translation only with measurable parallax).
std::vector<Rigid3d> initial_poses(const std::vector<Track>& tracks,
                                   const std::vector<char>& rejected,
                                   const std::vector<char>& usable, int last, int anchor,
                                   const Rigid3d& cam0_from_anchor, double scale,
                                   const std::vector<double>& along, const MotionOptions& options);

// The papers' path: the feature-count rule ([IAS-12] Eq. (5)-(6)), the two-view motion of frame 0
// and the anchor with RANSAC, then every frame's initial pose from the anchor's, the anchor the
// gauge. nullopt: no start, its status in `out` (too few inliers; the rotation-only case, a median
// parallax below min_parallax_deg, whose rotations go to `out`; an anchor the robot never moved
// away from).
std::optional<LegStart> anchored_start(const std::vector<Track>& tracks,
                                       const std::vector<char>& usable, int last,
                                       const Anchor& anchor, const LegPositions& positions,
                                       const MotionOptions& options, LegMotion* out);

// The leg's bundle problem: every track seen in two or more frames (not `skip`ped, ending by
// frame `last`), triangulated from its first and last frames with the poses `cam0_from_camk`;
// tracks that do not triangulate in front of both cameras with some parallax, or whose rays the
// triangulated point misses by far in any frame, are left out. `point_track[p]` is point p's track.
struct LegProblem {
  BundleProblem problem;
  std::vector<int> point_track;
};
LegProblem build_problem(const std::vector<Track>& tracks, const std::vector<char>& skip,
                         const std::vector<Rigid3d>& cam0_from_camk, int last, double scale,
                         int scale_frame, const MotionOptions& options);

struct AdjustedLeg : LegProblem {
  BundleReport report;
  bool adjusted = false;  // false: bundle adjustment off, or nothing to adjust
};

// Bundle adjustment of the leg from the initial poses: adjust (with the free floor prior, if
// any), drop the tracks with any observation off by more than outlier_angle_rad, rebuild the
// problem from the adjusted poses and adjust again. With the floor prior, the second adjustment
// runs twice on the same observations: free (MotionOptions::floor_*) and level (level_*, a
// planar motion); the level one is kept unless the free one's final RMS is lower by more than
// level_max_rms_excess: the rays then say the camera really tilted. The report, the scale frame
// and the floor model go to `out`.
AdjustedLeg adjust_leg(const std::vector<Track>& tracks, const std::vector<char>& rejected,
                       const std::vector<Rigid3d>& init, int last, double scale, int scale_frame,
                       const Camera& camera, const MotionOptions& options, LegMotion* out);

// The quality gate's verdict on an estimated leg: the first check it fails, in the order of
// MotionOptions (convergence, residuals, coverage, direction and line of travel, spacing), or
// kOk.
MotionStatus judge_leg(const MotionQuality& q, const BundleReport& bundle, bool adjusted,
                       const MotionOptions& options);

}  // namespace omninav::motion_steps

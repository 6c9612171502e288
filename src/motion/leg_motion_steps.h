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

// Which frames carry motion information (image_problem, each against the frame before it);
// unusable ones get their status in `out`.
std::vector<char> usable_frames(const std::vector<cv::Mat>& images, const Camera& camera,
                                const MotionOptions& options, LegMotion* out);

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

// The bundle adjustment's starting point: every frame's initial pose, the tracks left out, and
// the scale gauge (the frame held at the odometry's distance `scale`).
struct LegStart {
  std::vector<Rigid3d> init;
  std::vector<char> rejected;
  int scale_frame = 0;
  double scale = 1.0;
};

// The quality gate's verdict on an estimated leg: the first check it fails, in the order of
// MotionOptions (convergence, residuals, coverage, direction and line of travel, spacing), or
// kOk.
MotionStatus judge_leg(const MotionQuality& q, const BundleReport& bundle, bool adjusted,
                       const MotionOptions& options);

}  // namespace omninav::motion_steps

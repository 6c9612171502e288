#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "camera/calibration.h"
#include "common/options.h"
#include "geometry/rigid3.h"

namespace omninav {

// Where an edge seen below the horizon stands, told by a second image taken from elsewhere (an
// extension to the papers): the floor boundary takes the first edge along an azimuth for where
// the floor ends, and on a glossy floor that edge may be a reflection, the mirror image of a lamp
// or a ceiling's edge, which lies below the floor. Along the ray of an edge pixel now, a point on
// the floor, one above it and one below it project to different places in the earlier image: the
// earlier image's edges near those places say which it is. A lamp's reflection moves across the
// images as a point far below the floor would; a box's foot as the floor does; its top as a point
// above.
struct ParallaxOptions {
  // An edge of the earlier image within this of a hypothesis's pixel matches it (reference scale).
  double match_px = 1.5;
  // Hypotheses within this of the floor's pixel count as the floor (reference scale).
  double floor_px = 2.5;
  // A pixel is told only when the below-floor stretch of its curve in the earlier image (from the
  // floor to the farthest depth) is this long: along the direction of travel far ahead, and for
  // a line parallel to it, the images do not differ.
  double min_span_px = 6.0;
  // Below means at least this many camera heights below the floor: the odometry's error (a
  // wheel's slip counts distance not driven) moves the floor's own edges a little below it; a
  // reflection of a lamp or a ceiling lies as far below as the lamp is high.
  double min_depth_heights = 0.5;
  // An edge whose hypotheses hold at this fraction of them all lies along its own curve (a line
  // parallel to the way): untold.
  double max_hit_fraction = 0.6;
  // Near the line the camera moved along (within tip_max_azimuth_deg of it, ahead or behind), an
  // edge running along that line (a lamp's reflection straight ahead, a chair's leg) lies along
  // its own curve, but where it ends shows: the floor boundary's edge is the nearest along its
  // azimuth, the end of what it belongs to, and that end is where the deepest hypothesis of the
  // first run of those holding is seen, when at least tip_min_misses hypotheses beyond it find no
  // edge at all (a line that runs on, a wall's foot, ends at the ray's own direction instead).
  double tip_max_azimuth_deg = 30.0;
  int tip_min_misses = 3;
  // Hypotheses nearer than this to the camera's axis are inside the robot: not tested (seen from
  // the earlier place they fall near the way's far end, where edges crowd).
  double min_distance_m = 0.15;
  // The floor's hypotheses holding, with at least this many holding off the floor on both sides
  // of them: a line along the way (the floor's own or a reflection's), untold.
  int line_run = 2;
  int samples = 48;  // hypotheses on each side of the floor
  // The floor boundary trusts the parallax only when at least this many bins' nearest edges are
  // seen on the floor by it: the floor's own edges confirm the motion (a robot held back, its
  // odometry counting distance not driven, would put them below the floor).
  int min_floor_bins = 30;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, ParallaxOptions& o);

// The earlier image and where the robot was then: `earlier_from_now` maps the robot frame now to
// the robot frame then (z up, at the floor).
struct EarlierView {
  cv::Mat image;
  Rigid3d earlier_from_now;
};

enum class Standing { kUntold, kOnFloor, kAbove, kBelow };

// The test against one earlier image; build once, classify many rays.
class ParallaxTest {
 public:
  // `earlier_edges`: each earlier image's edge map, made as the floor boundary makes its own (the
  // same thresholds and chains). A hypothesis matches when every earlier image shows an edge
  // where it would be seen (multi-baseline: repeated structures, a row of lamps along the way,
  // match one image by chance, not all). `calib` must outlive the test.
  ParallaxTest(const std::vector<EarlierView>& earlier, const std::vector<cv::Mat>& earlier_edges,
               const Calibration& calib, const ParallaxOptions& options);

  // Where the edge along `ray_robot` (a ray from the camera now, robot frame now) stands.
  // `unmoved`, when given: whether every earlier image also shows an edge on the ray's own
  // direction, as when the camera did not move (an edge along its epipolar curve aside).
  Standing classify(const Eigen::Vector3d& ray_robot, bool* unmoved = nullptr) const;

 private:
  struct View {
    Rigid3d cam_then_from_robot_now;
    Eigen::Vector3d baseline;  // the camera's centre then less its centre now, robot frame now
    cv::Mat distance;          // CV_32F: to the nearest earlier edge, pixels
  };
  enum class Hit { kNone, kFloor, kOff, kUnmoved };  // kUnmoved: at the ray's own direction
  // Whether `ray_robot` lies within tip_max_azimuth_deg of the line every view's camera moved
  // along (ParallaxOptions::tip_max_azimuth_deg).
  bool near_travel_line(const Eigen::Vector3d& ray_robot) const;
  // Where the edge ends along its own curve, from the hypotheses ordered by s (nearest first).
  Standing standing_of_tip(const std::vector<std::pair<double, Hit>>& hyp,
                           double min_below_s) const;
  // Whether the floor's hypotheses that hold are part of a run that goes on off the floor on
  // both sides (ParallaxOptions::line_run).
  bool floor_run_is_a_line(const std::vector<std::pair<double, Hit>>& hyp) const;
  struct Match {
    bool edge;        // the earlier view shows an edge where the point is seen
    double to_floor;  // how far (pixels) that is from where the ray's floor point is seen
    double to_far;    // ... and from where the ray's direction is (no parallax)
  };
  // The match of the robot-frame-now point `p_now` in a view; nullopt where it is not seen.
  std::optional<Match> match(const View& v, const Eigen::Vector3d& p_now,
                             const Eigen::Vector2d& floor_px, const Eigen::Vector2d& far_px) const;

  const Calibration& calib_;
  ParallaxOptions options_;
  Eigen::Vector3d camera_now_;  // the camera's centre, robot frame now
  std::vector<View> views_;
};

}  // namespace omninav

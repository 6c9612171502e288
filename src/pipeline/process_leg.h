#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "common/options.h"
#include "edges/edge_points.h"
#include "edges/floor_boundary.h"
#include "motion/leg_motion.h"
#include "navigation/heading_decision.h"
#include "pipeline/floor_check.h"
#include "pipeline/swept_body.h"
#include "planes/plane_reconstruction.h"

namespace omninav {

// One stop's worth of input: the images captured while advancing (in order), their names (for
// reports), and the odometry distance driven between the first and the last image, if known.
struct Leg {
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  // Per image, the odometry's distance driven since the first image (metres; see
  // estimate_leg_motion); empty without odometry (the images taken as equally spaced over
  // assumed_leg_length_m).
  std::vector<double> odometry_m;
  // Per image, its time stamp (seconds, as the recording gives it; a ROS bag's header stamps);
  // empty when unknown (a folder of images). Reports only.
  std::vector<double> stamps_s;
};

// The longest leg an option may ask for (a stop's advance, an assumed or cautious leg), metres.
inline constexpr double kMaxOptionLegM = 100.0;

struct PipelineOptions {
  MotionOptions motion;
  EdgeOptions edges;
  // A leg without odometry is taken to be this long: its translations are scaled to it, so that
  // every stage measures in (assumed) metres.
  double assumed_leg_length_m = 1.25;
  PlaneOptions planes;
  double planes_max_depth_sigma_m = 0.03;  // edge points less certain than this do not make planes
  DecisionOptions decision;
  // Extension to the papers: edge pixels that gave no 3-D point (ambiguous or lost) and look down
  // at the floor (at least this far below the horizon) are placed where their ray meets the floor
  // (the camera's height is known from the calibration) and join the edge points that planes are
  // built from. Driving parallel to a wall, its floor boundary is exactly such an edge and would
  // otherwise leave the wall unseen.
  bool unmeasured_floor_edges = true;
  // Plane points higher than this above the floor cannot block the robot (ceiling, lamps' glare,
  // the tops of walls) and are left out of the decision.
  double max_obstacle_height_m = 1.5;
  // Points deeper than this below the floor are mirror images (a glossy floor's reflections of
  // the lamps and the ceiling), no obstacles.
  double mirror_depth_m = 0.3;
  double floor_edge_min_depression_deg = 10.0;
  // Extension to the papers: what stands in the way need not be a plane. Measured edge points
  // whose depth sigma is within `obstacle_edge_max_relative_sigma` of their distance, higher above
  // the floor than `obstacle_edge_min_height_m` plus twice their height's uncertainty and not
  // higher than max_obstacle_height_m, join the decision's points: a table top's front edge (its
  // middle lies near the direction of travel, too uncertain for the planes), chair legs, a bin's
  // rim, a person's outline. Edges on the floor (markings, shadows) stay out.
  bool edge_points_in_decision = true;
  double obstacle_edge_min_height_m = 0.05;
  double obstacle_edge_max_relative_sigma = 0.05;
  // A kept triangle whose three corners all lie within this of the floor (robot frame at the last
  // image) lies on the floor. It blocks the robot only as an obstacle's foot (a plain wall's foot
  // is often all its planes show), and no ray is ever seen through the floor, so the visibility
  // constraint cannot refute it. The decision tests it instead against what would stand on it:
  // a measured edge point seen past it lower than max_obstacle_height_m shows that the floor goes
  // on (a floor marking, a threshold, a step of the lighting across an opening), and its points
  // stay out of the decision (still in the planes and the map).
  double floor_triangle_height_m = 0.03;
  // Extension to the papers: the test above (off: every kept triangle enters the decision).
  bool refute_floor_triangles = true;
  // Extension to the papers: free means seen to be floor. The floor's boundary in the last image
  // (edges/floor_boundary.h) joins the decision's points: one point per azimuth bin where the
  // floor ends within the search range; bins where no boundary was seen take the nearer distance
  // seen at the ends of their run (`unseen_floor_distance_m` when nothing was seen at all). Without
  // it, a closed door whose foot barely contrasts with the floor leaves a door-sized gap in the
  // wall's planes that the decision takes for an opening.
  bool floor_boundary_in_decision = true;
  FloorBoundaryOptions floor_boundary;
  // Extension to the papers: the floor boundary of an image of a leg (its last, and each one the
  // early stop looks at) is told by the parallax against the latest image at least
  // `floor_parallax_baseline_m` before it (the first when none is; by the odometry, the leg driven
  // straight): what moves as a point below the floor does is a reflection and not floor evidence
  // (edges/floor_parallax.h). Off: one image's edges alone.
  bool floor_parallax = true;
  double floor_parallax_baseline_m = 0.3;
  double unseen_floor_distance_m = 0.5;
  // How far the floor must be seen; unset: the decision's search range. (With an unlimited
  // search range the floor's boundary is always somewhere; the papers' 2 m is then the sensible
  // reach of this test.)
  std::optional<double> floor_boundary_range_m;
  // Extension to the papers: a metric leg whose points lie below the floor is rejected
  // (kPointsBelowFloor): its odometry counted distance that was not driven.
  FloorCheckOptions floor_check;
  // Extension to the papers: a metric leg's edge points inside the body the robot swept, above
  // obstacle_edge_min_height_m (lower: the floor it drove over) and not above
  // max_obstacle_height_m, are removed (pipeline/swept_body.h).
  SweptBodyOptions swept_body;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, PipelineOptions& o);

struct LegResult {
  LegMotion motion;
  EdgeResult edges;        // empty unless the motion was estimated
  FloorCheck floor_check;  // of a metric leg's edges
  int swept_points = 0;    // edge points removed inside the robot's swept body (swept_body)
  std::vector<Eigen::Vector3d> plane_points;  // points planes are built from (frame 0, metres)
  PlaneResult planes;                         // triangles index plane_points
  std::vector<Eigen::Vector2d>
      floor_points;              // plane points on the floor, robot frame at the last image, metres
  int floor_edge_points = 0;     // plane points from unmeasured floor edges
  int obstacle_edge_points = 0;  // edge points in the decision (edge_points_in_decision)
  // ... those points themselves (in floor_points too), robot frame at the last image: measured
  // edges standing in the way (a table top's edge, a chair's seat), without the plane samples.
  std::vector<Eigen::Vector2d> obstacle_edges;
  int floor_triangles = 0;  // kept triangles on the floor seen past (markings: not in the decision)
  // Measured edge points on the floor's boundary ([Textureless-Nav] Fig. 16): within
  // floor_triangle_height_m of the floor, where something stands on the textureless floor.
  int floor_boundary_edge_points = 0;
  FloorBoundary floor_boundary;  // in the last image (robot frame there)
  HeadingDecision decision;
  double planes_ms = 0.0, decision_ms = 0.0;
  double total_ms = 0.0;
};

// A plane point (robot frame, metres) as the decision sees it: on the floor plan, or none when it
// is too high to block the robot (PipelineOptions::max_obstacle_height_m).
std::optional<Eigen::Vector2d> obstacle_point(const Eigen::Vector3d& robot_point,
                                              const PipelineOptions& options);

// The floor boundary's points for the decision (floor_boundary_in_decision): one per bin whose
// floor distance, unseen runs filled (FloorBoundary::filled_distance_m with
// unseen_floor_distance_m), ends within floor_boundary_range_m (default: the decision's range).
// Robot frame, metres. process_leg adds them; the navigator decides on them alone when a leg's
// motion could not be estimated.
std::vector<Eigen::Vector2d> floor_boundary_points(const FloorBoundary& boundary,
                                                   const PipelineOptions& options);

// The look at one image that needs no motion (the look before a leg, each image during it, the
// leg's last): its floor boundary (edges/floor_boundary.h) with the pipeline's options; empty for
// an empty image. The one way the navigator and the reports see an image's floor.
FloorBoundary look_at_floor(const cv::Mat& image, const Calibration& calib,
                            const PipelineOptions& options, const FloorLook& look = {});

// The earlier images the floor boundary of a leg's image `index` is told against
// (PipelineOptions::floor_parallax): the latest at least floor_parallax_baseline_m back and the
// latest at least half that back (the first when none is), from the images and their odometry
// (distance driven since the first, straight ahead); none without odometry, or when the robot had
// not moved.
std::vector<EarlierView> earlier_in_leg(const std::vector<cv::Mat>& images,
                                        const std::vector<double>& odometry_m, size_t index,
                                        const PipelineOptions& options);
// look_at_floor of a leg's image `index`, with the parallax against earlier_in_leg;
// `motion_measured`: the leg's motion was estimated (FloorLook::motion_measured).
FloorBoundary look_at_floor_in_leg(const Leg& leg, size_t index, const Calibration& calib,
                                   const PipelineOptions& options, bool motion_measured = false);

// The whole perception pipeline for one stop: camera motion, 3-D edge points, planes, and the
// heading decision relative to the robot's heading at the last image. `omninav process` and the
// closed loop both call this.
// `robot`: the body the decision keeps clear of obstacles.
// Expects a checked robot and options (RobotGeometry::check, PipelineOptions::check, where they
// entered: common/error.h expect_checked); the leg's odometry is checked here (InputError).
LegResult process_leg(const Leg& leg, const Calibration& calib, const RobotGeometry& robot,
                      const PipelineOptions& options);

// process_leg as the leg's images arrive (the navigator feeds it while the robot drives): each
// image's motion work (its check, its tracking and the running motion) and, with odometry, the
// edges' following along the running motion's curves (EdgeStream) happen in add(); finish() does
// the rest on the same leg (its images, the ones added, and its odometry). process_leg is this
// stream fed a whole leg. `calib`, `robot` and `options` must outlive it; expects them checked.
class LegStream {
 public:
  LegStream(const Calibration& calib, const RobotGeometry& robot, const PipelineOptions& options);
  // The next image, with the odometry's reading when it was taken (metres driven, any origin;
  // without it the edges wait for the final motion).
  void add(const cv::Mat& image, std::optional<double> odometry_m = std::nullopt);
  int images() const { return motion_.frames(); }
  LegResult finish(const Leg& leg);  // once

 private:
  const Calibration& calib_;
  const RobotGeometry& robot_;
  const PipelineOptions& options_;
  MotionOptions motion_options_;  // options.motion for this mount
  LegMotionStream motion_;
  EdgeStream edges_;
};

// The points planes are built from: the edge points whose depth is certain enough, and (with
// `unmeasured_floor_edges`) the unmeasured floor edges placed on the floor, but for those in
// `mirrored` (frame 0's mirror images, FloorBoundary::reflection_mask; CV_8UC1). Frame 0, metres.
std::vector<Eigen::Vector3d> plane_input_points(const EdgeResult& edges, const Calibration& calib,
                                                const PipelineOptions& options,
                                                int* floor_edge_points = nullptr,
                                                const cv::Mat& mirrored = {});

// A leg estimated without odometry has unit scale (its scale frame's translation is a unit
// vector). This scales it to metres once, right after the motion, by assuming the leg was
// `assumed_leg_length_m` long from the first image to the last, the images equally spaced (the
// scale frame k of n then lies k / (n - 1) of that from frame 0): every frame's translation and
// every motion point. `metric` stays false, so that callers know the scale was assumed, not
// measured. A metric leg, or one that is not kOk, is left as it is.
void assume_leg_length(double assumed_leg_length_m, int num_images, LegMotion* motion);

}  // namespace omninav

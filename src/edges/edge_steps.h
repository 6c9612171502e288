#pragma once

// The steps of measure_edges (edges/edge_points.h), one function each, declared here for their
// unit tests. Internal to the edges module: other modules call measure_edges only.
//
// One edge pixel p0 of frame 0, with ray r0, is followed frame by frame along its epipolar curve
// ([Textureless-Nav] §III.B and Fig. 8: template matching "along an epipolar line, which is a line
// of sight from one viewpoint projected to the other image frame"). The line of sight is sampled in
// inverse depth rho: in frame k, with camk_from_cam0 = (R, t), the point at depth 1/rho along r0
// lies along R r0 + rho t, linear in rho.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "camera/camera.h"
#include "edges/edge_points.h"
#include "geometry/rigid3.h"

namespace omninav::edge_steps {

// A zero-mean, unit-norm template of (2r+1)^2 bilinear samples around a sub-pixel position.
class Patch {
 public:
  explicit Patch(int radius);

  // Samples `image` (CV_32F) around q; false when it does not fit or is flat.
  bool sample(const cv::Mat& image, const Eigen::Vector2d& q);
  // Zero-mean normalised cross-correlation with another sampled patch, in [-1, 1].
  float zncc(const Patch& other) const;

 private:
  int r_, n_;
  std::vector<float> v_;
};

// A frame of the leg with a motion, and that motion.
struct FramePose {
  int frame;
  Rigid3d camk_from_cam0;
};

// The epipolar curve of a frame-0 ray in frame k: the pixels of R r0 + rho t over inverse depth
// rho (1 / metres). It bends (a mirror's image of a line of sight), so it is
// sampled rather than intersected.
class EpipolarCurve {
 public:
  EpipolarCurve(const Camera& camera, const Eigen::Vector3d& ray0, const Rigid3d& camk_from_cam0);

  // The pixel of the point at inverse depth rho, or nullopt outside the valid region.
  std::optional<Eigen::Vector2d> pixel(double rho) const;
  // The curve's length in pixels over [rho_lo, rho_hi], summed over kCurveLengthChords chords
  // (chords whose ends leave the valid region are skipped).
  double length_px(double rho_lo, double rho_hi) const;
  // Samples for [rho_lo, rho_hi] at about `spacing_px` apart along the curve, clamped to
  // [kMinCurveSamples, kMaxCurveSamples].
  int num_samples(double rho_lo, double rho_hi, double spacing_px) const;
  // Pixels per unit of inverse depth at rho (a forward difference of kGainStep relative), or
  // nullopt when either end leaves the valid region.
  std::optional<double> gain_px(double rho) const;

 private:
  const Camera* camera_;
  Eigen::Vector3d rotated_ray_;  // R r0
  Eigen::Vector3d translation_;  // t
};

// The matching score along a window [rho_lo, rho_hi] of a curve, at evenly spaced inverse depths.
struct CurveScores {
  std::vector<double> rhos;
  std::vector<double> scores;  // ZNCC, or kNoScore where the curve has no usable pixel
  std::vector<Eigen::Vector2d> pixels;
  double rho_lo = 0.0;  // the window: rhos[i] = rho_lo + (rho_hi - rho_lo) i / (n - 1)
  double rho_hi = 0.0;
};

// Scores `templ` against `frame` (CV_32F) along the curve over [rho_lo, rho_hi]; `scratch` is a
// patch of the template's radius, reused to avoid allocation.
void score_curve(const EpipolarCurve& curve, double rho_lo, double rho_hi, double spacing_px,
                 const cv::Mat& frame, const Patch& templ, Patch* scratch, CurveScores* out);

// A local maximum of the score along the curve.
struct Peak {
  double rho = 0.0;  // refined to sub-sample by a parabola through it and its neighbours
  float score = 0.0f;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // of the sample (not refined)
  bool at_window_edge = false;  // the maximum is the window's first or last sample: the true
                                // peak lies outside the window, its rho is not usable
};

// The local maxima scoring at least `min_score`, best first. A plateau counts once, at its last
// sample (the refinement then moves it back by half a step).
void find_peaks(const CurveScores& scores, double min_score, std::vector<Peak>* peaks);

// --- The ambiguity rules: when an edge pixel's depth cannot be told from the images. ---

// What the geometry alone says about an edge pixel, before any matching.
enum class CurveGeometry {
  kCrosses,        // the edge crosses its epipolar curve: matching can locate it
  kAlongBaseline,  // the ray runs along the baseline: no epipolar plane, no parallax
  kAlongCurve,     // rule 0: the edge runs within min_edge_curve_angle_deg of its curve
  kOffImage,       // the curve's direction at p0 cannot be found (it leaves the valid region)
};

// Rule 0 ([Textureless-Nav] Fig. 9, "the epipolar line coincides with the boundary"): an edge whose
// direction is close to the curve's matches equally well all along it. `gradient` is the unit
// image gradient at p0, `baseline` the position of the leg's last camera in frame 0.
CurveGeometry edge_curve_geometry(const Camera& camera, const Eigen::Vector2d& p0,
                                  const Eigen::Vector3d& ray0, const Eigen::Vector2d& gradient,
                                  const Eigen::Vector3d& baseline, double min_sin_edge_curve);

// The first frame's peaks that start hypotheses: within hypothesis_margin of the best, not at the
// window's edge, each at least ambiguity_separation_px from those already chosen (best first).
std::vector<Peak> hypothesis_starts(const std::vector<Peak>& peaks, const EdgeOptions& options);

// Rule 1: more than max_hypotheses starts: a repetitive pattern along the curve ("too many
// candidates", [Textureless-Nav] §V).
bool too_many_hypotheses(const std::vector<Peak>& starts, const EdgeOptions& options);

// Rule 2 (later frames, small windows): a second peak within ambiguity_margin of the best and at
// least ambiguity_separation_px from it: the edge slides along the curve here. `peaks` best first.
bool two_peaks_alike(const std::vector<Peak>& peaks, const EdgeOptions& options);

// One depth hypothesis of an edge pixel, followed frame by frame.
struct Hypothesis {
  double rho = 0.0;   // inverse depth of the last match
  double gain = 0.0;  // pixels per unit inverse depth there (sizes the next search window)
  Patch templ;        // the appearance at the last match
  int matched = 0;    // frames matched, frame 0 not counted
  int last_frame = 0;
  float score = 0.0f;  // of the last match
  bool alive = true;
  // Every match (frame, inverse depth), in order, and what the last one was searched from: the
  // match before it (inverse depth and gain; the first match's own) and that match's appearance.
  // EdgeStream checks the matches against the final motion and matches the last frame again.
  std::vector<std::pair<int, double>> matches;
  double before_rho = 0.0, before_gain = 0.0;
  Patch before_templ;
};
// The hypothesis followed through most frames (the higher last score among equals), or nullptr.
const Hypothesis* furthest_hypothesis(const std::vector<Hypothesis>& hypotheses);

// Rule 3: another hypothesis followed as far as the winner, at an inverse depth more than
// kDistinctDepthFraction away: two different edges, the data cannot tell which one this is.
bool distinct_depths_tie(const std::vector<Hypothesis>& hypotheses, const Hypothesis& winner);

// --- Following one edge pixel through the leg. ---

// Buffers one thread reuses from pixel to pixel.
struct FollowScratch {
  explicit FollowScratch(int patch_radius) : candidate(patch_radius) {}
  Patch candidate;
  CurveScores scores;
  std::vector<Peak> peaks;
};

struct Track {
  bool ambiguous = false;          // rules 1-3
  std::optional<Hypothesis> best;  // the furthest hypothesis, when not ambiguous
};

// One edge pixel followed frame by frame (follow_edge feeds it the leg's frames in order): the
// first frame searches the whole [rho_min, rho_max] and starts a hypothesis at every peak close to
// the best; later frames (longer baselines) search a window of search_px around each hypothesis
// and keep those that go on matching.
struct EdgeFollower {
  std::vector<Hypothesis> hyps;
  bool started = false;    // a first frame was searched
  bool ended = false;      // no hypothesis is alive, or the pixel is ambiguous
  bool ambiguous = false;  // rules 1 and 2
};

// The follower's step into frame fp.frame (CV_32F `frame`, the camera's motion `fp`): nothing once
// it has ended. `templ` is the pixel's appearance in frame 0; `options` at the camera's scale.
void follow_frame(const Camera& camera, const cv::Mat& frame, const FramePose& fp,
                  const Eigen::Vector3d& ray0, const Patch& templ, double rho_min, double rho_max,
                  const EdgeOptions& options, FollowScratch* scratch, EdgeFollower* follower);

// What the followed frames say: ambiguous (rules 1-3) or the furthest hypothesis, if any.
Track follower_track(const EdgeFollower& follower);

// Follows the edge pixel with ray `ray0` and template `templ` (sampled in frame 0) through
// `poses`, in order (an EdgeFollower fed them). `frames` are CV_32F, indexed by FramePose::frame.
Track follow_edge(const Camera& camera, const std::vector<cv::Mat>& frames,
                  const std::vector<FramePose>& poses, const Eigen::Vector3d& ray0,
                  const Patch& templ, double rho_min, double rho_max, const EdgeOptions& options,
                  FollowScratch* scratch);

// The outcome of a window search along a curve (a later frame's step, or rematch_last): a match,
// two peaks alike (rule 2), or no peak inside the window.
enum class WindowMatch { kMatched, kAmbiguous, kLost };

// Matches `h`'s last frame again along `curve` (that frame's curve under another motion: the
// leg's final one), as its last step searched it: a window of search_px around the match before
// it, with that match's appearance. kMatched updates rho, gain and score; kAmbiguous is rule 2;
// kLost: no peak inside the window.
WindowMatch rematch_last(const EpipolarCurve& curve, const cv::Mat& frame, double rho_min,
                         double rho_max, const EdgeOptions& options, FollowScratch* scratch,
                         Hypothesis* h);

// How far apart (pixels, across `final_curve`) the two curves of one frame place the point at
// inverse depth rho; nullopt when either leaves the valid region.
std::optional<double> curve_offset_px(const EpipolarCurve& running_curve,
                                      const EpipolarCurve& final_curve, double rho);

// --- Depth and its uncertainty. ---

// The 1-sigma depth uncertainty of a match at inverse depth rho: the matching precision
// localization_sigma_px moves rho by sigma_px / gain, the depth by that over rho^2 (d = 1/rho);
// the motion's angular uncertainty shifts the parallax by about motion_angle_sigma_deg, a
// relative depth error of sigma / parallax (capped at kMinParallaxForSigmaRad). Independent, so
// they add in quadrature.
double depth_sigma(double rho, double gain_px, double parallax_rad, const EdgeOptions& options);

// The angle between the frame-0 ray and the ray from another camera centre (in frame 0) to the
// point at `position`: the parallax the depth rests on.
double parallax_rad(const Eigen::Vector3d& ray0, const Eigen::Vector3d& position,
                    const Eigen::Vector3d& last_centre);

// The 3-D point of a followed edge: depth 1/rho along r0, parallax against the last matched
// frame's camera centre `last_centre` (in frame 0), the depth sigma.
EdgePoint edge_point(const Eigen::Vector2d& p0, const Eigen::Vector2d& gradient,
                     const Eigen::Vector3d& ray0, const Hypothesis& best,
                     const Eigen::Vector3d& last_centre, const EdgeOptions& options);

// --- The search's fixed choices, each with its reason. ---

// The curve's length in pixels, from this many chords: enough to size the sampling of a curve
// that bends across a mirror image.
inline constexpr int kCurveLengthChords = 8;
// Samples along one search window: at least three (a peak needs two neighbours), at most 800 (a
// whole-range search on a long curve; beyond it the spacing grows instead).
inline constexpr int kMinCurveSamples = 3;
inline constexpr int kMaxCurveSamples = 800;
// A score below any ZNCC (which lies in [-1, 1]): no sample at this place of the curve.
inline constexpr double kNoScore = -2.0;
// The relative step in inverse depth at which a match's pixels-per-inverse-depth gain is measured.
inline constexpr double kGainStep = 1e-3;
// Added to that step so that it is never zero (rho = 0 is the point at infinity).
inline constexpr double kMinGainStep = 1e-9;
// The gain a search window is sized by is at least this: a curve that does not move with depth
// gets the whole range rather than a division by zero.
inline constexpr double kMinGain = 1e-9;
// Two hypotheses followed equally far whose inverse depths differ by more than this fraction are
// different edges: the data cannot tell which one this pixel sees.
inline constexpr double kDistinctDepthFraction = 0.1;
// The smallest parallax (radians) the depth's motion term divides by: a point seen along the
// baseline has an unbounded depth uncertainty, capped here (and refused by min_parallax_deg).
inline constexpr double kMinParallaxForSigmaRad = 1e-3;
// |baseline x r0| below this: the ray lies along the baseline and spans no epipolar plane.
inline constexpr double kMinEpipolarNormal = 1e-9;
// The step (radians) along the epipolar plane that gives the curve's direction at p0: well under
// a pixel at any pixel scale, well above rounding.
inline constexpr double kTangentStepRad = 1e-3;
// A template whose grey-level variance per sample is below this (grey levels squared) is flat: no
// information to match.
inline constexpr float kMinPatchVariance = 1e-3f;

}  // namespace omninav::edge_steps

// Relative-pose accuracy and speed: omninav's 8-point RANSAC (angular and algebraic residuals, and
// followed by two-view bundle adjustment), its planar 2-point RANSAC and the `auto` choice between
// the two (estimate_relative_pose), against OpenGV's CentralRelativePoseSacProblem
// RANSAC (EIGHTPT, and NISTER for reference), on the same correspondences.
//
// Two ways of stopping RANSAC:
//   fixed: every method runs exactly --iterations iterations (like-for-like cost per iteration);
//   adaptive: as the pipeline runs it, RansacOptions' defaults (confidence 0.999, 20 to
//     --max-iterations iterations, the bound log(1 - p) / log(1 - w^k) from the best inlier
//     ratio w); OpenGV gets the same cap and its own adaptive bound at probability 0.999.
//
// Suites (--suite, default all):
//   synthetic: OpenGV-style two-view problems (100 points 4-8 m from camera 0 in all directions,
//     a general 6-DoF motion), fixed iterations; one Markdown row per (dataset, method).
//   planar: a robot step on a flat floor seen by an upright (z up) camera: rotation about z within
//     +-15 deg, 0.1-1 m of translation in the xy plane in a random direction, points 1-8 m away all
//     around; 10-100 correspondences x 0.5-1 px x 10-50 % outliers, adaptive. Also the planar
//     solvers' sensitivity to a camera tilt they are not told about.
//   corridor: tracked rays between frames 0 and 9 of rendered 10-image legs of the built-in
//     corridor_20m (textureless walls), all of them and 15 random ones per leg; both protocols.
// Synthetic noise: isotropic Gaussian in each bearing's tangent plane, sigma = noise_px / 800 rad
// per axis, both views; outliers: second-view bearings replaced by random unit vectors.
// Times: the median of one estimate's per-thread CPU time, each method warmed up just before by an
// untimed two-iteration run on the same problem. Errors: geodesic rotation angle and the angle
// between translation directions; "share < 0.3 deg" counts failures (no estimate) as misses.
// Issue targets: accuracy at least OpenGV's eight-point RANSAC at the same iterations, time per
// estimate at most OpenGV's; after bundle adjustment, rotation error at most half of RANSAC's;
// planar data with 15 correspondences: rotation error < 0.3 deg in 95 % of trials.
//
//   ./build/release/bench/relpose_bench [--suite synthetic|planar|corridor|all] [--trials N]
//       [--iterations N] [--max-iterations N] [--threads N] [--csv FILE]
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <numeric>
#include <opencv2/core.hpp>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/relative_pose/CentralRelativePoseSacProblem.hpp>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "camera/calibration.h"
#include "common/stats.h"
#include "geometry/bearing.h"
#include "geometry/essential.h"
#include "geometry/planar_motion.h"
#include "geometry/ransac.h"
#include "geometry/rigid3.h"
#include "motion/bundle_adjustment.h"
#include "sim/renderer.h"
#include "sim/world_io.h"
#include "tracking/tracker.h"

namespace {

using omninav::Bearings;
using omninav::Rigid3d;
using Clock = std::chrono::steady_clock;
using OpenGvProblem = opengv::sac_problems::relative_pose::CentralRelativePoseSacProblem;

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kDegToRad = M_PI / 180.0;
// OpenGV's synthetic experiments express noise in pixels of an f = 800 px pinhole camera.
constexpr double kSyntheticFocalPx = 800.0;
constexpr double kSyntheticThresholdPx = 2.0;
constexpr int kSyntheticPoints = 100;
constexpr double kCorridorThresholdRad = 0.01;
constexpr double kSanityLimitDeg = 1e-3;
// Issue 11 §2: with 15 correspondences, rotation error below this in 95 % of trials.
constexpr double kTargetRotationDeg = 0.3;
constexpr double kTargetShare = 0.95;
constexpr int kTargetCorrespondences = 15;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Options {
  std::string suite = "all";
  int trials = 200;
  int iterations = 200;                                          // the fixed protocol
  int max_iterations = omninav::RansacOptions{}.max_iterations;  // the adaptive protocol's cap
  int threads = 1;  // runs in parallel (times are per-thread CPU time either way)
  std::string csv_path;

  bool runs(const char* name) const { return suite == "all" || suite == name; }
};

// One two-view problem: corresponding bearings, the true motion (any |t| > 0) and the vertical the
// planar solvers are told (in the camera frame).
struct Problem {
  Bearings r0;
  Bearings r1;
  Rigid3d cam1_from_cam0;
  Eigen::Vector3d up_cam = Eigen::Vector3d::UnitZ();
};

enum class Method {
  kOursAngular,
  kOursAlgebraic,
  kOursBundle,
  kOursPlanar,
  kOursAuto,
  kOpenGvEightPt,
  kOpenGvNister
};
const std::vector<Method> kGeneralMethods = {Method::kOursAngular, Method::kOursAlgebraic,
                                             Method::kOursBundle, Method::kOpenGvEightPt,
                                             Method::kOpenGvNister};
const std::vector<Method> kAllMethods = {
    Method::kOursAngular, Method::kOursAlgebraic, Method::kOursBundle,  Method::kOursPlanar,
    Method::kOursAuto,    Method::kOpenGvEightPt, Method::kOpenGvNister};
// The comparison: our three solver choices against OpenGV's two.
const std::vector<Method> kSweepMethods = {Method::kOursAngular, Method::kOursPlanar,
                                           Method::kOursAuto, Method::kOpenGvEightPt,
                                           Method::kOpenGvNister};

const char* method_name(Method m) {
  switch (m) {
    case Method::kOursAngular:
      return "omninav 8pt RANSAC (angular)";
    case Method::kOursAlgebraic:
      return "omninav 8pt RANSAC (algebraic)";
    case Method::kOursBundle:
      return "omninav RANSAC (angular) + two-view BA";
    case Method::kOursPlanar:
      return "omninav planar RANSAC (angular)";
    case Method::kOursAuto:
      return "omninav auto (planar, 8pt refit)";
    case Method::kOpenGvEightPt:
      return "OpenGV EIGHTPT RANSAC";
    case Method::kOpenGvNister:
      return "OpenGV NISTER RANSAC";
  }
  return "?";
}

const char* short_name(Method m) {
  switch (m) {
    case Method::kOursAngular:
      return "omninav 8point";
    case Method::kOursAlgebraic:
      return "omninav 8point (algebraic)";
    case Method::kOursBundle:
      return "omninav 8point + BA";
    case Method::kOursPlanar:
      return "omninav planar";
    case Method::kOursAuto:
      return "omninav auto";
    case Method::kOpenGvEightPt:
      return "OpenGV EIGHTPT";
    case Method::kOpenGvNister:
      return "OpenGV NISTER";
  }
  return "?";
}

// How RANSAC stops, for every method alike.
struct Protocol {
  bool adaptive = false;
  int iterations = 200;       // fixed: exactly this many; adaptive: at most this many
  double confidence = 0.999;  // adaptive only; OpenGV's `probability`

  std::string describe() const {
    return adaptive ? "adaptive <= " + std::to_string(iterations)
                    : "fixed " + std::to_string(iterations);
  }
};

struct Dataset {
  std::string name;
  std::vector<Problem> problems;
  // Our angular threshold (rad); the algebraic one reuses the number (|r1^T E r0| equals the angle
  // to the epipolar plane times sin(angle between ray and baseline), so it is at most as loose).
  double threshold_rad = 0.0;
  // Corridor problems are few, so each is solved several times with the correspondences shuffled
  // (OpenGV's sampler has a fixed seed; a new order is its only reproducible source of variety).
  int repeats = 1;
  int subsample = 0;  // > 0: each run keeps only this many of the (shuffled) pairs
  std::vector<Method> methods;
  // Where the dataset sits in a sweep, for the CSV (0 / NaN where it does not apply).
  int correspondences = 0;
  double noise_px = kNaN;
  double outlier_fraction = kNaN;
  double tilt_deg = kNaN;
};

struct Estimate {
  bool ok = false;
  Rigid3d cam1_from_cam0;
  int inliers = 0;
  int iterations = 0;
  double time_us = 0.0;
  bool used_eight_point = false;  // what estimate_relative_pose's kAuto picked
};

// Time per estimate is this thread's CPU time, not wall time: the bench shares its cores with other
// work, and time spent preempted would otherwise be charged to whichever method was running.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double elapsed_s(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = {normal(rng), normal(rng), normal(rng)};
  } while (v.norm() < 1e-9);
  return v.normalized();
}

Eigen::Vector3d add_tangent_noise(const Eigen::Vector3d& r, double sigma_rad,
                                  std::mt19937_64& rng) {
  if (sigma_rad <= 0.0) return r;
  std::normal_distribution<double> normal(0.0, sigma_rad);
  const Eigen::Vector3d e1 = r.unitOrthogonal();
  const Eigen::Vector3d e2 = r.cross(e1);
  return (r + normal(rng) * e1 + normal(rng) * e2).normalized();
}

// floor(outlier_fraction * n) of the second-view bearings replaced by random unit vectors.
void add_outliers(double outlier_fraction, std::mt19937_64& rng, Problem* p) {
  const int n = static_cast<int>(p->r1.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const int num_outliers = static_cast<int>(std::floor(outlier_fraction * n));
  for (int k = 0; k < num_outliers; ++k) p->r1[order[k]] = random_unit(rng);
}

Problem synthetic_problem(double noise_px, double outlier_fraction, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle_deg(3.0, 15.0);
  std::uniform_real_distribution<double> baseline_m(0.5, 2.0);
  std::uniform_real_distribution<double> depth_m(4.0, 8.0);

  Problem p;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(angle_deg(rng) * kDegToRad, random_unit(rng)).toRotationMatrix();
  const Eigen::Vector3d cam1_center_in_cam0 = baseline_m(rng) * random_unit(rng);
  p.cam1_from_cam0 = {rotation, -(rotation * cam1_center_in_cam0)};

  const double sigma_rad = noise_px / kSyntheticFocalPx;
  for (int i = 0; i < kSyntheticPoints; ++i) {
    const Eigen::Vector3d x0 = depth_m(rng) * random_unit(rng);
    p.r0.push_back(add_tangent_noise(x0.normalized(), sigma_rad, rng));
    p.r1.push_back(add_tangent_noise((p.cam1_from_cam0 * x0).normalized(), sigma_rad, rng));
  }
  add_outliers(outlier_fraction, rng, &p);
  return p;
}

// A robot step on a flat floor: in the level frame (z up) a rotation about z uniform in +-15 deg
// and 0.1-1 m of translation in the xy plane in a uniformly random direction; points 1-8 m from
// camera 0 in all directions. The camera is tilted by `tilt_deg` about a random horizontal axis
// (the same mount for both views) while the planar solvers are still told up_cam = z: a mount
// error or a floor slope they do not know of. The random draws do not depend on `tilt_deg`, so a
// seed gives the same step and points at every tilt.
Problem planar_problem(int num_points, double noise_px, double outlier_fraction, double tilt_deg,
                       uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> yaw_deg(-15.0, 15.0);
  std::uniform_real_distribution<double> step_m(0.1, 1.0);
  std::uniform_real_distribution<double> angle_rad(-M_PI, M_PI);
  std::uniform_real_distribution<double> depth_m(1.0, 8.0);

  const Eigen::Matrix3d level1_from_level0 =
      Eigen::AngleAxisd(yaw_deg(rng) * kDegToRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double heading = angle_rad(rng);
  const Eigen::Vector3d cam1_center_in_level0 =
      step_m(rng) * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
  const double tilt_axis = angle_rad(rng);
  const Eigen::Matrix3d cam_from_level =
      Eigen::AngleAxisd(tilt_deg * kDegToRad,
                        Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0.0))
          .toRotationMatrix();

  Problem p;
  const Rigid3d level1_from_level0_pose{level1_from_level0,
                                        -(level1_from_level0 * cam1_center_in_level0)};
  p.cam1_from_cam0 = {cam_from_level * level1_from_level0 * cam_from_level.transpose(),
                      cam_from_level * level1_from_level0_pose.translation};
  const double sigma_rad = noise_px / kSyntheticFocalPx;
  for (int i = 0; i < num_points; ++i) {
    const Eigen::Vector3d x0_level = depth_m(rng) * random_unit(rng);
    const Eigen::Vector3d x1_level = level1_from_level0_pose * x0_level;
    p.r0.push_back(add_tangent_noise(cam_from_level * x0_level.normalized(), sigma_rad, rng));
    p.r1.push_back(add_tangent_noise(cam_from_level * x1_level.normalized(), sigma_rad, rng));
  }
  add_outliers(outlier_fraction, rng, &p);
  return p;
}

std::string percent(double fraction) {
  return std::to_string(static_cast<int>(std::lround(fraction * 100)));
}

Dataset synthetic_dataset(double noise_px, double outlier_fraction, int trials,
                          uint64_t seed_base) {
  Dataset d;
  char name[64];
  std::snprintf(name, sizeof(name), "synthetic %.1f px, %s %% outliers", noise_px,
                percent(outlier_fraction).c_str());
  d.name = name;
  d.threshold_rad = kSyntheticThresholdPx / kSyntheticFocalPx;
  d.methods = kGeneralMethods;
  d.correspondences = kSyntheticPoints;
  d.noise_px = noise_px;
  d.outlier_fraction = outlier_fraction;
  for (int t = 0; t < trials; ++t) {
    d.problems.push_back(synthetic_problem(noise_px, outlier_fraction, seed_base + t));
  }
  return d;
}

Dataset planar_dataset(int num_points, double noise_px, double outlier_fraction, double tilt_deg,
                       int trials, uint64_t seed_base) {
  Dataset d;
  char name[96];
  std::snprintf(name, sizeof(name), "planar n = %d, %.1f px, %s %% outliers", num_points, noise_px,
                percent(outlier_fraction).c_str());
  d.name = name;
  if (tilt_deg > 0.0) {
    std::snprintf(name, sizeof(name), ", camera tilt %.1f deg", tilt_deg);
    d.name += name;
  }
  d.threshold_rad = kSyntheticThresholdPx / kSyntheticFocalPx;
  d.methods = kSweepMethods;
  d.correspondences = num_points;
  d.noise_px = noise_px;
  d.outlier_fraction = outlier_fraction;
  d.tilt_deg = tilt_deg;
  for (int t = 0; t < trials; ++t) {
    d.problems.push_back(
        planar_problem(num_points, noise_px, outlier_fraction, tilt_deg, seed_base + t));
  }
  return d;
}

// Ten images over 1.25 m straight down the corridor with a slow heading drift, tracked; each
// problem holds the tracks that live from frame 0 to frame 9 of one leg.
std::vector<Problem> corridor_legs() {
  constexpr int kFrames = 10;
  constexpr double kLegLengthM = 1.25;
  const double leg_starts_m[] = {2.0, 5.0, 8.0, 11.0, 14.0};

  const auto world = omninav::sim::load_world("corridor_20m");
  const auto calib = omninav::load_calibration("default");
  const omninav::sim::Renderer renderer(world, calib);
  const Rigid3d robot_from_cam = calib.mount.robot_from_cam();

  std::vector<Problem> legs;
  int leg = 0;
  for (const double y0 : leg_starts_m) {
    std::vector<cv::Mat> images;
    std::vector<Rigid3d> world_from_cam;
    for (int k = 0; k < kFrames; ++k) {
      omninav::Pose2 pose;
      pose.position_m = {0.0, y0 + kLegLengthM * k / (kFrames - 1)};
      pose.heading_rad = (90.0 + 0.3 * k) * kDegToRad;
      images.push_back(renderer.render(pose, static_cast<uint64_t>(100 * leg + k)));
      world_from_cam.push_back(pose.world_from_robot() * robot_from_cam);
    }
    const omninav::TrackingResult tracking = omninav::track_features(
        images, std::vector<char>(kFrames, 1), calib.camera, omninav::TrackerOptions{});
    Problem p;
    p.cam1_from_cam0 = world_from_cam[kFrames - 1].inverse() * world_from_cam[0];
    // The floor's normal in the camera frame, as process_leg gives it to the planar solver.
    p.up_cam = robot_from_cam.rotation.transpose() * Eigen::Vector3d::UnitZ();
    for (const omninav::Track& track : tracking.tracks) {
      if (!track.spans(0, kFrames - 1)) continue;
      p.r0.push_back(track.bearings[track.index_of(0)]);
      p.r1.push_back(track.bearings[track.index_of(kFrames - 1)]);
    }
    std::printf("corridor leg from y = %.1f m: %zu pairs spanning frames 0-%d\n", y0, p.r0.size(),
                kFrames - 1);
    legs.push_back(std::move(p));
    ++leg;
  }
  return legs;
}

// All the legs with at least `min_pairs` pairs; with `subsample` > 0 each run keeps that many.
Dataset corridor_dataset(const std::vector<Problem>& legs, int repeats, int min_pairs,
                         int subsample, const std::vector<Method>& methods) {
  Dataset d;
  d.name = subsample > 0
               ? "corridor_20m, frames 0-9, " + std::to_string(subsample) + " random pairs"
               : "corridor_20m, frames 0-9";
  d.threshold_rad = kCorridorThresholdRad;
  d.repeats = repeats;
  d.subsample = subsample;
  d.methods = methods;
  d.correspondences = subsample;
  for (const Problem& p : legs) {
    if (static_cast<int>(p.r0.size()) >= min_pairs) d.problems.push_back(p);
  }
  return d;
}

omninav::RansacOptions ransac_options(const Protocol& protocol, omninav::EpipolarResidual residual,
                                      double threshold, uint64_t seed) {
  omninav::RansacOptions o;  // adaptive: the pipeline's defaults
  o.max_iterations = protocol.iterations;
  if (protocol.adaptive) {
    o.confidence = protocol.confidence;
    o.min_iterations = std::min(o.min_iterations, o.max_iterations);
  } else {
    o.min_iterations = protocol.iterations;
    o.adaptive = false;
  }
  o.residual = residual;
  o.threshold = threshold;
  o.seed = seed;
  return o;
}

// One call of the pipeline's entry point, estimate_relative_pose, with the given solver.
Estimate run_ours(const Problem& p, omninav::RelativePoseSolver solver,
                  omninav::EpipolarResidual residual, double threshold, const Protocol& protocol,
                  uint64_t seed, std::optional<omninav::RelativePose>* pose_out) {
  omninav::RelativePoseOptions options;
  options.solver = solver;
  options.ransac = ransac_options(protocol, residual, threshold, seed);
  options.up_cam = p.up_cam;
  const double start_us = thread_cpu_us();
  std::optional<omninav::SolvedRelativePose> solved =
      omninav::estimate_relative_pose(p.r0, p.r1, options);
  Estimate e;
  e.time_us = thread_cpu_us() - start_us;
  if (solved) {
    e.ok = true;
    e.cam1_from_cam0 = solved->pose.cam1_from_cam0;
    e.inliers = solved->pose.report.num_inliers;
    e.iterations = solved->pose.report.iterations;
    e.used_eight_point = solved->used == omninav::RelativePoseSolver::kEightPoint;
    if (pose_out != nullptr) *pose_out = std::move(solved->pose);
  } else if (pose_out != nullptr) {
    pose_out->reset();
  }
  return e;
}

// Two-view bundle adjustment started from the RANSAC result, on its inliers; the time includes
// the RANSAC call, so the row reports the cost of the whole estimate.
Estimate run_bundle(const Problem& p, const omninav::RelativePose& pose, double ransac_time_us,
                    double threshold_rad) {
  const double start_us = thread_cpu_us();
  omninav::BundleProblem problem;
  problem.cam0_from_camk = {Rigid3d{}, pose.cam1_from_cam0.inverse()};
  for (size_t i = 0; i < p.r0.size(); ++i) {
    if (!pose.report.inlier_mask[i]) continue;
    double d0 = 0.0;
    double d1 = 0.0;
    if (!omninav::triangulate_depths(pose.cam1_from_cam0, p.r0[i], p.r1[i], &d0, &d1)) continue;
    if (d0 <= 0.0 || d1 <= 0.0) continue;
    const int point = static_cast<int>(problem.points.size());
    problem.points.push_back(d0 * p.r0[i]);
    problem.observations.push_back({0, point, p.r0[i]});
    problem.observations.push_back({1, point, p.r1[i]});
  }
  omninav::bundle_adjust(&problem, omninav::BundleOptions{});
  Estimate e;
  e.time_us = ransac_time_us + thread_cpu_us() - start_us;
  e.ok = true;
  e.iterations = pose.report.iterations;
  e.cam1_from_cam0 = problem.cam0_from_camk[1].inverse();
  // Inliers re-counted under the adjusted motion, with the RANSAC's own residual and threshold.
  const Eigen::Matrix3d E = skew(e.cam1_from_cam0.translation) * e.cam1_from_cam0.rotation;
  for (size_t i = 0; i < p.r0.size(); ++i) {
    if (omninav::angular_residual(E, p.r0[i], p.r1[i]) < threshold_rad) ++e.inliers;
  }
  return e;
}

// OpenGV conventions (verified by the startup sanity check): bearingVectors1 are our r0,
// bearingVectors2 our r1, and model_coefficients_ = [R12 | t12] maps viewpoint 2 into viewpoint 1,
// x1 = R12 x2 + t12, i.e. it is cam0_from_cam1 here; so cam1_from_cam0 is its inverse. Its
// inlier score is (1 - cos a1) + (1 - cos a2), the reprojection angles of the triangulated point.
// OpenGV's RANSAC stops once iterations_ > max_iterations_, hence the - 1; it has no minimum
// number of iterations. Fixed protocol: probability 1 makes the adaptive bound
// log(1 - p) / log(1 - w^n) infinite, so only the cap stops the loop. Adaptive: the same
// confidence as ours. It "fails" only when no sample gave a model.
Estimate run_opengv(const Problem& p, OpenGvProblem::algorithm_t algorithm, double threshold_rad,
                    const Protocol& protocol) {
  opengv::bearingVectors_t b1(p.r0.begin(), p.r0.end());
  opengv::bearingVectors_t b2(p.r1.begin(), p.r1.end());
  const double start_us = thread_cpu_us();
  opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);
  opengv::sac::Ransac<OpenGvProblem> ransac(protocol.iterations - 1, 1.0 - std::cos(threshold_rad),
                                            protocol.adaptive ? protocol.confidence : 1.0);
  ransac.sac_model_ = std::make_shared<OpenGvProblem>(adapter, algorithm, /*randomSeed=*/false);
  const bool ok = ransac.computeModel();
  Estimate e;
  e.time_us = thread_cpu_us() - start_us;
  e.iterations = ransac.iterations_;
  if (!ok) return e;
  e.ok = true;
  e.inliers = static_cast<int>(ransac.inliers_.size());
  Rigid3d cam0_from_cam1;
  cam0_from_cam1.rotation = ransac.model_coefficients_.block<3, 3>(0, 0);
  cam0_from_cam1.translation = ransac.model_coefficients_.col(3);
  e.cam1_from_cam0 = cam0_from_cam1.inverse();
  return e;
}

struct Errors {
  double rotation_deg = 0.0;
  double translation_deg = 0.0;
};

Errors pose_errors(const Rigid3d& estimate, const Rigid3d& truth) {
  return {omninav::rotation_angle_between(estimate.rotation, truth.rotation) * kRadToDeg,
          omninav::angle_between(estimate.translation, truth.translation) * kRadToDeg};
}

// One method other than kOursBundle on one problem.
Estimate run_method(Method m, const Problem& p, double threshold_rad, const Protocol& protocol,
                    uint64_t seed, std::optional<omninav::RelativePose>* pose_out) {
  using omninav::EpipolarResidual;
  using omninav::RelativePoseSolver;
  switch (m) {
    case Method::kOursAngular:
      return run_ours(p, RelativePoseSolver::kEightPoint, EpipolarResidual::kAngular, threshold_rad,
                      protocol, seed, pose_out);
    case Method::kOursAlgebraic:
      return run_ours(p, RelativePoseSolver::kEightPoint, EpipolarResidual::kAlgebraic,
                      threshold_rad, protocol, seed, pose_out);
    case Method::kOursPlanar:
      return run_ours(p, RelativePoseSolver::kPlanar, EpipolarResidual::kAngular, threshold_rad,
                      protocol, seed, pose_out);
    case Method::kOursAuto:
      return run_ours(p, RelativePoseSolver::kAuto, EpipolarResidual::kAngular, threshold_rad,
                      protocol, seed, pose_out);
    case Method::kOpenGvEightPt:
      return run_opengv(p, OpenGvProblem::EIGHTPT, threshold_rad, protocol);
    case Method::kOpenGvNister:
      return run_opengv(p, OpenGvProblem::NISTER, threshold_rad, protocol);
    case Method::kOursBundle:
      break;
  }
  return {};
}

// The given methods on one problem, in the given order; the bundle adjustment starts from the
// angular 8-point result (computed here when the list does not hold it before the bundle).
// Before each timed run the method runs once, untimed, for two fixed iterations: otherwise a
// method of some microseconds pays for fetching its code and data evicted by the method before it
// (measured: about 10-20 us, as much as the planar solver's whole estimate).
std::vector<Estimate> run_methods(const Problem& p, const std::vector<Method>& methods,
                                  double threshold_rad, const Protocol& protocol, uint64_t seed) {
  const Protocol warm_up{false, 2};
  std::vector<Estimate> out;
  std::optional<Estimate> angular;
  std::optional<omninav::RelativePose> angular_pose;
  const auto run_angular = [&]() {
    if (!angular) {
      run_method(Method::kOursAngular, p, threshold_rad, warm_up, seed, nullptr);
      angular = run_method(Method::kOursAngular, p, threshold_rad, protocol, seed, &angular_pose);
    }
    return *angular;
  };
  for (const Method m : methods) {
    if (m == Method::kOursAngular) {
      out.push_back(run_angular());
    } else if (m == Method::kOursBundle) {
      const Estimate ransac = run_angular();
      if (angular_pose) {
        run_bundle(p, *angular_pose, 0.0, threshold_rad);
        out.push_back(run_bundle(p, *angular_pose, ransac.time_us, threshold_rad));
      } else {
        Estimate failed;
        failed.time_us = ransac.time_us;
        out.push_back(failed);
      }
    } else {
      run_method(m, p, threshold_rad, warm_up, seed, nullptr);
      out.push_back(run_method(m, p, threshold_rad, protocol, seed, nullptr));
    }
  }
  return out;
}

// `count` of the pairs in a random order (all when count is 0 or too large).
Problem shuffled(const Problem& p, uint64_t seed, int count) {
  std::vector<size_t> order(p.r0.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  if (count > 0 && static_cast<size_t>(count) < order.size()) order.resize(count);
  Problem q;
  q.cam1_from_cam0 = p.cam1_from_cam0;
  q.up_cam = p.up_cam;
  for (const size_t i : order) {
    q.r0.push_back(p.r0[i]);
    q.r1.push_back(p.r1[i]);
  }
  return q;
}

// Every method must solve noise-free problems exactly; a convention mistake (frames, transform
// direction, sign of t, the vertical) shows up as a large error. Under the fixed protocol every
// method must also run exactly the requested iterations, under the adaptive one at most the cap.
bool check_exact(const Problem& p, const char* what, const std::vector<Method>& methods,
                 const Protocol& protocol, uint64_t seed) {
  bool ok = true;
  const double threshold_rad = kSyntheticThresholdPx / kSyntheticFocalPx;
  const std::vector<Estimate> estimates = run_methods(p, methods, threshold_rad, protocol, seed);
  for (size_t m = 0; m < estimates.size(); ++m) {
    const Estimate& e = estimates[m];
    const char* name = method_name(methods[m]);
    if (!e.ok) {
      std::printf("SANITY FAILURE: %s found no pose on %s (%s)\n", name, what,
                  protocol.describe().c_str());
      ok = false;
      continue;
    }
    const Errors err = pose_errors(e.cam1_from_cam0, p.cam1_from_cam0);
    if (!(err.rotation_deg <= kSanityLimitDeg && err.translation_deg <= kSanityLimitDeg)) {
      std::printf(
          "SANITY FAILURE: %s on %s (%s): rotation error %.3g deg, translation-direction error "
          "%.3g deg (limit %.0e deg), %d inliers\n",
          name, what, protocol.describe().c_str(), err.rotation_deg, err.translation_deg,
          kSanityLimitDeg, e.inliers);
      ok = false;
    }
    const bool wrong_count = protocol.adaptive ? e.iterations > protocol.iterations
                                               : e.iterations != protocol.iterations;
    if (methods[m] != Method::kOursBundle && wrong_count) {
      std::printf("SANITY FAILURE: %s ran %d iterations (%s)\n", name, e.iterations,
                  protocol.describe().c_str());
      ok = false;
    }
  }
  return ok;
}

bool sanity_check(int iterations, int max_iterations) {
  bool ok = true;
  const Protocol fixed{false, iterations};
  const Protocol adaptive{true, max_iterations};
  int index = 0;
  char what[96];
  for (const double outliers : {0.0, 0.1}) {
    for (int k = 0; k < 3; ++k, ++index) {
      std::snprintf(what, sizeof(what), "noise-free problem %d (%s %% outliers)", index,
                    percent(outliers).c_str());
      ok &= check_exact(synthetic_problem(0.0, outliers, 9000 + index), what, kGeneralMethods,
                        fixed, index);
    }
  }
  int planar_index = 0;
  for (const int n : {kTargetCorrespondences, 50}) {
    for (const double outliers : {0.0, 0.1}) {
      for (int k = 0; k < 2; ++k, ++planar_index) {
        std::snprintf(what, sizeof(what), "noise-free planar problem %d (n = %d, %s %% outliers)",
                      planar_index, n, percent(outliers).c_str());
        const Problem p = planar_problem(n, 0.0, outliers, 0.0, 9500 + planar_index);
        ok &= check_exact(p, what, kAllMethods, fixed, planar_index);
        ok &= check_exact(p, what, kAllMethods, adaptive, planar_index);
      }
    }
  }
  if (ok) {
    std::printf(
        "sanity: %d general and %d planar noise-free problems solved by every method to < %.0e "
        "deg; fixed protocol %d iterations each, adaptive at most %d\n",
        index, planar_index, kSanityLimitDeg, iterations, max_iterations);
  }
  return ok;
}

// Nearest-rank percentile, q in (0, 1].
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  const size_t index = std::min(v.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(v.begin(), v.begin() + index, v.end());
  return v[index];
}

struct Row {
  std::string dataset;
  std::string method;
  Method method_id = Method::kOursAngular;
  std::string protocol;
  int correspondences = 0;  // 0: as many as tracked
  double noise_px = kNaN;
  double outlier_fraction = kNaN;
  double tilt_deg = kNaN;
  int runs = 0;
  int failures = 0;                // no estimate
  double share_on_target = 0.0;    // rotation error < kTargetRotationDeg, of all runs
  double rotation_deg = kNaN;      // median over the runs with an estimate
  double rotation_p95_deg = kNaN;  // likewise
  double translation_deg = kNaN;   // median
  double time_us = kNaN;           // median over all runs
  double inliers = kNaN;           // median over the runs with an estimate
  double iterations = kNaN;  // median over the runs with an estimate (a failure has no report)
  double eight_point_share = kNaN;  // of the runs with an estimate, how many kAuto refit
};

// Runs are independent (each has its own seed, and OpenGV seeds every problem's sampler alike), so
// they are spread over `threads` workers; only the times depend on the number of threads.
std::vector<Row> evaluate(const Dataset& d, const Protocol& protocol, int threads) {
  std::vector<std::pair<size_t, int>> jobs;  // (problem, repeat)
  for (size_t i = 0; i < d.problems.size(); ++i) {
    for (int r = 0; r < d.repeats; ++r) jobs.emplace_back(i, r);
  }
  std::vector<std::vector<Estimate>> results(jobs.size());
  std::atomic<size_t> next{0};
  const auto work = [&]() {
    for (size_t k = next++; k < jobs.size(); k = next++) {
      const auto [i, r] = jobs[k];
      const uint64_t seed = 1000 * i + r;
      const Problem p = d.repeats > 1 || d.subsample > 0
                            ? shuffled(d.problems[i], seed, d.subsample)
                            : d.problems[i];
      results[k] = run_methods(p, d.methods, d.threshold_rad, protocol, seed);
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();

  const size_t num_methods = d.methods.size();
  std::vector<std::vector<double>> rot(num_methods), trans(num_methods), time(num_methods),
      inliers(num_methods), iterations(num_methods);
  std::vector<int> failures(num_methods, 0), on_target(num_methods, 0), eight_point(num_methods, 0);
  const int runs = static_cast<int>(jobs.size());
  for (size_t k = 0; k < jobs.size(); ++k) {
    const std::vector<Estimate>& estimates = results[k];
    const Rigid3d& truth = d.problems[jobs[k].first].cam1_from_cam0;
    for (size_t m = 0; m < num_methods; ++m) {
      const Estimate& e = estimates[m];
      time[m].push_back(e.time_us);
      if (!e.ok) {
        ++failures[m];
        continue;
      }
      const Errors err = pose_errors(e.cam1_from_cam0, truth);
      rot[m].push_back(err.rotation_deg);
      trans[m].push_back(err.translation_deg);
      inliers[m].push_back(e.inliers);
      iterations[m].push_back(e.iterations);
      if (err.rotation_deg < kTargetRotationDeg) ++on_target[m];
      if (e.used_eight_point) ++eight_point[m];
    }
  }
  std::vector<Row> rows;
  for (size_t m = 0; m < num_methods; ++m) {
    Row row;
    row.dataset = d.name;
    row.method = method_name(d.methods[m]);
    row.method_id = d.methods[m];
    row.protocol = protocol.describe();
    row.correspondences = d.correspondences;
    row.noise_px = d.noise_px;
    row.outlier_fraction = d.outlier_fraction;
    row.tilt_deg = d.tilt_deg;
    row.runs = runs;
    row.failures = failures[m];
    row.share_on_target = runs > 0 ? static_cast<double>(on_target[m]) / runs : kNaN;
    row.rotation_deg = omninav::median_or_nan(rot[m]);
    row.rotation_p95_deg = percentile(rot[m], 0.95);
    row.translation_deg = omninav::median_or_nan(trans[m]);
    row.time_us = omninav::median_or_nan(time[m]);
    row.inliers = omninav::median_or_nan(inliers[m]);
    row.iterations = omninav::median_or_nan(iterations[m]);
    const int estimates = runs - failures[m];
    if (d.methods[m] == Method::kOursAuto && estimates > 0) {
      row.eight_point_share = static_cast<double>(eight_point[m]) / estimates;
    }
    rows.push_back(row);
  }
  return rows;
}

void print_markdown(const std::vector<Row>& rows) {
  std::printf(
      "\n| dataset | method | rotation error (deg) | translation-direction error (deg) "
      "| time per estimate (us) | inliers | failures |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %s | %.4f | %.4f | %.1f | %.1f | %d/%d |\n", r.dataset.c_str(),
                r.method.c_str(), r.rotation_deg, r.translation_deg, r.time_us, r.inliers,
                r.failures, r.runs);
  }
}

// "share < 0.3 deg / median rotation error / median time", failures appended when there are any.
std::string compact_cell(const Row& r) {
  char cell[128];
  if (r.failures == r.runs) {
    std::snprintf(cell, sizeof(cell), "0 %% / - / %.0f µs (all failed)", r.time_us);
    return cell;
  }
  std::snprintf(cell, sizeof(cell), "%.1f %% / %.3f° / %.0f µs", 100.0 * r.share_on_target,
                r.rotation_deg, r.time_us);
  std::string out = cell;
  if (r.failures > 0) {
    std::snprintf(cell, sizeof(cell), " (%.0f %% failed)",
                  100.0 * static_cast<double>(r.failures) / r.runs);
    out += cell;
  }
  return out;
}

// One line per group of rows (one dataset), the methods as columns.
void print_compact(const std::string& title, const std::string& row_header,
                   const std::vector<std::pair<std::string, std::vector<Row>>>& groups) {
  if (groups.empty()) return;
  std::printf("\n%s\n\n| %s |", title.c_str(), row_header.c_str());
  for (const Row& r : groups.front().second) std::printf(" %s |", short_name(r.method_id));
  std::printf("\n|---|");
  for (size_t m = 0; m < groups.front().second.size(); ++m) std::printf("---:|");
  std::printf("\n");
  for (const auto& [label, rows] : groups) {
    std::printf("| %s |", label.c_str());
    for (const Row& r : rows) std::printf(" %s |", compact_cell(r).c_str());
    std::printf("\n");
  }
}

void print_detailed(const std::string& title, const std::vector<std::vector<Row>>& groups) {
  std::printf(
      "\n%s\n\n| noise (px) | outliers | method | share < %.1f° | median rot. (deg) | p95 rot. "
      "(deg) | median transl. dir. (deg) | failures | median time (µs) | median iterations "
      "| auto chose 8pt |\n",
      title.c_str(), kTargetRotationDeg);
  std::printf("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::vector<Row>& rows : groups) {
    for (const Row& r : rows) {
      char auto_share[32] = "";
      if (!std::isnan(r.eight_point_share)) {
        std::snprintf(auto_share, sizeof(auto_share), "%.0f %%", 100.0 * r.eight_point_share);
      }
      std::printf(
          "| %.1f | %s %% | %s | %.1f %% | %.4f | %.4f | %.4f | %d/%d | %.0f | %.0f | %s |\n",
          r.noise_px, percent(r.outlier_fraction).c_str(), short_name(r.method_id),
          100.0 * r.share_on_target, r.rotation_deg, r.rotation_p95_deg, r.translation_deg,
          r.failures, r.runs, r.time_us, r.iterations, auto_share);
    }
  }
}

bool write_csv(const std::string& path, const std::vector<Row>& rows) {
  std::ofstream out(path);
  out << "dataset,method,protocol,correspondences,noise_px,outlier_fraction,tilt_deg,runs,"
         "failures,share_rotation_below_0.3deg,median_rotation_error_deg,"
         "p95_rotation_error_deg,median_translation_direction_error_deg,median_time_us,"
         "median_inliers,median_iterations,auto_eight_point_share\n";
  char line[768];
  for (const Row& r : rows) {
    std::snprintf(line, sizeof(line),
                  "\"%s\",\"%s\",\"%s\",%d,%.2f,%.2f,%.2f,%d,%d,%.4f,%.6f,%.6f,%.6f,%.2f,%.1f,%.1f,"
                  "%.4f\n",
                  r.dataset.c_str(), r.method.c_str(), r.protocol.c_str(), r.correspondences,
                  r.noise_px, r.outlier_fraction, r.tilt_deg, r.runs, r.failures, r.share_on_target,
                  r.rotation_deg, r.rotation_p95_deg, r.translation_deg, r.time_us, r.inliers,
                  r.iterations, r.eight_point_share);
    out << line;
  }
  return static_cast<bool>(out);
}

constexpr const char* kUsage =
    "[--suite synthetic|planar|corridor|all] [--trials N] [--iterations N] [--max-iterations N] "
    "[--threads N] [--csv FILE]";

[[noreturn]] void usage_error(const char* argv0, const std::string& problem) {
  std::fprintf(stderr, "%s: %s\nusage: %s %s\n", argv0, problem.c_str(), argv0, kUsage);
  std::exit(2);
}

int parse_positive(const char* argv0, const std::string& flag, const std::string& text) {
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value <= 0) usage_error(argv0, flag + " needs a positive integer");
  return value;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* const flags[] = {"--suite",          "--trials",  "--iterations",
                                 "--max-iterations", "--threads", "--csv"};
    if (std::find(std::begin(flags), std::end(flags), arg) == std::end(flags)) {
      usage_error(argv[0], "unknown argument '" + arg + "'");
    }
    if (i + 1 >= argc) usage_error(argv[0], arg + " needs a value");
    const std::string value = argv[++i];
    if (arg == "--trials") o.trials = parse_positive(argv[0], arg, value);
    if (arg == "--iterations") o.iterations = parse_positive(argv[0], arg, value);
    if (arg == "--max-iterations") o.max_iterations = parse_positive(argv[0], arg, value);
    if (arg == "--threads") o.threads = parse_positive(argv[0], arg, value);
    if (arg == "--csv") o.csv_path = value;
    if (arg == "--suite") {
      if (value != "synthetic" && value != "planar" && value != "corridor" && value != "all") {
        usage_error(argv[0], "--suite must be synthetic, planar, corridor or all");
      }
      o.suite = value;
    }
  }
  // OpenGV allows max_iterations_ * 10 skipped samples; with one iteration (a cap of 0) its loop
  // would never start.
  if (o.iterations < 2) usage_error(argv[0], "--iterations must be at least 2");
  if (o.max_iterations < 2) usage_error(argv[0], "--max-iterations must be at least 2");
  return o;
}

std::string sweep_label(int n, double outliers) {
  return "n = " + std::to_string(n) + ", " + percent(outliers) + " % outliers";
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  const Clock::time_point start = Clock::now();
  const Protocol fixed{false, options.iterations};
  const Protocol adaptive{true, options.max_iterations, omninav::RansacOptions{}.confidence};
  std::printf("relpose_bench: suite %s, %d trials per synthetic dataset\n", options.suite.c_str(),
              options.trials);
  std::printf(
      "protocols: fixed = exactly %d RANSAC iterations for every method; adaptive = omninav "
      "RansacOptions defaults (confidence %.3f, %d to %d iterations), OpenGV Ransac with "
      "max_iterations_ = %d (at most %d iterations), probability %.3f, no minimum\n",
      fixed.iterations, adaptive.confidence, omninav::RansacOptions{}.min_iterations,
      adaptive.iterations, adaptive.iterations - 1, adaptive.iterations, adaptive.confidence);
  std::printf(
      "thresholds: synthetic %.4g rad angular (%.0f px at f = %.0f), corridor %.4g rad; "
      "algebraic uses the same number; OpenGV 1 - cos(angle)\n",
      kSyntheticThresholdPx / kSyntheticFocalPx, kSyntheticThresholdPx, kSyntheticFocalPx,
      kCorridorThresholdRad);
  std::printf(
      "synthetic noise: isotropic Gaussian in each bearing's tangent plane, sigma = "
      "noise_px / %.0f rad per axis, both views; floor(fraction x n) outliers\n",
      kSyntheticFocalPx);
  if (!sanity_check(options.iterations, options.max_iterations)) return 1;

  std::vector<Row> all_rows;
  std::vector<Row> fixed_rows;  // the original table: general synthetic and corridor, fixed
  if (options.runs("synthetic")) {
    uint64_t seed_base = 0;
    for (const double noise_px : {0.5, 1.0}) {
      for (const double outliers : {0.1, 0.3}) {
        const Dataset d = synthetic_dataset(noise_px, outliers, options.trials, seed_base);
        seed_base += 100000;
        const std::vector<Row> rows = evaluate(d, fixed, options.threads);
        fixed_rows.insert(fixed_rows.end(), rows.begin(), rows.end());
        std::fprintf(stderr, "[synthetic] %s done, %.0f s\n", d.name.c_str(), elapsed_s(start));
      }
    }
  }

  // The planar sweep: per noise level, one group of rows per (n, outliers).
  const int sweep_n[] = {10, 15, 20, 30, 50, 100};
  const double sweep_noise_px[] = {0.5, 1.0};
  const double sweep_outliers[] = {0.1, 0.3, 0.5};
  const double sweep_tilt_deg[] = {0.5, 1.0, 2.0};
  // Seeds of a cell's trials: seed_base + trial, disjoint across cells for up to 10000 trials.
  const auto sweep_seed = [](size_t noise, size_t outliers, size_t n) {
    return 1000000 + 100000 * (3 * noise + outliers) + 10000 * n;
  };
  std::vector<std::vector<std::pair<std::string, std::vector<Row>>>> sweep(
      std::size(sweep_noise_px));
  std::vector<std::vector<Row>> target_groups;  // n = 15, every noise and outlier level
  std::vector<std::pair<std::string, std::vector<Row>>> tilt_groups;
  if (options.runs("planar")) {
    const int cells = static_cast<int>(std::size(sweep_n) * std::size(sweep_noise_px) *
                                       std::size(sweep_outliers));
    int cell = 0;
    for (size_t in = 0; in < std::size(sweep_noise_px); ++in) {
      for (size_t io = 0; io < std::size(sweep_outliers); ++io) {
        for (size_t ic = 0; ic < std::size(sweep_n); ++ic) {
          const Dataset d = planar_dataset(sweep_n[ic], sweep_noise_px[in], sweep_outliers[io], 0.0,
                                           options.trials, sweep_seed(in, io, ic));
          const std::vector<Row> rows = evaluate(d, adaptive, options.threads);
          all_rows.insert(all_rows.end(), rows.begin(), rows.end());
          sweep[in].push_back({sweep_label(sweep_n[ic], sweep_outliers[io]), rows});
          if (sweep_n[ic] == kTargetCorrespondences) target_groups.push_back(rows);
          std::fprintf(stderr, "[planar %d/%d] %s done, %.0f s\n", ++cell, cells, d.name.c_str(),
                       elapsed_s(start));
        }
      }
    }
    // A camera tilt the planar solvers are not told about, at 1 px and 30 % outliers: the same
    // problems as the untilted sweep cell (same seeds), only the camera leaning.
    const size_t noise_1px = 1, outliers_30 = 1;
    for (const size_t ic : {size_t{1}, size_t{4}}) {  // n = 15 and 50
      for (const auto& [label, rows] : sweep[noise_1px]) {
        if (label == sweep_label(sweep_n[ic], sweep_outliers[outliers_30])) {
          tilt_groups.push_back({"n = " + std::to_string(sweep_n[ic]) + ", tilt 0°", rows});
        }
      }
      for (const double tilt : sweep_tilt_deg) {
        const Dataset d =
            planar_dataset(sweep_n[ic], sweep_noise_px[noise_1px], sweep_outliers[outliers_30],
                           tilt, options.trials, sweep_seed(noise_1px, outliers_30, ic));
        const std::vector<Row> rows = evaluate(d, adaptive, options.threads);
        all_rows.insert(all_rows.end(), rows.begin(), rows.end());
        char label[64];
        std::snprintf(label, sizeof(label), "n = %d, tilt %.1f°", sweep_n[ic], tilt);
        tilt_groups.push_back({label, rows});
        std::fprintf(stderr, "[planar tilt] %s done, %.0f s\n", d.name.c_str(), elapsed_s(start));
      }
    }
  }

  std::vector<std::pair<std::string, std::vector<Row>>> corridor_adaptive;
  if (options.runs("corridor")) {
    // Corridor legs are slow to render and track, so each is reused; trials / 10 shuffled repeats
    // per leg give 5 legs x 20 = 100 runs at the default.
    const int repeats = std::max(1, options.trials / 10);
    const std::vector<Problem> legs = corridor_legs();
    std::fprintf(stderr, "[corridor] legs rendered and tracked, %.0f s\n", elapsed_s(start));
    const Dataset all_pairs = corridor_dataset(legs, repeats, 16, 0, kAllMethods);
    const Dataset few_pairs = corridor_dataset(legs, repeats, kTargetCorrespondences,
                                               kTargetCorrespondences, kAllMethods);
    for (const Dataset* d : {&all_pairs, &few_pairs}) {
      const std::vector<Row> rows = evaluate(*d, fixed, options.threads);
      fixed_rows.insert(fixed_rows.end(), rows.begin(), rows.end());
      Dataset sweep_methods = *d;
      sweep_methods.methods = kSweepMethods;
      const std::vector<Row> adaptive_rows = evaluate(sweep_methods, adaptive, options.threads);
      all_rows.insert(all_rows.end(), adaptive_rows.begin(), adaptive_rows.end());
      corridor_adaptive.push_back({d->name, adaptive_rows});
      std::fprintf(stderr, "[corridor] %s done, %.0f s\n", d->name.c_str(), elapsed_s(start));
    }
  }

  if (!fixed_rows.empty()) {
    std::printf("\nFixed protocol (%d iterations for every method):\n", fixed.iterations);
    print_markdown(fixed_rows);
  }
  for (size_t in = 0; in < sweep.size(); ++in) {
    if (sweep[in].empty()) continue;
    char title[256];
    std::snprintf(title, sizeof(title),
                  "Planar synthetic, %.1f px, %s, %d trials per cell; cells: share of trials with "
                  "rotation error < %.1f° (failures count as misses) / median rotation error / "
                  "median time per estimate",
                  sweep_noise_px[in], adaptive.describe().c_str(), options.trials,
                  kTargetRotationDeg);
    print_compact(title, "correspondences, outliers", sweep[in]);
  }
  if (!target_groups.empty()) {
    print_detailed("Planar synthetic, n = 15 (the issue's target case), " + adaptive.describe() +
                       "; medians and p95 over the trials with an estimate",
                   target_groups);
  }
  print_compact(
      "Planar synthetic, 1.0 px, 30 % outliers, camera tilted by an angle the planar "
      "solvers are not told (up_cam = z), " +
          adaptive.describe(),
      "correspondences, tilt", tilt_groups);
  print_compact("Rendered corridor legs, " + adaptive.describe(), "dataset", corridor_adaptive);

  if (!target_groups.empty()) {
    std::printf("\nTarget (n = %d: rotation error < %.1f° in >= %.0f %% of trials):\n",
                kTargetCorrespondences, kTargetRotationDeg, 100.0 * kTargetShare);
    for (size_t m = 0; m < kSweepMethods.size(); ++m) {
      std::string met, missed;
      for (const std::vector<Row>& rows : target_groups) {
        const Row& r = rows[m];
        char cell[64];
        std::snprintf(cell, sizeof(cell), "%.1f px/%s %% (%.1f %%)", r.noise_px,
                      percent(r.outlier_fraction).c_str(), 100.0 * r.share_on_target);
        std::string& list = r.share_on_target >= kTargetShare ? met : missed;
        list += (list.empty() ? "" : ", ") + std::string(cell);
      }
      std::printf("- %s: met at %s; missed at %s\n", short_name(kSweepMethods[m]),
                  met.empty() ? "none" : met.c_str(), missed.empty() ? "none" : missed.c_str());
    }
  }

  all_rows.insert(all_rows.begin(), fixed_rows.begin(), fixed_rows.end());
  if (!options.csv_path.empty() && !write_csv(options.csv_path, all_rows)) {
    std::fprintf(stderr, "relpose_bench: cannot write %s\n", options.csv_path.c_str());
    return 2;
  }
  std::printf("\ntotal runtime: %.1f s wall, %.1f s CPU\n", elapsed_s(start), process_cpu_s());
  return 0;
}

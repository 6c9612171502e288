// Reproduces, in simulation, Fig. 10 of [Textureless-Nav] (section V.B): the number of 3-D edge
// points measured on the floor-wall boundary as a function of the angle between the robot's
// direction and the wall (0..90 deg in 10 deg steps, 10 trials per angle), in a corridor of two
// parallel plain walls and a floor (here 5 m wide and 30 m long, no panels, default lighting).
//
// Each trial is one leg of 10 images over 1.25 m at heading 90 - angle deg (angle 90 faces the
// wall x = +2.5), centred near the origin with a seeded random lateral offset (+-0.3 m) and
// heading drift (+-0.5 deg spread over the leg), rendered by sim::Renderer (a distinct noise seed
// per image) and processed by the project's own perception: process_leg with default options.
//
// Counting uses the ground truth (this is evaluation code): each edge point, given in the first
// camera's frame, is mapped to the world with the TRUE world_from_cam0 = pose0.world_from_robot()
// * mount.robot_from_cam(); it is "on the floor-wall boundary" when |z| < 0.05 m and its
// horizontal distance to one of the wall lines |x| = 2.5 is < 0.05 m. "Within 2 m" counts the
// boundary points whose horizontal distance from the frame-0 camera is < 2 m. Means and standard
// deviations are over the trials whose motion was estimated (status ok); failures are counted.
//
// Diagnostics beyond the issue: the median translation-direction error of the estimated motion,
// and the same boundary count with the edge stage (measure_edges, default options) run on the TRUE
// camera motion, which separates the geometry of edge measurement from motion-estimation errors
// (--no-true-motion skips it; plotted to --png-true). --trials-csv has one row per leg,
// --points-csv every edge point (of both runs) in world coordinates.
//
// ./build/release/bench/edge_angle_study [--trials N] [--angles-step DEG] [--csv FILE] [--png FILE]
//
// Ceres logs through glog; GLOG_minloglevel=1 in the environment silences its warnings.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "common/stats.h"
#include "geometry/rigid3.h"
#include "pipeline/process_leg.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace {

constexpr double kWallX = 2.5;          // the two long walls are the lines |x| = kWallX
constexpr double kBoundaryTolM = 0.05;  // |z| and wall-distance tolerance for a boundary point
constexpr double kNearRangeM = 2.0;     // "within 2 m of the robot"
constexpr double kLegLengthM = 1.25;
constexpr int kImagesPerLeg = 10;
constexpr double kMaxLateralOffsetM = 0.3;
constexpr double kMaxDriftDeg = 0.5;

const char* const kWorldYaml = R"(name: edge_angle_study
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-2.5, -15.0], to: [-2.5, 15.0], albedo: 0.75}
  - {from: [ 2.5, -15.0], to: [ 2.5, 15.0], albedo: 0.75}
  - {from: [-2.5, -15.0], to: [ 2.5, -15.0], albedo: 0.75}
  - {from: [-2.5,  15.0], to: [ 2.5,  15.0], albedo: 0.75}
start: {position: [0.0, 0.0], heading_deg: 90.0}
)";

struct Args {
  int trials = 10;
  double angle_step_deg = 10.0;
  std::string csv = "edge_angle_study.csv";
  std::string png = "edge_angle_study.png";
  std::string png_true = "edge_angle_study_true_motion.png";  // diagnostic plot; "" : not written
  std::string trials_csv;                                     // empty: not written
  bool true_motion = true;  // also measure edges with the true motion (diagnostic column)
  std::string points_csv;   // empty: not written (debugging: every edge point in world coordinates)
};

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "edge_angle_study: error: " << message << "\n";
  std::exit(2);
}

Args parse_args(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    if (opt == "--no-true-motion") {
      args.true_motion = false;
      continue;
    }
    if (opt == "--help" || opt == "-h") {
      std::cout << "usage: edge_angle_study [--trials N] [--angles-step DEG] [--csv FILE] "
                   "[--png FILE]\n"
                   "                        [--trials-csv FILE] [--points-csv FILE] "
                   "[--png-true FILE] [--no-true-motion]\n";
      std::exit(0);
    }
    if (i + 1 >= argc) fail(opt + ": missing value");
    const std::string value = argv[++i];
    try {
      size_t used = 0;
      if (opt == "--trials") {
        args.trials = std::stoi(value, &used);
        if (used != value.size() || args.trials < 1) throw std::invalid_argument("");
      } else if (opt == "--angles-step") {
        args.angle_step_deg = std::stod(value, &used);
        if (used != value.size() || !(args.angle_step_deg > 0.0) || args.angle_step_deg > 90.0) {
          throw std::invalid_argument("");
        }
      } else if (opt == "--csv") {
        args.csv = value;
      } else if (opt == "--png") {
        args.png = value;
      } else if (opt == "--png-true") {
        args.png_true = value;
      } else if (opt == "--trials-csv") {
        args.trials_csv = value;
      } else if (opt == "--points-csv") {
        args.points_csv = value;
      } else {
        fail("unknown option " + opt);
      }
    } catch (const std::logic_error&) {
      fail(opt + ": invalid value '" + value + "'");
    }
  }
  return args;
}

// A small portable uniform generator on top of mt19937_64 (std::uniform_real_distribution is
// implementation-defined, which would make the per-trial offsets differ between standard
// libraries).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

struct Trial {
  double angle_deg = 0.0;
  int trial = 0;
  double lateral_offset_m = 0.0;
  double drift_deg = 0.0;
  bool motion_ok = false;
  std::string motion_status;
  int detected = 0, ambiguous = 0, matched = 0, triangulated = 0;
  int boundary = 0, boundary_near = 0;
  int tracks = 0, motion_points = 0, ransac_inliers = 0, chosen_features = 0;
  double ba_rms_mrad = 0.0;
  int boundary_true_motion =
      0;  // diagnostic: the same count with edges measured on the true motion
  int triangulated_true_motion = 0;
  double rotation_err_deg = 0.0;   // last frame's estimated vs. true cam0_from_camk
  double direction_err_deg = 0.0;  // angle between estimated and true translation
  double process_ms = 0.0;
  std::string points;  // rows of the --points-csv file
};

struct Row {
  double angle_deg = 0.0;
  int trials = 0;
  int ok = 0;
  double boundary_mean = 0.0, boundary_std = 0.0;
  double near_mean = 0.0;
  double triangulated_mean = 0.0, ambiguous_mean = 0.0;
  int failures = 0;
  // Diagnostics.
  double direction_err_median_deg = 0.0;  // estimated vs. true translation direction
  double true_boundary_mean = 0.0, true_boundary_std = 0.0;  // edges measured on the true motion
  double true_triangulated_mean = 0.0;
};

// The robot poses of one leg: heading 90 - theta (theta = 90 faces the wall x = +2.5), centred on
// the origin shifted sideways by the lateral offset, the heading drifting linearly by `drift_deg`
// over the leg; positions follow the drifting heading so the path length is exactly kLegLengthM.
std::vector<omninav::Pose2> leg_poses(double theta_deg, double lateral_m, double drift_deg) {
  const double h0 = (90.0 - theta_deg) * M_PI / 180.0;
  const double drift = drift_deg * M_PI / 180.0;
  const double step = kLegLengthM / (kImagesPerLeg - 1);
  std::vector<double> headings(kImagesPerLeg);
  for (int k = 0; k < kImagesPerLeg; ++k) headings[k] = h0 + drift * k / (kImagesPerLeg - 1);
  std::vector<Eigen::Vector2d> positions(kImagesPerLeg, Eigen::Vector2d::Zero());
  for (int k = 1; k < kImagesPerLeg; ++k) {
    const double h = 0.5 * (headings[k - 1] + headings[k]);
    positions[k] = positions[k - 1] + step * Eigen::Vector2d(std::cos(h), std::sin(h));
  }
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : positions) centroid += p;
  centroid /= kImagesPerLeg;
  const Eigen::Vector2d left(-std::sin(h0), std::cos(h0));
  std::vector<omninav::Pose2> poses(kImagesPerLeg);
  for (int k = 0; k < kImagesPerLeg; ++k) {
    poses[k].position_m = positions[k] - centroid + lateral_m * left;
    poses[k].heading_rad = headings[k];
  }
  return poses;
}

Trial run_trial(const omninav::sim::Renderer& renderer, const omninav::Calibration& calib,
                double theta_deg, int angle_index, int trial_index, bool collect_points,
                bool true_motion) {
  Trial t;
  t.angle_deg = theta_deg;
  t.trial = trial_index;
  std::mt19937_64 rng(0x5eed0000ULL + 1000ULL * static_cast<uint64_t>(angle_index) +
                      static_cast<uint64_t>(trial_index));
  t.lateral_offset_m = uniform(rng, -kMaxLateralOffsetM, kMaxLateralOffsetM);
  t.drift_deg = uniform(rng, -kMaxDriftDeg, kMaxDriftDeg);
  const auto poses = leg_poses(theta_deg, t.lateral_offset_m, t.drift_deg);

  omninav::Leg leg;
  leg.odometry_m = omninav::equally_spaced_odometry(kLegLengthM, static_cast<int>(poses.size()));
  for (int k = 0; k < kImagesPerLeg; ++k) {
    const uint64_t seed = 100000ULL * static_cast<uint64_t>(angle_index + 1) +
                          100ULL * static_cast<uint64_t>(trial_index) + static_cast<uint64_t>(k);
    leg.images.push_back(renderer.render(poses[k], seed));
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", k);
    leg.names.emplace_back(name);
  }

  const auto result = omninav::process_leg(leg, calib, {}, omninav::PipelineOptions{});
  t.process_ms = result.total_ms;
  t.motion_ok = result.motion.status == omninav::MotionStatus::kOk;
  t.motion_status = omninav::to_string(result.motion.status);
  t.detected = result.edges.detected;
  t.ambiguous = result.edges.ambiguous;
  t.matched = result.edges.matched;
  t.triangulated = result.edges.triangulated;

  const omninav::Rigid3d robot_from_cam = calib.mount.robot_from_cam();
  const omninav::Rigid3d world_from_cam0 = poses[0].world_from_robot() * robot_from_cam;
  if (t.motion_ok) {
    const auto& last = result.motion.frames.back().cam0_from_camk;
    if (last) {
      const omninav::Rigid3d truth =
          world_from_cam0.inverse() * poses.back().world_from_robot() * robot_from_cam;
      t.rotation_err_deg =
          omninav::rotation_angle_between(last->rotation, truth.rotation) * 180.0 / M_PI;
      const double c = last->translation.normalized().dot(truth.translation.normalized());
      t.direction_err_deg = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
    }
  }
  t.tracks = static_cast<int>(result.motion.tracking.tracks.size());
  t.motion_points = static_cast<int>(result.motion.points.size());
  t.ransac_inliers = result.motion.ransac_inliers;
  t.chosen_features = result.motion.chosen_feature_count;
  t.ba_rms_mrad = 1000.0 * result.motion.bundle.final_rms_rad;

  const Eigen::Vector2d cam0_xy = world_from_cam0.translation.head<2>();
  auto on_boundary_at = [&](const Eigen::Vector3d& w) {
    return std::abs(w.z()) < kBoundaryTolM && std::abs(std::abs(w.x()) - kWallX) < kBoundaryTolM;
  };
  std::ostringstream pts;
  auto dump = [&](const char* motion, const omninav::EdgePoint& p, const Eigen::Vector3d& w,
                  bool on_boundary) {
    pts << theta_deg << ',' << trial_index << ',' << motion << ',' << w.x() << ',' << w.y() << ','
        << w.z() << ',' << p.pixel.x() << ',' << p.pixel.y() << ',' << p.depth << ','
        << p.depth_sigma << ',' << p.parallax_deg << ',' << p.num_frames << ','
        << (on_boundary ? 1 : 0) << '\n';
  };
  if (true_motion) {
    // Diagnostic: edges measured with the true camera motion (separates the geometry of the edge
    // stage from errors of the estimated motion).
    std::vector<std::optional<omninav::Rigid3d>> truth;
    for (const auto& pose : poses) {
      truth.push_back(world_from_cam0.inverse() * pose.world_from_robot() * robot_from_cam);
    }
    const auto edges =
        omninav::measure_edges(leg.images, calib.camera, truth, omninav::PipelineOptions{}.edges);
    t.triangulated_true_motion = edges.triangulated;
    for (const omninav::EdgePoint& p : edges.points) {
      const Eigen::Vector3d w = world_from_cam0 * p.position;
      const bool on_boundary = on_boundary_at(w);
      if (on_boundary) ++t.boundary_true_motion;
      if (collect_points) dump("true", p, w, on_boundary);
    }
  }
  for (const omninav::EdgePoint& p : result.edges.points) {
    const Eigen::Vector3d w = world_from_cam0 * p.position;
    const bool on_boundary = on_boundary_at(w);
    const bool near = (w.head<2>() - cam0_xy).norm() < kNearRangeM;
    if (on_boundary) {
      ++t.boundary;
      if (near) ++t.boundary_near;
    }
    if (collect_points) dump("estimated", p, w, on_boundary);
  }
  t.points = pts.str();
  return t;
}

struct MeanStd {
  double mean = 0.0, std = 0.0;
};

// Mean and sample standard deviation (0 for one value, NaN for none).
MeanStd mean_std(const std::vector<double>& v) {
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / v.size();
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0};
}

// Means over the trials whose motion was estimated; failures are counted. The true-motion
// diagnostic does not depend on the estimated motion and is averaged over all trials.
Row summarise(double angle_deg, const std::vector<Trial>& trials) {
  Row r;
  r.angle_deg = angle_deg;
  r.trials = static_cast<int>(trials.size());
  std::vector<double> boundary, near, tri, amb, dir, true_boundary, true_tri;
  for (const Trial& t : trials) {
    true_boundary.push_back(t.boundary_true_motion);
    true_tri.push_back(t.triangulated_true_motion);
    if (!t.motion_ok) {
      ++r.failures;
      continue;
    }
    ++r.ok;
    boundary.push_back(t.boundary);
    near.push_back(t.boundary_near);
    tri.push_back(t.triangulated);
    amb.push_back(t.ambiguous);
    dir.push_back(t.direction_err_deg);
  }
  const MeanStd b = mean_std(boundary);
  r.boundary_mean = b.mean;
  r.boundary_std = b.std;
  r.near_mean = mean_std(near).mean;
  r.triangulated_mean = mean_std(tri).mean;
  r.ambiguous_mean = mean_std(amb).mean;
  r.direction_err_median_deg = omninav::median_or_nan(dir);
  const MeanStd tb = mean_std(true_boundary);
  r.true_boundary_mean = tb.mean;
  r.true_boundary_std = tb.std;
  r.true_triangulated_mean = mean_std(true_tri).mean;
  return r;
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) fail(path + ": write failed");
}

// The issue's columns, then diagnostics (true-motion columns only with the true-motion run).
std::string summary_csv(const std::vector<Row>& rows, bool with_true_motion) {
  std::ostringstream s;
  s << "angle_deg,trials,boundary_mean,boundary_std,boundary_within_2m_mean,triangulated_mean,"
       "ambiguous_mean,motion_failures,direction_err_median_deg";
  if (with_true_motion)
    s << ",boundary_true_motion_mean,boundary_true_motion_std,"
         "triangulated_true_motion_mean";
  s << '\n';
  for (const Row& r : rows) {
    s << fmt(r.angle_deg, 1) << ',' << r.trials << ',' << fmt(r.boundary_mean, 2) << ','
      << fmt(r.boundary_std, 2) << ',' << fmt(r.near_mean, 2) << ',' << fmt(r.triangulated_mean, 1)
      << ',' << fmt(r.ambiguous_mean, 1) << ',' << r.failures << ','
      << fmt(r.direction_err_median_deg, 2);
    if (with_true_motion) {
      s << ',' << fmt(r.true_boundary_mean, 2) << ',' << fmt(r.true_boundary_std, 2) << ','
        << fmt(r.true_triangulated_mean, 1);
    }
    s << '\n';
  }
  return s.str();
}

std::string trials_csv(const std::vector<Trial>& trials) {
  std::ostringstream s;
  s << "angle_deg,trial,lateral_offset_m,drift_deg,motion_status,detected,ambiguous,matched,"
       "triangulated,boundary,boundary_within_2m,boundary_true_motion,triangulated_true_motion,"
       "tracks,motion_points,ransac_inliers,chosen_features,ba_rms_mrad,rotation_err_deg,"
       "direction_err_deg,process_ms\n";
  for (const Trial& t : trials) {
    s << fmt(t.angle_deg, 1) << ',' << t.trial << ',' << fmt(t.lateral_offset_m, 4) << ','
      << fmt(t.drift_deg, 4) << ',' << t.motion_status << ',' << t.detected << ',' << t.ambiguous
      << ',' << t.matched << ',' << t.triangulated << ',' << t.boundary << ',' << t.boundary_near
      << ',' << t.boundary_true_motion << ',' << t.triangulated_true_motion << ',' << t.tracks
      << ',' << t.motion_points << ',' << t.ransac_inliers << ',' << t.chosen_features << ','
      << fmt(t.ba_rms_mrad, 2) << ',' << fmt(t.rotation_err_deg, 3) << ','
      << fmt(t.direction_err_deg, 3) << ',' << fmt(t.process_ms, 1) << '\n';
  }
  return s.str();
}

std::string markdown(const std::vector<Row>& rows, bool with_true_motion) {
  std::ostringstream s;
  s << "| angle (deg) | trials | boundary pts mean | std | within 2 m mean | triangulated mean "
       "| ambiguous mean | motion failures | transl. dir. err. median (deg) |";
  if (with_true_motion) s << " boundary pts, true motion: mean | std | triangulated, true motion |";
  s << "\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|";
  if (with_true_motion) s << "---:|---:|---:|";
  s << '\n';
  for (const Row& r : rows) {
    s << "| " << fmt(r.angle_deg, 0) << " | " << r.trials << " | " << fmt(r.boundary_mean, 1)
      << " | " << fmt(r.boundary_std, 1) << " | " << fmt(r.near_mean, 1) << " | "
      << fmt(r.triangulated_mean, 0) << " | " << fmt(r.ambiguous_mean, 0) << " | " << r.failures
      << " | " << fmt(r.direction_err_median_deg, 1) << " |";
    if (with_true_motion) {
      s << ' ' << fmt(r.true_boundary_mean, 1) << " | " << fmt(r.true_boundary_std, 1) << " | "
        << fmt(r.true_triangulated_mean, 0) << " |";
    }
    s << '\n';
  }
  return s.str();
}

// ---- plot ------------------------------------------------------------------------------------

// A "nice" tick spacing (1, 2 or 5 times a power of ten) giving about `target` intervals.
double nice_step(double range, int target) {
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

void put_centred(cv::Mat& img, const std::string& text, cv::Point centre, double scale,
                 const cv::Scalar& color, int thickness = 1) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  cv::putText(img, text, {centre.x - sz.width / 2, centre.y + sz.height / 2},
              cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& color,
                 int thickness) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double dash = 8.0, gap = 5.0;
  for (double s = 0.0; s < len; s += dash + gap) {
    const double e = std::min(len, s + dash);
    const cv::Point2d p = a + (b - a) * (s / len), q = a + (b - a) * (e / len);
    cv::line(img, p, q, color, thickness, cv::LINE_AA);
  }
}

struct Series {
  std::string label;
  std::vector<double> x, mean, std;  // std empty: no error bars
  cv::Scalar color;                  // BGR
  bool dashed = false;
  bool square_markers = false;
};

cv::Mat draw_plot(const std::vector<Series>& series, const std::string& title) {
  const int width = 900, height = 600;
  const int left = 95, right = 30, top = 78, bottom = 75;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grid(232, 232, 232), axis_grey(90, 90, 90);

  double y_max = 1.0;
  for (const Series& s : series) {
    for (size_t i = 0; i < s.mean.size(); ++i) {
      const double top_value = s.mean[i] + (s.std.empty() ? 0.0 : s.std[i]);
      if (std::isfinite(top_value)) y_max = std::max(y_max, top_value);
    }
  }
  const double y_tick = nice_step(y_max * 1.08, 6);
  y_max = std::ceil(y_max * 1.08 / y_tick) * y_tick;
  const double x_min = 0.0, x_max = 90.0;

  const int pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double x) { return left + (x - x_min) / (x_max - x_min) * pw; };
  auto py = [&](double y) { return top + ph - y / y_max * ph; };

  // Grid and ticks.
  for (int i = 0; i * y_tick <= y_max + 1e-9; ++i) {
    const double y = i * y_tick;
    const int yy = static_cast<int>(std::lround(py(y)));
    cv::line(img, {left, yy}, {left + pw, yy}, grid, 1, cv::LINE_AA);
    cv::line(img, {left - 5, yy}, {left, yy}, axis_grey, 1, cv::LINE_AA);
    const std::string label = fmt(y, y_tick < 1.0 ? 1 : 0);
    int baseline = 0;
    const cv::Size sz = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
    cv::putText(img, label, {left - 9 - sz.width, yy + sz.height / 2}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, black, 1, cv::LINE_AA);
  }
  for (int x = 0; x <= 90; x += 10) {
    const int xx = static_cast<int>(std::lround(px(x)));
    cv::line(img, {xx, top}, {xx, top + ph}, grid, 1, cv::LINE_AA);
    cv::line(img, {xx, top + ph}, {xx, top + ph + 5}, axis_grey, 1, cv::LINE_AA);
    put_centred(img, std::to_string(x), {xx, top + ph + 18}, 0.45, black);
  }
  cv::rectangle(img, cv::Point(left, top), cv::Point(left + pw, top + ph), axis_grey, 1,
                cv::LINE_AA);

  // Axis labels (the y label is drawn horizontally on its own canvas and rotated).
  put_centred(img, "angle between robot direction and wall (deg)", {left + pw / 2, height - 25},
              0.6, black);
  {
    const std::string label = "edge points on floor-wall boundary";
    int baseline = 0;
    const cv::Size sz = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &baseline);
    cv::Mat canvas(sz.height + baseline + 6, sz.width + 6, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(canvas, label, {3, sz.height + 3}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(canvas, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x0 = 18, y0 = top + ph / 2 - rotated.rows / 2;
    if (y0 >= 0 && y0 + rotated.rows <= height) {
      rotated.copyTo(img(cv::Rect(x0, y0, rotated.cols, rotated.rows)));
    }
  }
  put_centred(img, title, {width / 2, 24}, 0.62, black);

  auto marker = [&](const Series& s, cv::Point2d p) {
    if (s.square_markers) {
      cv::rectangle(img, cv::Point2d(p.x - 4, p.y - 4), cv::Point2d(p.x + 4, p.y + 4), s.color,
                    cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(img, p, 5, s.color, cv::FILLED, cv::LINE_AA);
      cv::circle(img, p, 5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  };
  auto segment = [&](const Series& s, cv::Point2d a, cv::Point2d b) {
    if (s.dashed) {
      dashed_line(img, a, b, s.color, 2);
    } else {
      cv::line(img, a, b, s.color, 2, cv::LINE_AA);
    }
  };

  // Legend (one row above the plot), then the series, the first one drawn last (on top).
  int lx = left + 10;
  for (const Series& s : series) {
    const cv::Point2d a(lx, 54), b(lx + 30, 54);
    segment(s, a, b);
    marker(s, (a + b) * 0.5);
    cv::putText(img, s.label, {lx + 40, 59}, cv::FONT_HERSHEY_SIMPLEX, 0.46, black, 1, cv::LINE_AA);
    int baseline = 0;
    lx += 40 + cv::getTextSize(s.label, cv::FONT_HERSHEY_SIMPLEX, 0.46, 1, &baseline).width + 30;
  }
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    const Series& s = *it;
    std::vector<cv::Point2d> pts;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.mean[i])) continue;
      const double x = px(s.x[i]);
      pts.emplace_back(x, py(s.mean[i]));
      if (s.std.empty()) continue;
      const double y_lo = py(std::max(0.0, s.mean[i] - s.std[i]));
      const double y_hi = py(s.mean[i] + s.std[i]);
      cv::line(img, cv::Point2d(x, y_lo), cv::Point2d(x, y_hi), s.color, 1, cv::LINE_AA);
      cv::line(img, cv::Point2d(x - 6, y_lo), cv::Point2d(x + 6, y_lo), s.color, 1, cv::LINE_AA);
      cv::line(img, cv::Point2d(x - 6, y_hi), cv::Point2d(x + 6, y_hi), s.color, 1, cv::LINE_AA);
    }
    for (size_t i = 1; i < pts.size(); ++i) segment(s, pts[i - 1], pts[i]);
    for (const auto& p : pts) marker(s, p);
  }
  return img;
}

void write_png(const std::string& path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    fail(path + ": cannot write PNG (" + e.err + ")");
  }
  if (!ok) fail(path + ": cannot write PNG");
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  try {
    const auto t_start = std::chrono::steady_clock::now();
    const omninav::Calibration calib = omninav::load_calibration("default");
    const omninav::sim::World world = omninav::sim::parse_world(kWorldYaml, "edge_angle_study");
    const omninav::sim::Renderer renderer(world, calib);

    std::vector<double> angles;
    for (int i = 0;; ++i) {
      const double a = i * args.angle_step_deg;
      if (a > 90.0 + 1e-9) break;
      angles.push_back(a);
    }

    std::vector<Trial> all_trials;
    std::vector<Row> rows;
    for (size_t ai = 0; ai < angles.size(); ++ai) {
      const auto t_angle = std::chrono::steady_clock::now();
      std::vector<Trial> trials;
      for (int t = 0; t < args.trials; ++t) {
        trials.push_back(run_trial(renderer, calib, angles[ai], static_cast<int>(ai), t,
                                   !args.points_csv.empty(), args.true_motion));
      }
      rows.push_back(summarise(angles[ai], trials));
      all_trials.insert(all_trials.end(), trials.begin(), trials.end());
      const Row& r = rows.back();
      std::cerr
          << "angle " << fmt(angles[ai], 0) << " deg: boundary " << fmt(r.boundary_mean, 1)
          << " +- " << fmt(r.boundary_std, 1) << ", within 2 m " << fmt(r.near_mean, 1)
          << ", triangulated " << fmt(r.triangulated_mean, 0) << ", failures " << r.failures << " ("
          << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_angle).count(),
                 1)
          << " s)\n";
    }

    write_text(args.csv, summary_csv(rows, args.true_motion));
    if (!args.trials_csv.empty()) write_text(args.trials_csv, trials_csv(all_trials));
    if (!args.points_csv.empty()) {
      std::string text =
          "angle_deg,trial,motion,x,y,z,u,v,depth,depth_sigma,parallax_deg,frames,boundary\n";
      for (const Trial& t : all_trials) text += t.points;
      write_text(args.points_csv, text);
    }

    const cv::Scalar blue(189, 114, 0), orange(25, 83, 217), green(60, 150, 40);  // BGR
    Series pipeline{"all boundary points (mean +- 1 std)", {}, {}, {}, blue, false, false};
    Series near{"boundary points within 2 m (mean)", {}, {}, {}, orange, true, true};
    Series truth{
        "edges measured on the TRUE motion (mean +- 1 std)", {}, {}, {}, green, false, true};
    for (const Row& r : rows) {
      for (Series* s : {&pipeline, &near, &truth}) s->x.push_back(r.angle_deg);
      pipeline.mean.push_back(r.boundary_mean);
      pipeline.std.push_back(r.boundary_std);
      near.mean.push_back(r.near_mean);
      truth.mean.push_back(r.true_boundary_mean);
      truth.std.push_back(r.true_boundary_std);
    }
    const std::string trials_text = std::to_string(args.trials) + " trials/angle";
    write_png(args.png,
              draw_plot({pipeline, near},
                        "Floor-wall boundary edge points vs. driving angle (process_leg, " +
                            trials_text + ")"));
    if (args.true_motion && !args.png_true.empty()) {
      pipeline.label = "process_leg (estimated motion)";
      pipeline.std.clear();
      write_png(
          args.png_true,
          draw_plot({truth, pipeline}, "Diagnostic: edge stage on the true vs. estimated motion (" +
                                           trials_text + ")"));
    }

    std::cout << markdown(rows, args.true_motion);
    std::cerr
        << "total "
        << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(), 1)
        << " s; wrote " << args.csv << ", " << args.png
        << (args.true_motion && !args.png_true.empty() ? ", " + args.png_true : "")
        << (args.trials_csv.empty() ? "" : ", " + args.trials_csv)
        << (args.points_csv.empty() ? "" : ", " + args.points_csv) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "edge_angle_study: error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <vector>

#include "common/options.h"
#include "geometry/rigid3.h"

namespace omninav {

struct BundleObservation {
  int frame = 0;
  int point = 0;
  Eigen::Vector3d bearing;  // unit ray in camera `frame`
};

// Frames are cam0_from_camk (frame 0 is the gauge: held at identity); points in frame 0.
struct BundleProblem {
  std::vector<Rigid3d> cam0_from_camk;
  std::vector<Eigen::Vector3d> points;
  std::vector<BundleObservation> observations;
  // Scale gauge: frame `scale_frame` (-1: the last) is held at `scale_distance` from frame 0
  // (the odometry's distance; 1 when none is known, the translation then a unit direction).
  int scale_frame = -1;
  double scale_distance = 1.0;
};

// The robot drives on a floor: every camera of a leg stays level with frame 0 and at its height.
// Soft priors (Gaussian, no robust loss) added to the rays' residuals, each weighted as a ray
// observation of `ray_sigma_rad` noise would be at one sigma of the prior.
// The default tolerances: a robot driving straight on an indoor floor pitches and rolls far less
// than 0.2 deg within a leg.
inline constexpr double kFloorTiltSigmaDeg = 0.2;
inline constexpr double kFloorHeightSigma = 0.01;

struct FloorPrior {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();              // the vertical in the camera frame
  double tilt_sigma_rad = kFloorTiltSigmaDeg * M_PI / 180.0;  // 1 sigma of a frame's tilt
  double height_sigma = kFloorHeightSigma;  // 1 sigma of its height above frame 0, per
                                            // unit of the problem's scale_distance
  double ray_sigma_rad = 1e-3;  // the rays' expected noise (the gate's expected_noise_rad)

  void check() const;
};

struct BundleOptions {
  double loss_scale_rad = 0.004;  // Cauchy loss scale on the angular residual
  // Per adjustment. Legs whose rays barely fix a pose creep to the minimum: at 50, 7 of 76 good
  // rendered legs (four cameras) stopped with the cost still falling; at 200 all 300 good legs
  // measured converge (docs/design/motion.md, "The quality gate").
  int max_iterations = 200;
  int num_threads = 1;
  std::optional<FloorPrior> floor_prior;  // unset: rays alone (the papers' adjustment)

  void check() const;
};
void declare_options(OptionTable& t, BundleOptions& o);

struct BundleReport {
  bool converged = false;
  int iterations = 0;
  double initial_rms_rad = 0.0;
  double final_rms_rad = 0.0;
};

// Bundle adjustment over all frames and points of a leg (Ceres): residuals are the angle between
// each observed ray and the predicted direction, expressed in the tangent plane of the observed
// ray (2 components, radians), with a robust (Cauchy) loss. Frame 0 is fixed; the scale frame's
// translation lives on a sphere of radius `scale_distance`. A gauge naming frame 0 or no frame,
// or a distance that is not positive, is a programming error (std::invalid_argument).
BundleReport bundle_adjust(BundleProblem* problem, const BundleOptions& options);

// Per-observation angular residual (radians) of a problem as it stands.
std::vector<double> angular_residuals(const BundleProblem& problem);

}  // namespace omninav

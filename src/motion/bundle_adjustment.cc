#include "motion/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <glog/logging.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "common/error.h"
#include "geometry/bearing.h"

namespace omninav {

void FloorPrior::check() const {
  if (!(up.norm() > 0.0) || !up.allFinite()) {
    throw_input_error("bundle options", 0, "floor_prior.up", "must be a non-zero vector");
  }
  if (!(tilt_sigma_rad > 0.0)) {
    throw_input_error("bundle options", 0, "floor_prior.tilt_sigma_rad", "must be > 0");
  }
  if (!(height_sigma > 0.0)) {
    throw_input_error("bundle options", 0, "floor_prior.height_sigma", "must be > 0");
  }
  if (!(ray_sigma_rad > 0.0)) {
    throw_input_error("bundle options", 0, "floor_prior.ray_sigma_rad", "must be > 0");
  }
}

void declare_options(OptionTable& t, BundleOptions& o) {
  t.add("loss_scale_rad", &o.loss_scale_rad, "Cauchy loss scale on the angular residual (rad)",
        Bounds::above_to(0, 1));
  t.add("max_iterations", &o.max_iterations, "solver iterations per adjustment",
        Bounds::in(1, 100000));
  t.add("num_threads", &o.num_threads, "solver threads", Bounds::in(1, 256));
  // not options: floor_prior (estimate_leg_motion sets it from MotionOptions' floor_* and level_*)
}

void BundleOptions::check() const {
  if (floor_prior) floor_prior->check();
  check_declared(*this, "bundle options");
}

namespace {

// Angular residual of one observation: the predicted direction p = R_k (X - c_k) (camk_from_cam0
// rotation R_k, camera centre c_k = position_scale * position parameter, in frame 0), normalised
// and expressed in the tangent basis (e1, e2) of the observed ray: (e1 . p^, e2 . p^), i.e. the
// sine of the angular error split into two components (radians for small errors).
struct RayResidual {
  RayResidual(const Eigen::Vector3d& bearing, double position_scale) : scale(position_scale) {
    tangent_basis(bearing, &e1, &e2);
  }

  template <typename T>
  bool operator()(const T* rotation_wxyz, const T* position, const T* point, T* residual) const {
    const T d[3] = {point[0] - T(scale) * position[0], point[1] - T(scale) * position[1],
                    point[2] - T(scale) * position[2]};
    T p[3];
    ceres::QuaternionRotatePoint(rotation_wxyz, d, p);
    return finish(p, residual);
  }

  template <typename T>
  bool finish(const T* p, T* residual) const {
    const T norm = ceres::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (!(norm > T(1e-12))) return false;
    residual[0] = (T(e1.x()) * p[0] + T(e1.y()) * p[1] + T(e1.z()) * p[2]) / norm;
    residual[1] = (T(e2.x()) * p[0] + T(e2.y()) * p[1] + T(e2.z()) * p[2]) / norm;
    return true;
  }

  Eigen::Vector3d e1, e2;
  double scale;
};

// Observation in the gauge frame 0 (identity pose): only the point is free.
struct RayResidualFrame0 {
  explicit RayResidualFrame0(const Eigen::Vector3d& bearing) : ray(bearing, 1.0) {}
  template <typename T>
  bool operator()(const T* point, T* residual) const {
    return ray.finish(point, residual);
  }
  RayResidual ray;
};

// FloorPrior on one frame: its camk_from_cam0 rotation maps the vertical onto itself (tilt,
// 3 components, the one along the vertical of second order) and its centre (position_scale *
// position, frame 0) has no height; each scaled to ray-equivalent radians.
struct FloorPriorResidual {
  FloorPriorResidual(const FloorPrior& prior, double position_scale)
      : up(prior.up.normalized()),
        tilt_weight(prior.ray_sigma_rad / prior.tilt_sigma_rad),
        height_weight(prior.ray_sigma_rad / prior.height_sigma),
        scale(position_scale) {}

  template <typename T>
  bool operator()(const T* rotation_wxyz, const T* position, T* residual) const {
    const T u[3] = {T(up.x()), T(up.y()), T(up.z())};
    T up_k[3];
    ceres::QuaternionRotatePoint(rotation_wxyz, u, up_k);
    for (int i = 0; i < 3; ++i) residual[i] = T(tilt_weight) * (up_k[i] - u[i]);
    residual[3] =
        T(height_weight * scale) * (u[0] * position[0] + u[1] * position[1] + u[2] * position[2]);
    return true;
  }

  Eigen::Vector3d up;
  double tilt_weight, height_weight, scale;
};

double rms(const std::vector<double>& residuals) {
  if (residuals.empty()) return 0.0;
  double s = 0;
  for (double r : residuals) s += r * r;
  return std::sqrt(s / residuals.size());
}

// The prior on every frame the rays constrain (height relative to the leg: per unit of the scale
// frame's distance).
void add_floor_prior(const FloorPrior& prior, double scale_distance, int scale_frame,
                     std::vector<std::array<double, 4>>* rotations,
                     std::vector<std::array<double, 3>>* positions, ceres::Problem* problem) {
  for (size_t k = 1; k < rotations->size(); ++k) {
    if (!problem->HasParameterBlock((*rotations)[k].data())) continue;
    const double position_scale = static_cast<int>(k) == scale_frame ? 1.0 : 1.0 / scale_distance;
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<FloorPriorResidual, 4, 4, 3>(
                                  new FloorPriorResidual(prior, position_scale)),
                              nullptr, (*rotations)[k].data(), (*positions)[k].data());
  }
}

}  // namespace

std::vector<double> angular_residuals(const BundleProblem& problem) {
  std::vector<double> out;
  out.reserve(problem.observations.size());
  for (const BundleObservation& obs : problem.observations) {
    const Rigid3d camk_from_cam0 = problem.cam0_from_camk[obs.frame].inverse();
    const Eigen::Vector3d p = camk_from_cam0 * problem.points[obs.point];
    out.push_back(angle_between(p, obs.bearing));
  }
  return out;
}

namespace {

// Solves `problem` with the adjustment's solver settings.
ceres::Solver::Summary solve_quietly(const BundleOptions& options, ceres::Problem* problem) {
  // Ceres reports a degenerate step (a leg whose rays barely constrain a pose) as a glog warning
  // on stderr; the caller gets the outcome in the summary, so keep the library quiet below errors.
  static std::once_flag quiet_glog;
  std::call_once(quiet_glog, [] { FLAGS_minloglevel = google::GLOG_ERROR; });
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = options.num_threads;
  solver_options.function_tolerance = 1e-8;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-9;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, problem, &summary);
  return summary;
}

}  // namespace

BundleReport bundle_adjust(BundleProblem* problem, const BundleOptions& options) {
  options.check();
  BundleReport report;
  const int num_frames = static_cast<int>(problem->cam0_from_camk.size());
  report.initial_rms_rad = rms(angular_residuals(*problem));
  if (num_frames < 2 || problem->observations.empty()) return report;

  // Parameters: per frame k >= 1 the camk_from_cam0 rotation (w, x, y, z) and the camera centre
  // in frame 0; the scale frame's centre is scale_distance * (unit vector).
  const int last = problem->scale_frame < 0 ? num_frames - 1 : problem->scale_frame;
  const double scale_distance = problem->scale_distance;
  if (last < 1 || last >= num_frames) {
    throw std::invalid_argument("bundle_adjust: the scale gauge must name a frame other than 0");
  }
  if (!(scale_distance > 0.0)) {
    throw std::invalid_argument("bundle_adjust: the scale gauge's distance must be > 0");
  }
  std::vector<std::array<double, 4>> rotations(num_frames);
  std::vector<std::array<double, 3>> positions(num_frames);
  for (int k = 0; k < num_frames; ++k) {
    const Eigen::Quaterniond q(problem->cam0_from_camk[k].rotation.transpose());
    rotations[k] = {q.w(), q.x(), q.y(), q.z()};
    Eigen::Vector3d c = problem->cam0_from_camk[k].translation;
    if (k == last) {
      c = c.norm() > 1e-12 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d::UnitX();
    }
    positions[k] = {c.x(), c.y(), c.z()};
  }

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres::QuaternionManifold quaternion_manifold;
  ceres::SphereManifold<3> sphere_manifold;
  ceres::CauchyLoss loss(options.loss_scale_rad);

  for (const BundleObservation& obs : problem->observations) {
    double* point = problem->points[obs.point].data();
    if (obs.frame == 0) {
      ceres_problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RayResidualFrame0, 2, 3>(
                                         new RayResidualFrame0(obs.bearing)),
                                     &loss, point);
    } else {
      const double scale = obs.frame == last ? scale_distance : 1.0;
      ceres_problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RayResidual, 2, 4, 3, 3>(
                                         new RayResidual(obs.bearing, scale)),
                                     &loss, rotations[obs.frame].data(),
                                     positions[obs.frame].data(), point);
    }
  }
  if (options.floor_prior)
    add_floor_prior(*options.floor_prior, scale_distance, last, &rotations, &positions,
                    &ceres_problem);
  for (int k = 1; k < num_frames; ++k) {
    if (!ceres_problem.HasParameterBlock(rotations[k].data())) continue;
    ceres_problem.SetManifold(rotations[k].data(), &quaternion_manifold);
    if (k == last) ceres_problem.SetManifold(positions[k].data(), &sphere_manifold);
  }

  const ceres::Solver::Summary summary = solve_quietly(options, &ceres_problem);

  for (int k = 1; k < num_frames; ++k) {
    const Eigen::Quaterniond q(rotations[k][0], rotations[k][1], rotations[k][2], rotations[k][3]);
    const double scale = k == last ? scale_distance : 1.0;
    problem->cam0_from_camk[k].rotation = q.normalized().toRotationMatrix().transpose();
    problem->cam0_from_camk[k].translation =
        scale * Eigen::Vector3d(positions[k][0], positions[k][1], positions[k][2]);
  }
  problem->cam0_from_camk[0] = Rigid3d{};
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.iterations = static_cast<int>(summary.iterations.size());
  report.final_rms_rad = rms(angular_residuals(*problem));
  return report;
}

}  // namespace omninav

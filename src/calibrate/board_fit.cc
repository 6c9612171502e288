#include "calibrate/board_fit.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <glog/logging.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>

#include "common/error.h"

namespace omninav {

void MeiFitOptions::check() const {
  if (max_iterations < 1) throw_input_error("mei fit options", 0, "max_iterations", "must be >= 1");
  if (!(epsilon > 0.0)) throw_input_error("mei fit options", 0, "epsilon", "must be > 0");
}

void HyperboloidFitOptions::check() const {
  if (!(b_m > 0.0) || !std::isfinite(b_m)) {
    throw_input_error("hyperboloid fit options", 0, "b_m", "must be > 0");
  }
  if (max_iterations < 1) {
    throw_input_error("hyperboloid fit options", 0, "max_iterations", "must be >= 1");
  }
  if (!(max_xi > 0.05 && max_xi < 1.0)) {
    throw_input_error("hyperboloid fit options", 0, "max_xi", "must be in (0.05, 1)");
  }
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Our camera frame is OpenCV's sphere frame with z flipped (camera/mei_model.h). OpenCV's board
// pose (R, t) maps a board corner X (z = 0) to F (R X + t) in ours, F = diag(1, 1, -1). F R is a
// reflection; F R F is a rotation and gives the same points because F X = X on the board.
Rigid3d ours_from_opencv_pose(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d r_cv;
  cv::Rodrigues(rvec, r_cv);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = r_cv(i, j);
  }
  const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();
  return {flip * r * flip, flip * Eigen::Vector3d(tvec[0], tvec[1], tvec[2])};
}

// Pose parameters for Ceres: angle-axis (3) then translation (3).
std::array<double, 6> pose_parameters(const Rigid3d& pose) {
  const Eigen::AngleAxisd aa(pose.rotation);
  const Eigen::Vector3d w = aa.angle() * aa.axis();
  return {w.x(), w.y(), w.z(), pose.translation.x(), pose.translation.y(), pose.translation.z()};
}

Rigid3d pose_from_parameters(const std::array<double, 6>& p) {
  const Eigen::Vector3d w(p[0], p[1], p[2]);
  const double angle = w.norm();
  Rigid3d pose;
  if (angle > 0.0) pose.rotation = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  pose.translation = {p[3], p[4], p[5]};
  return pose;
}

// An orthonormal basis (e1, e2) of the plane perpendicular to the unit vector `b`.
void tangent_basis(const Eigen::Vector3d& b, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  const Eigen::Vector3d helper =
      std::abs(b.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *e1 = b.cross(helper).normalized();
  *e2 = b.cross(*e1);
}

// The board's pose from the rays of its corners: rays b ~ [r1 r2 t] (X, Y, 1), two linear
// equations per corner (the ray's tangent directions are perpendicular to H x), H from the SVD's
// null vector, then the nearest rotation. Board coordinates are scaled to ~1 for conditioning.
std::optional<Rigid3d> planar_pose_from_rays(const std::vector<Eigen::Vector3d>& rays,
                                             const std::vector<Eigen::Vector3d>& board_points) {
  const size_t n = rays.size();
  if (n < 4) return std::nullopt;
  double extent = 0.0;
  for (const Eigen::Vector3d& x : board_points) extent = std::max(extent, x.head<2>().norm());
  if (!(extent > 0.0)) return std::nullopt;
  Eigen::MatrixXd a(2 * n, 9);
  for (size_t k = 0; k < n; ++k) {
    Eigen::Vector3d e1, e2;
    tangent_basis(rays[k], &e1, &e2);
    const Eigen::Vector3d x(board_points[k].x() / extent, board_points[k].y() / extent, 1.0);
    for (int i = 0; i < 3; ++i) {
      a.block<1, 3>(2 * k, 3 * i) = e1(i) * x.transpose();
      a.block<1, 3>(2 * k + 1, 3 * i) = e2(i) * x.transpose();
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd h_vec = svd.matrixV().col(8);
  Eigen::Matrix3d h;
  h << h_vec.segment<3>(0).transpose(), h_vec.segment<3>(3).transpose(),
      h_vec.segment<3>(6).transpose();
  // The null vector's sign: the corners must lie along their rays, not opposite.
  double along = 0.0;
  for (size_t k = 0; k < n; ++k) {
    along += rays[k].dot(
        h * Eigen::Vector3d(board_points[k].x() / extent, board_points[k].y() / extent, 1.0));
  }
  if (along < 0.0) h = -h;
  const double scale = 2.0 / (h.col(0).norm() + h.col(1).norm());
  if (!std::isfinite(scale)) return std::nullopt;
  Eigen::Matrix3d r;
  r.col(0) = scale * h.col(0);
  r.col(1) = scale * h.col(1);
  r.col(2) = r.col(0).cross(r.col(1));
  const Eigen::JacobiSVD<Eigen::Matrix3d> rsvd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (rsvd.matrixU() * rsvd.matrixV().transpose()).determinant() > 0.0 ? 1.0 : -1.0;
  return Rigid3d{rsvd.matrixU() * d * rsvd.matrixV().transpose(), scale * extent * h.col(2)};
}

// A board corner in the camera frame at the pose parameters `pose` (pose_parameters), on any
// scalar type.
template <typename T>
Eigen::Matrix<T, 3, 1> cam_from_board_point(const T* pose, const Eigen::Vector3d& corner) {
  const T corner_t[3] = {T(corner.x()), T(corner.y()), T(corner.z())};
  T p[3];
  ceres::AngleAxisRotatePoint(pose, corner_t, p);
  return Eigen::Matrix<T, 3, 1>(p[0] + pose[3], p[1] + pose[4], p[2] + pose[5]);
}

// Reprojection residual of one corner under a fixed model (its params()): only the board's pose
// is free, differentiated through the model's own projection (Model::project_with).
template <typename Model>
struct PoseOnlyResidual {
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    std::array<T, Model::kNumParams> params;
    for (int i = 0; i < Model::kNumParams; ++i) params[i] = T(model_params[i]);
    const auto pixel = Model::project_with(params.data(), cam_from_board_point(pose, corner));
    if (!pixel) return false;
    residual[0] = pixel->x() - T(observed.x());
    residual[1] = pixel->y() - T(observed.y());
    return true;
  }
  std::array<double, Model::kNumParams> model_params;
  Eigen::Vector3d corner;
  Eigen::Vector2d observed;
};

void quiet_ceres_logging() {
  // Ceres reports degenerate steps as glog warnings on stderr; outcomes are in the summaries.
  static std::once_flag quiet;
  std::call_once(quiet, [] { FLAGS_minloglevel = google::GLOG_ERROR; });
}

}  // namespace

template <typename Model>
std::optional<Rigid3d> fit_board_pose(const Model& model, const BoardView& view,
                                      const BoardSpec& board) {
  const std::vector<Eigen::Vector3d> corners = board.corners_in_board();
  std::vector<Eigen::Vector3d> rays, points;
  for (size_t k = 0; k < corners.size(); ++k) {
    if (const auto ray = model.unproject(view.corners_px[k])) {
      rays.push_back(*ray);
      points.push_back(corners[k]);
    }
  }
  const std::optional<Rigid3d> start = planar_pose_from_rays(rays, points);
  if (!start) return std::nullopt;
  std::array<double, 6> p = pose_parameters(*start);
  quiet_ceres_logging();
  ceres::Problem problem;
  for (size_t k = 0; k < corners.size(); ++k) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PoseOnlyResidual<Model>, 2, 6>(
            new PoseOnlyResidual<Model>{model.params(), corners[k], view.corners_px[k]}),
        nullptr, p.data());
  }
  ceres::Solver::Options options;
  options.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return std::nullopt;
  return pose_from_parameters(p);
}

template std::optional<Rigid3d> fit_board_pose(const MeiModel&, const BoardView&, const BoardSpec&);
template std::optional<Rigid3d> fit_board_pose(const HyperboloidModel&, const BoardView&,
                                               const BoardSpec&);

namespace {

// Per-view and overall RMS from the poses.
template <typename Model>
void score_fit(const std::vector<BoardView>& views, const BoardSpec& board, BoardFit<Model>* fit) {
  fit->rms_px.assign(views.size(), kNaN);
  double sum_sq = 0.0;
  size_t count = 0;
  fit->views_used = 0;
  for (size_t k = 0; k < views.size(); ++k) {
    if (!fit->cam_from_board[k]) continue;
    const double rms = reprojection_rms_px(fit->model, *fit->cam_from_board[k], board, views[k]);
    fit->rms_px[k] = rms;
    if (!std::isfinite(rms)) continue;
    sum_sq += rms * rms * views[k].corners_px.size();
    count += views[k].corners_px.size();
    ++fit->views_used;
  }
  fit->rms_px_overall = count > 0 ? std::sqrt(sum_sq / count) : kNaN;
}

int mei_flags(const MeiFitOptions& options) {
  int flags = 0;
  if (options.fix_skew) flags |= cv::omnidir::CALIB_FIX_SKEW;
  if (options.fix_tangential) flags |= cv::omnidir::CALIB_FIX_P1 | cv::omnidir::CALIB_FIX_P2;
  return flags;
}

// The views as cv::omnidir::calibrate takes them: 1 x N CV_64FC3 board and CV_64FC2 image points.
void to_opencv_points(const std::vector<BoardView>& views, const BoardSpec& board,
                      std::vector<cv::Mat>* object_points, std::vector<cv::Mat>* image_points) {
  const std::vector<Eigen::Vector3d> corners = board.corners_in_board();
  const int n = static_cast<int>(corners.size());
  for (const BoardView& view : views) {
    cv::Mat obj(1, n, CV_64FC3), img(1, n, CV_64FC2);
    for (int k = 0; k < n; ++k) {
      obj.at<cv::Vec3d>(0, k) = {corners[k].x(), corners[k].y(), corners[k].z()};
      img.at<cv::Vec2d>(0, k) = {view.corners_px[k].x(), view.corners_px[k].y()};
    }
    object_points->push_back(obj);
    image_points->push_back(img);
  }
}

MeiModel mei_from_opencv(const cv::Mat& k_mat, double xi, const cv::Mat& d_mat) {
  const cv::Matx33d k = k_mat;
  const cv::Vec4d d(d_mat.ptr<double>());
  MeiModel m;
  m.xi = xi;
  m.fx = k(0, 0);
  m.fy = k(1, 1);
  m.skew = k(0, 1);
  m.cx = k(0, 2);
  m.cy = k(1, 2);
  m.k1 = d[0];
  m.k2 = d[1];
  m.p1 = d[2];
  m.p2 = d[3];
  return m;
}

}  // namespace

template <typename Model>
std::vector<Eigen::Vector2d> reproject_corners(const Model& model, const Rigid3d& cam_from_board,
                                               const BoardSpec& board) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector3d& x : board.corners_in_board()) {
    const auto pixel = model.project(cam_from_board * x);
    out.push_back(pixel ? *pixel : Eigen::Vector2d(kNaN, kNaN));
  }
  return out;
}

template <typename Model>
double reprojection_rms_px(const Model& model, const Rigid3d& cam_from_board,
                           const BoardSpec& board, const BoardView& view) {
  const std::vector<Eigen::Vector2d> projected = reproject_corners(model, cam_from_board, board);
  double sum_sq = 0.0;
  for (size_t k = 0; k < projected.size(); ++k) {
    sum_sq += (projected[k] - view.corners_px[k]).squaredNorm();
  }
  return std::sqrt(sum_sq / projected.size());  // NaN when any corner did not project
}

template std::vector<Eigen::Vector2d> reproject_corners(const MeiModel&, const Rigid3d&,
                                                        const BoardSpec&);
template std::vector<Eigen::Vector2d> reproject_corners(const HyperboloidModel&, const Rigid3d&,
                                                        const BoardSpec&);
template double reprojection_rms_px(const MeiModel&, const Rigid3d&, const BoardSpec&,
                                    const BoardView&);
template double reprojection_rms_px(const HyperboloidModel&, const Rigid3d&, const BoardSpec&,
                                    const BoardView&);

std::optional<BoardFit<MeiModel>> fit_mei(const std::vector<BoardView>& views,
                                          const BoardSpec& board, int width_px, int height_px,
                                          const MeiFitOptions& options) {
  options.check();
  if (views.empty()) return std::nullopt;
  std::vector<cv::Mat> object_points, image_points;
  to_opencv_points(views, board, &object_points, &image_points);
  cv::Mat k, xi_mat, d;  // cv::Mat: OpenCV creates them 3x3, 1x1, 1x4
  std::vector<cv::Vec3d> rvecs, tvecs;
  cv::Mat used;
  // OpenCV's damped Gauss-Newton takes full steps only after ~300 iterations (its step factor is
  // 1 - 0.99^(iteration + 1)), so the count, not the tolerance, usually ends it.
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                  options.max_iterations, options.epsilon);
  try {
    cv::omnidir::calibrate(object_points, image_points, cv::Size(width_px, height_px), k, xi_mat, d,
                           rvecs, tvecs, mei_flags(options), criteria, used);
  } catch (const cv::Exception&) {
    return std::nullopt;  // no view gave an initialisation
  }
  if (used.empty() || xi_mat.empty()) return std::nullopt;
  BoardFit<MeiModel> fit;
  fit.model = mei_from_opencv(k, xi_mat.at<double>(0), d);
  if (fit.model.find_problem()) return std::nullopt;
  fit.cam_from_board.assign(views.size(), std::nullopt);
  for (int i = 0; i < static_cast<int>(used.total()); ++i) {
    fit.cam_from_board[used.at<int>(i)] = ours_from_opencv_pose(rvecs[i], tvecs[i]);
  }
  for (size_t v = 0; v < views.size(); ++v) {
    if (!fit.cam_from_board[v]) fit.cam_from_board[v] = fit_board_pose(fit.model, views[v], board);
  }
  score_fit(views, board, &fit);
  return fit;
}

namespace {

// hyperboloid_from_mei on any scalar type: HyperboloidModel::params() from Mei's equivalent
// parameters `mei` = (xi, gamma, cx, cy, k1, k2) (k1, k2 on Mei's normalised plane), b fixed.
template <typename T>
void hyperboloid_params_from_mei(const T* mei, const T& b_m, T* params) {
  using std::sqrt;
  const T s = sqrt(T(1.0) - mei[0] * mei[0]);
  params[HyperboloidModel::kA] = b_m * sqrt(T(2.0) * s / (T(1.0) - s));
  params[HyperboloidModel::kB] = b_m;
  params[HyperboloidModel::kFocal] = mei[1] / s;
  params[HyperboloidModel::kCx] = mei[2];
  params[HyperboloidModel::kCy] = mei[3];
  params[HyperboloidModel::kK1] = mei[4] / (s * s);
  params[HyperboloidModel::kK2] = mei[5] / (s * s * s * s);
}

// Reprojection residual of one corner under the papers' hyperboloid, through the model's own
// projection (HyperboloidModel::project_with), with the intrinsics in Mei's equivalent
// parameters (xi, gamma, cx, cy, k1 (1 - xi^2), k2 (1 - xi^2)^2) (hyperboloid_from_mei), and the
// board pose. The fit runs in these rather than in (a, f, ...): with b fixed, a and f are coupled
// so tightly (gamma = f a^2 / (a^2 + 2 b^2)) that Levenberg-Marquardt crawls along their valley,
// while xi and gamma are nearly independent (hyperboloid_model.h, mei_xi and mei_gamma_px).
struct HyperboloidResidual {
  template <typename T>
  bool operator()(const T* mei_intrinsics, const T* pose, T* residual) const {
    T params[HyperboloidModel::kNumParams];
    hyperboloid_params_from_mei(mei_intrinsics, T(b_m), params);
    const auto pixel = HyperboloidModel::project_with(params, cam_from_board_point(pose, corner));
    if (!pixel) return false;  // the ray misses the mirror, or lies past the distortion's fold
    residual[0] = pixel->x() - T(observed.x());
    residual[1] = pixel->y() - T(observed.y());
    return true;
  }
  double b_m;
  Eigen::Vector3d corner;
  Eigen::Vector2d observed;
};

}  // namespace

std::optional<HyperboloidModel> hyperboloid_from_mei(const MeiModel& mei, double b_m) {
  if (!(mei.xi > 0.0 && mei.xi < 1.0)) return std::nullopt;
  const double equivalent[6] = {mei.xi, std::sqrt(mei.fx * mei.fy), mei.cx, mei.cy, mei.k1, mei.k2};
  std::array<double, HyperboloidModel::kNumParams> params;
  hyperboloid_params_from_mei(equivalent, b_m, params.data());
  return HyperboloidModel::from_params(params.data());
}

std::optional<BoardFit<HyperboloidModel>> fit_hyperboloid(const std::vector<BoardView>& views,
                                                          const BoardSpec& board,
                                                          const BoardFit<MeiModel>& start,
                                                          const HyperboloidFitOptions& options) {
  options.check();
  // Mei fits of real mirrors often land at xi > 1, trading xi against k1; no hyperboloid has that
  // xi, so start from the nearest one that exists and let the intrinsics-only stage below pull
  // the focal length and distortion to it. Mei's tangential terms and fx != fy have no
  // hyperboloid counterpart (gamma = sqrt(fx fy)).
  std::array<double, 6> intrinsics = {std::clamp(start.model.xi, 0.05, options.max_xi),
                                      std::sqrt(start.model.fx * start.model.fy),
                                      start.model.cx,
                                      start.model.cy,
                                      start.model.k1,
                                      start.model.k2};
  std::vector<std::array<double, 6>> poses(views.size());
  const std::vector<Eigen::Vector3d> corners = board.corners_in_board();
  quiet_ceres_logging();
  ceres::Problem problem;
  for (size_t v = 0; v < views.size(); ++v) {
    if (!start.cam_from_board[v] || !std::isfinite(start.rms_px[v])) continue;
    poses[v] = pose_parameters(*start.cam_from_board[v]);
    for (size_t k = 0; k < corners.size(); ++k) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<HyperboloidResidual, 2, 6, 6>(
              new HyperboloidResidual{options.b_m, corners[k], views[v].corners_px[k]}),
          nullptr, intrinsics.data(), poses[v].data());
    }
  }
  if (problem.NumResidualBlocks() == 0) return std::nullopt;
  // 0 < xi < 1: a hyperboloid (xi = 1 is the paraboloid, 0 a plane mirror); see max_xi.
  problem.SetParameterLowerBound(intrinsics.data(), 0, 1e-3);
  problem.SetParameterUpperBound(intrinsics.data(), 0, options.max_xi);
  problem.SetParameterLowerBound(intrinsics.data(), 1, 1.0);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  // Two stages: the intrinsics with the poses held (robust when the start is off, e.g. a clamped
  // xi), then everything.
  const auto set_poses_constant = [&](bool constant) {
    for (auto& pose : poses) {
      if (!problem.HasParameterBlock(pose.data())) continue;
      constant ? problem.SetParameterBlockConstant(pose.data())
               : problem.SetParameterBlockVariable(pose.data());
    }
  };
  ceres::Solver::Summary summary;
  set_poses_constant(true);
  ceres::Solve(solver_options, &problem, &summary);
  set_poses_constant(false);
  ceres::Solve(solver_options, &problem, &summary);
  if (!summary.IsSolutionUsable()) return std::nullopt;

  MeiModel equivalent;
  equivalent.xi = intrinsics[0];
  equivalent.fx = equivalent.fy = intrinsics[1];
  equivalent.cx = intrinsics[2];
  equivalent.cy = intrinsics[3];
  equivalent.k1 = intrinsics[4];
  equivalent.k2 = intrinsics[5];
  const std::optional<HyperboloidModel> model = hyperboloid_from_mei(equivalent, options.b_m);
  if (!model) return std::nullopt;
  BoardFit<HyperboloidModel> fit;
  fit.model = *model;
  fit.cam_from_board.assign(views.size(), std::nullopt);
  for (size_t v = 0; v < views.size(); ++v) {
    if (problem.HasParameterBlock(poses[v].data()))
      fit.cam_from_board[v] = pose_from_parameters(poses[v]);
  }
  score_fit(views, board, &fit);
  return fit;
}

}  // namespace omninav

#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/board_detection.h"
#include "camera/hyperboloid_model.h"
#include "camera/mei_model.h"
#include "geometry/rigid3.h"

namespace omninav {

// One image's detected board: its corners in BoardSpec::corners_in_board() order.
struct BoardView {
  std::string image_name;
  std::vector<Eigen::Vector2d> corners_px;
};

// A model fitted to board views. `cam_from_board[k]` is the pose of view k in our camera frame
// (camera/camera.h), empty for a view the fit could not use (`rms_px[k]` is then NaN).
template <typename Model>
struct BoardFit {
  Model model;
  std::vector<std::optional<Rigid3d>> cam_from_board;
  std::vector<double> rms_px;   // per view
  double rms_px_overall = 0.0;  // over all corners of the views used
  int views_used = 0;
};

struct MeiFitOptions {
  // Skew is zero on any modern sensor; fitting it would only absorb noise.
  bool fix_skew = true;
  // The tangential terms (p1, p2) model a lens tilted against the mirror's axis; leave them free
  // unless the views are too few to tell them from the centre.
  bool fix_tangential = false;
  int max_iterations = 300;
  double epsilon = 1e-9;  // relative change of the parameters that ends the iterations

  void check() const;
};

// Mei's unified model by cv::omnidir::calibrate. OpenCV initialises from views whose board is
// well seen and drops the others (their pose is then fitted here with the model held fixed).
// nullopt when OpenCV finds no initialisation or its result is not a valid model.
std::optional<BoardFit<MeiModel>> fit_mei(const std::vector<BoardView>& views,
                                          const BoardSpec& board, int width_px, int height_px,
                                          const MeiFitOptions& options);

struct HyperboloidFitOptions {
  // Images fix only the mirror's shape (a / b, equivalently Mei's xi), not its size: scaling a and
  // b together moves no pixel. b is held at this value and a is fitted.
  double b_m = 0.020;
  // The largest Mei xi the fit may reach. xi trades against k1 and k2 with hardly a change of the
  // reprojection error, and Mei fits of these mirrors land at xi > 1, so the fit drifts toward the
  // paraboloid (xi = 1), where f = gamma / sqrt(1 - xi^2) and the distortion coefficients grow
  // without bound (VMR: f ~ 2e5 px, k2 ~ 5e8 at xi = 1 - 1e-6, for the same rays). At 0.99:
  // a / b >= 0.57, f <= 7 gamma.
  double max_xi = 0.99;
  int max_iterations = 200;

  void check() const;
};

// The papers' hyperboloid equivalent of a Mei model (hyperboloid_model.h, mei_xi / mei_gamma_px
// inverted): a^2 / b^2 = 2 s / (1 - s) with s = sqrt(1 - xi^2), f = gamma / s, and the radial
// distortion rescaled from Mei's normalised plane to the hyperboloid's rho = |uv| / f
// (k1 / s^2, k2 / s^4). Mei's tangential terms and fx != fy have no hyperboloid counterpart and
// are dropped (gamma = sqrt(fx fy)). nullopt unless 0 < xi < 1 (a hyperboloid's range).
std::optional<HyperboloidModel> hyperboloid_from_mei(const MeiModel& mei, double b_m);

// The papers' hyperboloid (f, principal point, k1, k2, a with b fixed) and the board poses by
// Levenberg-Marquardt on the reprojection error (Ceres), in Mei's equivalent parameters (xi,
// gamma: better conditioned than a and f), started from `start`'s model (xi clamped into
// (0.05, max_xi]) and poses: first the intrinsics alone, then everything. Views `start` has no
// pose for are left out. nullopt when the solver fails.
std::optional<BoardFit<HyperboloidModel>> fit_hyperboloid(const std::vector<BoardView>& views,
                                                          const BoardSpec& board,
                                                          const BoardFit<MeiModel>& start,
                                                          const HyperboloidFitOptions& options);

// The board's pose in a view under a known model: the rays of its corners give a planar pose
// (linear, from the null vector of the 2N x 9 system ray x (H (X, Y, 1)) = 0), refined on the
// reprojection error. nullopt when the rays do not determine one.
template <typename Model>
std::optional<Rigid3d> fit_board_pose(const Model& model, const BoardView& view,
                                      const BoardSpec& board);

// The model's projections of the board's corners at a pose (NaN where a corner does not
// project), and their RMS distance to the view's detected corners (NaN when any does not).
template <typename Model>
std::vector<Eigen::Vector2d> reproject_corners(const Model& model, const Rigid3d& cam_from_board,
                                               const BoardSpec& board);
template <typename Model>
double reprojection_rms_px(const Model& model, const Rigid3d& cam_from_board,
                           const BoardSpec& board, const BoardView& view);

}  // namespace omninav

#include "navigation/pose_graph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "common/error.h"

namespace omninav {

void declare_options(OptionTable& t, PoseGraphOptions& o) {
  t.add("enabled", &o.enabled, "close loops: optimise the stops' pose graph on verified closures");
  t.add("chain_sigma_m", &o.chain_sigma_m, "the chain's increment, 1 sigma: base, metres",
        Bounds::above_to(0.0, 1000.0));
  t.add("chain_sigma_per_m", &o.chain_sigma_per_m, "... plus this per metre of a trusted leg",
        Bounds::in(0.0, 1000.0));
  t.add("untrusted_sigma_per_m", &o.untrusted_sigma_per_m, "... or of an odometry leg",
        Bounds::in(0.0, 1000.0));
  t.add("chain_sigma_deg", &o.chain_sigma_deg, "its heading: base, degrees",
        Bounds::above_to(0.0, 1000.0));
  t.add("chain_sigma_per_turn", &o.chain_sigma_per_turn, "... plus this share of its turn",
        Bounds::in(0.0, 1000.0));
  t.add("closure_sigma_factor", &o.closure_sigma_factor,
        "a closure's 1 sigma: the verification's times this", Bounds::above_to(0.0, 1000.0));
  t.add("closure_min_sigma_m", &o.closure_min_sigma_m, "... at least this, metres",
        Bounds::above_to(0.0, 1000.0));
  t.add("closure_min_sigma_deg", &o.closure_min_sigma_deg, "... and this, degrees",
        Bounds::above_to(0.0, 1000.0));
  t.add("closure_robust_sigmas", &o.closure_robust_sigmas,
        "a closure's residual beyond this many sigmas weighs less", Bounds::above_to(0.0, 1000.0));
  t.add("min_correction_m", &o.min_correction_m,
        "a closure disagreeing with the chain by less than this ...", Bounds::in(0.0, 1000.0));
  t.add("min_correction_deg", &o.min_correction_deg, "... and this moves nothing",
        Bounds::in(0.0, 1000.0));
  t.add("regrid_min_m", &o.regrid_min_m,
        "the grid is re-derived when a node's looks moved more than this", Bounds::in(0.0, 1000.0));
  t.add("regrid_reach_m", &o.regrid_reach_m, "... its shift plus its turn times this",
        Bounds::in(0.0, 1000.0));
}

void PoseGraphOptions::check() const {
  check_declared(*this, "pose graph options");
}

namespace {

// The residual of one edge: the pose of b in a's frame against the measurement, over its sigmas.
struct EdgeResidual {
  explicit EdgeResidual(const PoseGraphEdge& e)
      : dx(e.from_to.position_m.x()),
        dy(e.from_to.position_m.y()),
        dtheta(e.from_to.heading_rad),
        inv_sigma_m(1.0 / e.sigma_m),
        inv_sigma_rad(1.0 / e.sigma_rad) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::cos;
    using std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T px = b[0] - a[0], py = b[1] - a[1];
    r[0] = (c * px + s * py - T(dx)) * T(inv_sigma_m);
    r[1] = (-s * px + c * py - T(dy)) * T(inv_sigma_m);
    using std::atan2;
    const T d = b[2] - a[2] - T(dtheta);
    r[2] = atan2(sin(d), cos(d)) * T(inv_sigma_rad);  // wrapped to (-pi, pi]
    return true;
  }

  double dx, dy, dtheta, inv_sigma_m, inv_sigma_rad;
};

}  // namespace

double largest_look_shift(const std::vector<Pose2>& before, const std::vector<Pose2>& after,
                          double reach_m) {
  double largest = 0.0;
  for (size_t i = 0; i < before.size() && i < after.size(); ++i) {
    const double turn = std::abs(wrap_angle(after[i].heading_rad - before[i].heading_rad));
    largest =
        std::max(largest, (after[i].position_m - before[i].position_m).norm() + reach_m * turn);
  }
  return largest;
}

std::vector<Pose2> optimize_pose_graph(const std::vector<Pose2>& initial,
                                       const std::vector<PoseGraphEdge>& edges,
                                       const PoseGraphOptions& options) {
  const int n = static_cast<int>(initial.size());
  std::vector<std::array<double, 3>> x(n);
  for (int i = 0; i < n; ++i)
    x[i] = {initial[i].position_m.x(), initial[i].position_m.y(), initial[i].heading_rad};
  if (n < 2 || edges.empty()) return initial;
  ceres::Problem problem;
  for (const PoseGraphEdge& e : edges) {
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || e.from == e.to)
      throw InputError("pose graph: an edge names node " + std::to_string(e.from) + " or " +
                       std::to_string(e.to) + " of " + std::to_string(n));
    ceres::LossFunction* loss =
        e.closure ? new ceres::CauchyLoss(options.closure_robust_sigmas) : nullptr;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<EdgeResidual, 3, 3, 3>(new EdgeResidual(e)), loss,
        x[e.from].data(), x[e.to].data());
  }
  problem.SetParameterBlockConstant(x[0].data());
  ceres::Solver::Options solver;
  solver.linear_solver_type =
      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
              ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
          ? ceres::SPARSE_NORMAL_CHOLESKY
          : ceres::DENSE_QR;
  solver.max_num_iterations = 50;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  std::vector<Pose2> out(initial);
  if (!summary.IsSolutionUsable()) return out;
  for (int i = 0; i < n; ++i) {
    out[i].position_m = {x[i][0], x[i][1]};
    out[i].heading_rad = wrap_angle(x[i][2]);
  }
  return out;
}

}  // namespace omninav

#pragma once

#include <vector>

#include "common/options.h"
#include "geometry/rigid3.h"

namespace omninav {

// The stops' pose graph (extension to the papers, closing loops; docs/design/map.md, "Closing
// loops"): a node per stop that described its place, the chain's increments between consecutive
// nodes (the legs' motions and the in-place turns, as the navigator chained them) and the
// verified loop closures (places/place_verification.h) between a node and an earlier one, each a
// planar relative pose with its 1-sigma uncertainty. Optimised by least squares (Ceres) with the
// first node held where it is (the map frame's origin), the closures under a robust loss.
struct PoseGraphOptions {
  bool enabled = true;
  // The chain's uncertainty per increment: a base plus a share of its length (trusted legs, and
  // odometry's for the others) and of its turn.
  double chain_sigma_m = 0.01;
  double chain_sigma_per_m = 0.02;
  double untrusted_sigma_per_m = 0.05;
  double chain_sigma_deg = 0.2;
  double chain_sigma_per_turn = 0.02;
  // A closure's uncertainty: the verification's 1 sigma times this, at least these.
  double closure_sigma_factor = 3.0;
  double closure_min_sigma_m = 0.02;
  double closure_min_sigma_deg = 0.2;
  // A closure's residual beyond this many sigmas weighs less (Cauchy loss).
  double closure_robust_sigmas = 3.0;
  // A closure that agrees with the chain to within these moves nothing: the graph is optimised
  // only when one disagrees more.
  double min_correction_m = 0.03;
  double min_correction_deg = 0.3;
  // The navigator re-derives its grid after an optimisation that moved a node's looks by more
  // than this: the node's shift plus its turn times regrid_reach_m (how far its looks reach).
  double regrid_min_m = 0.05;
  double regrid_reach_m = 3.0;

  void check() const;  // throws InputError naming the option
};
void declare_options(OptionTable& t, PoseGraphOptions& o);

struct PoseGraphEdge {
  int from = 0, to = 0;  // node indices
  Pose2 from_to;         // the pose of `to` in `from`'s frame
  double sigma_m = 0.0, sigma_rad = 0.0;
  bool closure = false;
};

// The nodes' poses minimising the edges' residuals from `initial`, node 0 fixed. Edges naming no
// node are an InputError; nodes no edge reaches keep their initial pose.
std::vector<Pose2> optimize_pose_graph(const std::vector<Pose2>& initial,
                                       const std::vector<PoseGraphEdge>& edges,
                                       const PoseGraphOptions& options);

// The most any node's looks moved between two sets of the nodes' poses: its shift plus its turn
// times `reach_m`.
double largest_look_shift(const std::vector<Pose2>& before, const std::vector<Pose2>& after,
                          double reach_m);

}  // namespace omninav

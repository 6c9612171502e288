#include "navigation/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"

namespace omninav {
namespace {

Pose2 pose(double x, double y, double heading_rad) {
  Pose2 p;
  p.position_m = {x, y};
  p.heading_rad = heading_rad;
  return p;
}

// A square loop of 4 x 10 legs of 1 m, the chain's every turn 0.5 deg off: the chained poses
// drift; one closure between the last node and the first (measured exactly) pulls the loop shut,
// and the nodes come back near the truth all round, not only at the end.
TEST(PoseGraph, AClosureShutsADriftedLoop) {
  std::vector<Pose2> truth, chain;
  std::vector<PoseGraphEdge> edges;
  Pose2 t, c;
  truth.push_back(t);
  chain.push_back(c);
  const double bias = 0.5 * M_PI / 180.0;
  for (int i = 1; i <= 40; ++i) {
    const double turn = (i % 10 == 0) ? M_PI / 2.0 : 0.0;
    const Pose2 step = pose(1.0, 0.0, turn);
    const Pose2 measured = pose(1.0, 0.0, turn + bias);
    t = t * step;
    c = c * measured;
    truth.push_back(t);
    chain.push_back(c);
    edges.push_back({i - 1, i, measured, 0.02, 0.01, false});
  }
  const double drift = (chain.back().position_m - truth.back().position_m).norm();
  ASSERT_GT(drift, 0.5);
  PoseGraphOptions o;
  o.check();
  edges.push_back({0, 40, truth.front().inverse() * truth.back(), 0.01, 0.002, true});
  const std::vector<Pose2> out = optimize_pose_graph(chain, edges, o);
  ASSERT_EQ(out.size(), chain.size());
  EXPECT_LT((out.back().position_m - truth.back().position_m).norm(), 0.05);
  double worst = 0.0;
  for (size_t i = 0; i < out.size(); ++i)
    worst = std::max(worst, (out[i].position_m - truth[i].position_m).norm());
  EXPECT_LT(worst, 0.35 * drift);
  EXPECT_EQ(out.front().position_m, chain.front().position_m);  // the origin holds
}

// One closure far off the rest (a wrong one that got through) under the robust loss moves the
// loop less than it would as a plain least-squares term.
TEST(PoseGraph, AWrongClosureWeighsLessThanItsSquare) {
  std::vector<Pose2> chain;
  std::vector<PoseGraphEdge> edges;
  Pose2 c;
  chain.push_back(c);
  for (int i = 1; i <= 20; ++i) {
    c = c * pose(1.0, 0.0, 0.0);
    chain.push_back(c);
    edges.push_back({i - 1, i, pose(1.0, 0.0, 0.0), 0.02, 0.005, false});
  }
  PoseGraphEdge wrong{0, 20, pose(17.0, 2.0, 0.1), 0.02, 0.003, true};
  edges.push_back(wrong);
  PoseGraphOptions o;
  const std::vector<Pose2> robust = optimize_pose_graph(chain, edges, o);
  edges.back().closure = false;  // the same term without the loss
  const std::vector<Pose2> plain = optimize_pose_graph(chain, edges, o);
  const double moved_robust = (robust.back().position_m - chain.back().position_m).norm();
  const double moved_plain = (plain.back().position_m - chain.back().position_m).norm();
  EXPECT_LT(moved_robust, 0.5 * moved_plain);
}

// How far a node's looks moved: its shift, plus its turn times the looks' reach.
TEST(PoseGraph, TheLargestLookShiftCountsTheTurnAtItsReach) {
  const std::vector<Pose2> before = {pose(0, 0, 0), pose(1, 0, 0)};
  const std::vector<Pose2> shifted = {pose(0, 0, 0), pose(1.02, 0, 0)};
  EXPECT_NEAR(largest_look_shift(before, shifted, 3.0), 0.02, 1e-12);
  const std::vector<Pose2> turned = {pose(0, 0, 0), pose(1, 0, 0.01)};
  EXPECT_NEAR(largest_look_shift(before, turned, 3.0), 0.03, 1e-12);
  EXPECT_NEAR(largest_look_shift(before, turned, 0.0), 0.0, 1e-12);
}

TEST(PoseGraph, AnEdgeNamingNoNodeIsRefused) {
  const std::vector<Pose2> nodes(3);
  const std::vector<PoseGraphEdge> edges = {{0, 5, Pose2{}, 0.1, 0.1, false}};
  EXPECT_THROW(optimize_pose_graph(nodes, edges, PoseGraphOptions{}), InputError);
  PoseGraphOptions o;
  o.chain_sigma_m = 0.0;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav

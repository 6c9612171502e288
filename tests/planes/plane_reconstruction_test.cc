#include "planes/plane_reconstruction.h"

#include <gtest/gtest.h>

#include <array>
#include <iostream>

#include "edges/edge_points.h"
#include "motion/leg_motion.h"
#include "pipeline/process_leg.h"
#include "support/evaluation.h"

namespace omninav {
namespace {

struct Measured {
  testing::RenderedLeg leg;
  std::vector<Eigen::Vector3d> points;
  std::vector<Rigid3d> cameras;
};

Measured measure(const testing::LegSpec& spec) {
  Measured m;
  m.leg = testing::render_leg(spec);
  const LegMotion motion =
      estimate_leg_motion(m.leg.images, m.leg.calib.camera, m.leg.distance_m, MotionOptions{});
  EXPECT_EQ(motion.status, MotionStatus::kOk);
  std::vector<std::optional<Rigid3d>> poses;
  for (const FrameMotion& f : motion.frames) {
    poses.push_back(f.cam0_from_camk);
    if (f.cam0_from_camk) m.cameras.push_back(*f.cam0_from_camk);
  }
  const EdgeResult edges = measure_edges(m.leg.images, m.leg.calib.camera, poses, EdgeOptions{});
  // The pipeline's own choice of plane input (certain edge points and unmeasured floor edges).
  m.points = plane_input_points(edges, m.leg.calib, PipelineOptions{});
  return m;
}

void check_leg(const testing::LegSpec& spec) {
  const Measured m = measure(spec);
  PlaneOptions options;
  options.test_every_candidate = true;  // statistics of every stage
  const PlaneResult planes = reconstruct_planes(m.points, m.cameras, options);
  std::vector<Triangle> visible;
  for (size_t i = 0; i < planes.candidates.size(); ++i) {
    if (planes.visible_ok[i]) visible.push_back(planes.candidates[i]);
  }
  const double p_all = testing::surface_precision(
      m.leg, testing::sample_triangles(m.points, planes.candidates, 0.05), 0.05);
  const double p_vis =
      testing::surface_precision(m.leg, testing::sample_triangles(m.points, visible, 0.05), 0.05);
  const double p_kept = testing::surface_precision(m.leg, planes.samples, 0.05);
  std::vector<Eigen::Vector3d> mapped = planes.samples;
  const double recall = testing::wall_recall(m.leg, mapped, 2.0, 0.1);
  std::cout << spec.world << " y=" << spec.start.position_m.y() << ": points " << m.points.size()
            << ", candidates " << planes.candidates.size() << " (precision " << p_all
            << "), visible " << visible.size() << " (" << p_vis << "), kept " << planes.kept.size()
            << " (" << p_kept << "), recall " << recall << ", " << planes.ms << " ms\n";
  EXPECT_GE(p_vis, p_all);  // the visibility constraint removes false planes, not true ones
  EXPECT_GE(p_kept, 0.95);
  EXPECT_GE(recall, 0.8);
}

// A point at a view's centre has no direction: the triangulation from that view leaves it out
// (Subdiv2D threw for its NaN direction inside the parallel region, which terminated the process:
// a 500 m leg, issue 35). The other points still make their triangles.
TEST(Planes, APointAtAViewsCentreIsLeftOut) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) points.emplace_back(2.0, -0.5 + 0.2 * i, -0.5 + 0.2 * j);
  }
  const std::vector<Rigid3d> cameras = {Rigid3d{}, {Eigen::Matrix3d::Identity(), {0.5, 0, 0}}};
  const PlaneResult without = reconstruct_planes(points, cameras, PlaneOptions{});
  points.push_back(cameras[1].translation);  // exactly at the second view's centre
  PlaneResult with;
  EXPECT_NO_THROW(with = reconstruct_planes(points, cameras, PlaneOptions{}));
  EXPECT_GT(without.candidates.size(), 0u);
  EXPECT_GT(with.candidates.size(), 0u);
}

TEST(Planes, CorridorLegs) {
  check_leg(testing::corridor_leg(0.0, 2.0, 90.0, 0.5));
  check_leg(testing::corridor_leg(0.25, 8.0, 80.0, -0.8));
  check_leg(testing::corridor_leg(-0.3, 5.0, 70.0, 0.5));
  check_leg(testing::corridor_leg(0.3, 12.0, 115.0, 0.5));
}

TEST(Planes, CornerLegs) {
  // The first leg, an oblique leg toward the turn, and a leg in the second branch. (A leg that
  // ends at the junction facing the end wall is not here: that wall lies at the direction of
  // travel, where no parallax measures it; docs/experiments/2026-12-14-planes-and-decision.md gives
  // its figures.)
  for (const auto& [x, y, heading, drift] :
       {std::array{0.0, 1.5, 90.0, 0.3}, {-0.2, 2.0, 60.0, 0.3}, {1.5, 6.0, 0.0, -0.4}}) {
    testing::LegSpec spec = testing::corridor_leg(x, y, heading, drift);
    spec.world = "corner";
    check_leg(spec);
  }
}

}  // namespace
}  // namespace omninav

// EdgeStream: the edges followed during the leg along the running motion's curves, settled
// against the final motion after it (edges/edge_points.h).
#include <gtest/gtest.h>

#include <stdexcept>

#include "edges/edge_points.h"
#include "motion/leg_motion.h"
#include "sim/ground_truth.h"
#include "support/rendered_leg.h"

namespace omninav {
namespace {

struct StreamedLeg {
  testing::RenderedLeg leg;
  std::vector<std::optional<Rigid3d>> final_poses;    // the final motion
  std::vector<std::optional<Rigid3d>> running_poses;  // the running motion, frame by frame
};

const StreamedLeg& corridor() {
  static const StreamedLeg s = [] {
    StreamedLeg leg{testing::render_leg(testing::corridor_leg(0.25, 8.0, 85.0, -0.8)), {}, {}};
    LegMotionStream motion(leg.leg.calib.camera, MotionOptions{});
    for (size_t k = 0; k < leg.leg.images.size(); ++k) {
      motion.add(leg.leg.images[k], leg.leg.odometry_m[k]);
      leg.running_poses.push_back(k == 0 ? std::optional<Rigid3d>(Rigid3d{})
                                         : motion.running_pose());
    }
    const LegMotion final_motion = motion.finish(leg.leg.odometry_m);
    EXPECT_EQ(final_motion.status, MotionStatus::kOk);
    for (const FrameMotion& f : final_motion.frames) leg.final_poses.push_back(f.cam0_from_camk);
    return leg;
  }();
  return s;
}

EdgeResult stream_edges(const StreamedLeg& s, const std::vector<std::optional<Rigid3d>>& running) {
  EdgeStream stream(s.leg.calib.camera, EdgeOptions{});
  for (size_t k = 0; k < s.leg.images.size(); ++k) stream.add(s.leg.images[k], running[k]);
  return stream.finish(s.final_poses);
}

// Median distance (m) of the points within 3 m of the camera to the true surfaces, and the
// fraction farther than 10 cm.
std::pair<double, double> accuracy(const EdgeResult& edges, const testing::RenderedLeg& leg) {
  const Rigid3d world_from_cam0 =
      leg.poses[0].world_from_robot() * leg.calib.mount.robot_from_cam();
  std::vector<double> d;
  for (const EdgePoint& p : edges.points) {
    if (p.position.norm() <= 3.0)
      d.push_back(sim::distance_to_surfaces(leg.world, world_from_cam0 * p.position));
  }
  EXPECT_GT(d.size(), 300u);
  if (d.empty()) return {1e9, 1.0};
  std::sort(d.begin(), d.end());
  const double far = std::count_if(d.begin(), d.end(), [](double x) { return x > 0.1; });
  return {d[d.size() / 2], far / d.size()};
}

void expect_same_points(const EdgeResult& a, const EdgeResult& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].pixel, b.points[i].pixel);
    EXPECT_EQ(a.points[i].position, b.points[i].position);
  }
  EXPECT_EQ(a.unmeasured_rays.size(), b.unmeasured_rays.size());
}

TEST(EdgeStream, TheRunningMotionFollowsAlmostEveryEdgeDuringTheLeg) {
  const StreamedLeg& s = corridor();
  const EdgeResult batch =
      measure_edges(s.leg.images, s.leg.calib.camera, s.final_poses, EdgeOptions{});
  const EdgeResult streamed = stream_edges(s, s.running_poses);
  std::cout << "points: streamed " << streamed.points.size() << " (refollowed "
            << streamed.refollowed << " of " << streamed.detected << "), after the fact "
            << batch.points.size() << "; ms after the leg " << streamed.ms << " (during "
            << streamed.during_leg_ms << "), after the fact " << batch.ms << "\n";
  EXPECT_LT(streamed.refollowed, streamed.detected / 10);
  EXPECT_NEAR(static_cast<double>(streamed.points.size()), batch.points.size(),
              0.05 * batch.points.size());
  const auto [median_m, beyond_10cm] = accuracy(streamed, s.leg);
  EXPECT_LT(median_m, 0.02);
  EXPECT_LE(beyond_10cm, 0.05);
}

// A running motion a degree off in heading: its curves are pixels away from the final ones, so
// the stream's matches are not trusted: every edge is followed again along the final curves,
// and the points are the after-the-fact ones.
TEST(EdgeStream, AWrongRunningMotionIsNotTrusted) {
  const StreamedLeg& s = corridor();
  std::vector<std::optional<Rigid3d>> wrong = s.running_poses;
  for (size_t k = 1; k < wrong.size(); ++k) {
    if (wrong[k]) wrong[k]->rotation = rotation_z(1.0 * M_PI / 180.0) * wrong[k]->rotation;
  }
  const EdgeResult batch =
      measure_edges(s.leg.images, s.leg.calib.camera, s.final_poses, EdgeOptions{});
  const EdgeResult streamed = stream_edges(s, wrong);
  EXPECT_GT(streamed.refollowed, streamed.detected / 2);
  expect_same_points(streamed, batch);
}

// Frames the stream could not follow (no running pose: too few tracks shared with frame 0) are
// followed after the leg along the final curves, from where the stream stopped: with the final
// motion as the running one up to there, exactly the after-the-fact points.
TEST(EdgeStream, FramesWithoutARunningPoseAreFollowedAfterTheLeg) {
  const StreamedLeg& s = corridor();
  std::vector<std::optional<Rigid3d>> prefix = s.final_poses;
  for (size_t k = 5; k < prefix.size(); ++k) prefix[k].reset();
  const EdgeResult batch =
      measure_edges(s.leg.images, s.leg.calib.camera, s.final_poses, EdgeOptions{});
  const EdgeResult streamed = stream_edges(s, prefix);
  EXPECT_GT(streamed.during_leg_ms, 0.0);
  EXPECT_EQ(streamed.refollowed, batch.refollowed);  // the pixels rule 0's screening left out
  expect_same_points(streamed, batch);

  const std::vector<std::optional<Rigid3d>> none(s.final_poses.size());
  const EdgeResult after = stream_edges(s, none);
  EXPECT_GT(after.refollowed, after.detected / 2);
  expect_same_points(after, batch);
}

TEST(EdgeStream, FinishWantsOnePosePerImageOnce) {
  const StreamedLeg& s = corridor();
  EdgeStream stream(s.leg.calib.camera, EdgeOptions{});
  stream.add(s.leg.images[0], Rigid3d{});
  stream.add(s.leg.images[1], s.running_poses[1]);
  EXPECT_THROW(stream.finish(s.final_poses), std::invalid_argument);
  stream.finish({Rigid3d{}, s.final_poses[1]});
  EXPECT_THROW(stream.finish({Rigid3d{}, s.final_poses[1]}), std::invalid_argument);
}

}  // namespace
}  // namespace omninav

#include "places/place_verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/error.h"
#include "edges/edge_points.h"
#include "motion/leg_motion.h"
#include "places/place_descriptor.h"
#include "support/rendered_leg.h"

namespace omninav {
namespace {

constexpr double kDeg = M_PI / 180.0;

Pose2 pose(double x, double y, double heading_deg) {
  Pose2 p;
  p.position_m = {x, y};
  p.heading_rad = heading_deg * kDeg;
  return p;
}

// A leg up the ring's west corridor, its motion estimated as the navigator's would be: the
// landmarks of its last image, and that image, are the earlier place.
class PlaceVerificationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::LegSpec spec = testing::corridor_leg(-7.0, -3.75, 90.0, 0.0);
    spec.world = "ring";
    leg_ = new testing::RenderedLeg(testing::render_leg(spec));
    MotionOptions mo;
    mo.forward_direction = leg_->calib.mount.forward_in_cam();
    mo.up_direction = leg_->calib.mount.up_in_cam();
    mo.check();
    const LegMotion motion =
        estimate_leg_motion(leg_->images, leg_->calib.camera, leg_->odometry_m, mo);
    EdgeOptions eo;
    eo.check();
    std::vector<std::optional<Rigid3d>> poses;
    for (const FrameMotion& f : motion.frames) poses.push_back(f.cam0_from_camk);
    const EdgeResult edges = measure_edges(leg_->images, leg_->calib.camera, poses, eo);
    ASSERT_EQ(motion.status, MotionStatus::kOk);
    int last_seen = 0;
    for (const Track& t : motion.tracking.tracks) last_seen += t.seen_in(leg_->images.size() - 1);
    std::cout << "tracks " << motion.tracking.tracks.size() << ", in the last frame " << last_seen
              << ", points " << motion.points.size() << ", chosen " << motion.chosen_feature_count
              << "\n";
    PlaceVerifyOptions vo;
    landmarks_ =
        new PlaceLandmarks(place_landmarks(motion, edges, leg_->calib.mount, vo.edge_max_range_m,
                                           vo.edge_max_relative_depth_sigma, vo.max_edge_points));
    std::cout << "landmarks: " << landmarks_->robot_xyz.size() << " corners, "
              << landmarks_->edge_xyz.size() << " edge points\n";
    renderer_ = new sim::Renderer(leg_->world, leg_->calib);
  }
  static void TearDownTestSuite() {
    delete leg_;
    delete landmarks_;
    delete renderer_;
  }

  // The verification of an image taken at `at`, the yaw guessed by the place match, the position
  // by a chain `drift` off.
  PlaceVerification verify_at(const Pose2& at, Eigen::Vector2d drift = {0.3, -0.2},
                              uint64_t seed = 3) const {
    const cv::Mat current = renderer_->render(at, seed);
    const PanoramaSampler sampler(leg_->calib, PlaceOptions{});
    const PlaceMatch m = match_places(describe_place(leg_->images.back(), sampler),
                                      describe_place(current, sampler));
    PlaceVerifyOptions o;
    o.check();
    Pose2 guess = truth(at);
    guess.position_m += drift;
    return verify_place(leg_->images.back(), *landmarks_, current, guess, m.yaw_rad, leg_->calib,
                        o);
  }
  // The truth: the pose `at` in the earlier place's robot frame.
  static Pose2 truth(const Pose2& at) { return leg_->poses.back().inverse() * at; }

  static testing::RenderedLeg* leg_;
  static PlaceLandmarks* landmarks_;
  static sim::Renderer* renderer_;
};
testing::RenderedLeg* PlaceVerificationTest::leg_ = nullptr;
PlaceLandmarks* PlaceVerificationTest::landmarks_ = nullptr;
sim::Renderer* PlaceVerificationTest::renderer_ = nullptr;

void print(const char* what, const PlaceVerification& v, const Pose2& truth) {
  std::cout << what << ": " << to_string(v.status) << ", edges " << v.edge_inliers << " of "
            << v.edge_visible << " of " << v.edge_points << ", corners " << v.inliers << " of "
            << v.tracked << " of " << v.landmarks << ", second " << v.second_share << ", "
            << v.octants << " octants, rms " << v.rms_rad << " rad, sigma " << v.position_sigma_m
            << " m " << v.heading_sigma_deg << " deg; pose ("
            << v.earlier_from_current.position_m.transpose() << ", "
            << v.earlier_from_current.heading_rad / kDeg << " deg), truth ("
            << truth.position_m.transpose() << ", " << truth.heading_rad / kDeg << " deg), " << v.ms
            << " ms\n";
}

double position_error(const PlaceVerification& v, const Pose2& truth) {
  return (v.earlier_from_current.position_m - truth.position_m).norm();
}
double heading_error_deg(const PlaceVerification& v, const Pose2& truth) {
  return std::abs(wrap_angle(v.earlier_from_current.heading_rad - truth.heading_rad)) / kDeg;
}

// Back at the place, a little aside and turned any way: accepted, the pose measured to
// centimetres and tenths of a degree.
TEST_F(PlaceVerificationTest, TheSamePlaceTurnedIsAcceptedWithItsPose) {
  const Pose2 end = leg_->poses.back();
  ASSERT_GE(static_cast<int>(landmarks_->edge_xyz.size()), 80);
  for (const auto& [dx, dy, turn] : {std::tuple{0.0, 0.0, 0.0}, std::tuple{0.2, -0.15, 40.0},
                                     std::tuple{-0.1, 0.3, -120.0}, std::tuple{0.15, 0.1, 180.0}}) {
    const Pose2 at =
        pose(end.position_m.x() + dx, end.position_m.y() + dy, end.heading_rad / kDeg + turn);
    const PlaceVerification v = verify_at(at);
    print("same place", v, truth(at));
    EXPECT_TRUE(v.accepted()) << to_string(v.status) << " turn " << turn;
    EXPECT_LT(position_error(v, truth(at)), 0.03) << turn;
    EXPECT_LT(heading_error_deg(v, truth(at)), 0.3) << turn;
  }
}

// The same corridor further on, the rooms through the wall and the far corridor, where the chain
// believes the robot came back to the place: whatever the verification says, never a pose
// accepted that is not the truth.
TEST_F(PlaceVerificationTest, ElsewhereIsNeverAcceptedWithAWrongPose) {
  const Pose2 end = leg_->poses.back();
  int refused = 0;
  for (const Pose2& at :
       {pose(-7.0, end.position_m.y() + 1.5, 90.0), pose(-7.0, end.position_m.y() + 3.0, 90.0),
        pose(-3.0, 0.5, 90.0), pose(-3.0, -1.5, -90.0), pose(3.0, 0.0, 0.0)}) {
    // The chain believes the robot is back at the place: the hostile case.
    const PlaceVerification v = verify_at(at, -truth(at).position_m);
    print("elsewhere", v, truth(at));
    if (!v.accepted()) {
      ++refused;
      continue;
    }
    EXPECT_LT(position_error(v, truth(at)), 0.1);
    EXPECT_LT(heading_error_deg(v, truth(at)), 1.0);
  }
  EXPECT_GE(refused, 3);  // the rooms at least: nothing of the corridor's landmarks is there
}

// Without landmarks there is nothing to verify against; an earlier place with some but an image
// of nothing (black) finds none of them.
TEST_F(PlaceVerificationTest, NothingToVerifyAgainstIsSaid) {
  PlaceVerifyOptions o;
  o.check();
  const cv::Mat current = renderer_->render(leg_->poses.back(), 4);
  EXPECT_EQ(
      verify_place(leg_->images.back(), PlaceLandmarks{}, current, {}, 0.0, leg_->calib, o).status,
      PlaceVerifyStatus::kNoLandmarks);
  const cv::Mat black = cv::Mat::zeros(current.size(), current.type());
  const PlaceVerification v =
      verify_place(leg_->images.back(), *landmarks_, black, {}, 0.0, leg_->calib, o);
  EXPECT_FALSE(v.accepted());
  EXPECT_LT(v.inliers + v.edge_inliers, o.min_inliers);
}

TEST(PlaceVerifyOptions, ImpossibleValuesAreRefused) {
  PlaceVerifyOptions o;
  o.min_octants = 9;
  EXPECT_THROW(o.check(), InputError);
  o = {};
  o.inlier_angle_rad = 0.0;
  EXPECT_THROW(o.check(), InputError);
}

}  // namespace
}  // namespace omninav

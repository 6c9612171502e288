#include "tracking/tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "camera/calibration.h"
#include "sim/renderer.h"
#include "sim/world_io.h"

namespace omninav {
namespace {

// Tracks of a two-frame step down the corridor that reach the second frame.
int tracks_reaching_frame_1(const std::vector<cv::Mat>& images, const Camera& camera,
                            const TrackerOptions& options) {
  const TrackingResult result = track_features(images, {}, camera, options);
  int reaching = 0;
  for (const Track& t : result.tracks) reaching += t.first_frame() == 0 && t.spans(0, 1);
  return reaching;
}

TEST(Tracker, FollowsCornersThroughAnAutomaticExposureChange) {
  const Calibration calib = load_calibration("default");
  const sim::Renderer renderer(sim::load_world("corridor_20m"), calib);
  Pose2 a, b;
  a.position_m = {0.0, 6.0};
  a.heading_rad = M_PI / 2;
  b = a;
  b.position_m.y() += 0.14;
  const cv::Mat first = renderer.render(a, 1), second = renderer.render(b, 2);
  cv::Mat darker;
  second.convertTo(darker, CV_8U, 0.7);  // the camera's exposure dropped by 30 %

  const TrackerOptions options;
  const int same_exposure = tracks_reaching_frame_1({first, second}, calib.camera, options);
  const int compensated = tracks_reaching_frame_1({first, darker}, calib.camera, options);
  TrackerOptions off = options;
  off.exposure_compensation_threshold = 0.0;
  const int uncompensated = tracks_reaching_frame_1({first, darker}, calib.camera, off);
  std::cout << "tracks reaching frame 1: same exposure " << same_exposure << ", 30 % darker "
            << compensated << " compensated, " << uncompensated << " not\n";
  ASSERT_GT(same_exposure, 20);
  EXPECT_GE(compensated, 0.9 * same_exposure);
  EXPECT_LT(uncompensated, 0.8 * compensated);
}

// Frames tracked as they arrive: each add() extends the tracks to the new frame at once, and the
// result is the whole-leg function's.
TEST(Tracker, TracksEachFrameAsItArrives) {
  const Calibration calib = load_calibration("default");
  const sim::Renderer renderer(sim::load_world("corridor_20m"), calib);
  std::vector<cv::Mat> images;
  Pose2 p;
  p.position_m = {0.0, 4.0};
  p.heading_rad = M_PI / 2;
  for (int k = 0; k < 3; ++k, p.position_m.y() += 0.14) images.push_back(renderer.render(p, k));
  FeatureTracker tracker(calib.camera, TrackerOptions{});
  for (int k = 0; k < 3; ++k) {
    tracker.add(images[k]);
    ASSERT_EQ(tracker.frames(), k + 1);
    int in_frame = 0;
    for (const Track& t : tracker.result().tracks) in_frame += t.seen_in(k);
    EXPECT_GT(in_frame, 20) << "frame " << k;
    EXPECT_EQ(tracker.result().features_per_frame[k], in_frame);
  }
  const TrackingResult whole = track_features(images, {}, calib.camera, TrackerOptions{});
  const TrackingResult streamed = tracker.take();
  ASSERT_EQ(streamed.tracks.size(), whole.tracks.size());
  for (size_t i = 0; i < whole.tracks.size(); ++i) {
    EXPECT_EQ(streamed.tracks[i].frames, whole.tracks[i].frames);
    EXPECT_EQ(streamed.tracks[i].pixels.back(), whole.tracks[i].pixels.back());
  }
}

TEST(Tracker, RefusesANegativeExposureThreshold) {
  TrackerOptions options;
  options.exposure_compensation_threshold = -0.1;
  EXPECT_THROW(options.check(), std::exception);
}

}  // namespace
}  // namespace omninav

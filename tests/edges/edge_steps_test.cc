#include "edges/edge_steps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace omninav::edge_steps {
namespace {

// A small pinhole (Mei with xi = 0): a ray (x, y, -z) of ours lands at (cx + f x/z, cy + f y/z).
constexpr double kF = 40.0, kCx = 64.0, kCy = 32.0;
constexpr int kWidth = 128, kHeight = 64;

Camera small_pinhole() {
  MeiModel m;
  m.xi = 0.0;
  m.fx = m.fy = kF;
  m.cx = kCx;
  m.cy = kCy;
  return Camera(m, kWidth, kHeight);
}

// camk_from_cam0 of a camera translated by `x_m` along +x (no rotation).
Rigid3d moved_along_x(double x_m) {
  Rigid3d cam0_from_camk;
  cam0_from_camk.translation = Eigen::Vector3d(x_m, 0, 0);
  return cam0_from_camk.inverse();
}

// The image (CV_32F) of a plane at depth `depth_m` below a camera at x = `x_m`, textured by
// `grey(world x)`: the pixel at column u sees world x = x_m + depth (u - cx) / f.
cv::Mat plane_image(double x_m, double depth_m, const std::function<double(double)>& grey) {
  cv::Mat image(kHeight, kWidth, CV_32F);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      image.at<float>(v, u) = static_cast<float>(grey(x_m + depth_m * (u - kCx) / kF));
    }
  }
  return image;
}

EdgeOptions test_options() {
  EdgeOptions o;
  o.patch_radius_px = 3;
  return o;
}

Peak peak_at(double rho, float score, double u) {
  return {rho, score, {u, 10.0}, false};
}

// ---------------------------------------------------------------------------- EpipolarCurve

TEST(EpipolarCurve, PinholeCurveIsTheLineOfSightShiftedByTheBaseline) {
  const Camera camera = small_pinhole();
  const EpipolarCurve curve(camera, Eigen::Vector3d(0, 0, -1), moved_along_x(0.3));
  // rho = 0 is the point at infinity: where r0 itself lands; a point at depth 1/rho moves by
  // f * baseline * rho pixels against the motion.
  EXPECT_TRUE(curve.pixel(0.0)->isApprox(Eigen::Vector2d(kCx, kCy)));
  EXPECT_NEAR(curve.pixel(2.0)->x(), kCx - kF * 0.3 * 2.0, 1e-9);
  EXPECT_NEAR(curve.pixel(2.0)->y(), kCy, 1e-9);
  EXPECT_NEAR(curve.length_px(0.5, 2.0), kF * 0.3 * 1.5, 1e-9);
  EXPECT_NEAR(*curve.gain_px(1.0), kF * 0.3, 1e-6);
  // 18 px at 0.7 px spacing: 26 intervals, 27 samples; clamped below and above.
  EXPECT_EQ(curve.num_samples(0.5, 2.0, 0.7), 27);
  EXPECT_EQ(curve.num_samples(1.0, 1.0, 0.5), kMinCurveSamples);
  EXPECT_EQ(curve.num_samples(0.5, 2.0, 1e-3), kMaxCurveSamples);
  // Beyond rho = 64 / 12 the point leaves the image.
  EXPECT_FALSE(curve.pixel(6.0).has_value());
  EXPECT_FALSE(curve.gain_px(6.0).has_value());
}

TEST(EpipolarCurve, ScoresAreEvenInInverseDepthAndMissingOffTheImage) {
  const Camera camera = small_pinhole();
  const auto stripes = [](double x) { return 128.0 + 60.0 * std::sin(2 * M_PI * x / 0.2); };
  const cv::Mat frame = plane_image(0.3, 2.0, stripes);
  const EpipolarCurve curve(camera, Eigen::Vector3d(0, 0, -1), moved_along_x(0.3));
  Patch templ(3), scratch(3);
  ASSERT_TRUE(templ.sample(plane_image(0.0, 2.0, stripes), Eigen::Vector2d(kCx, kCy)));
  CurveScores s;
  score_curve(curve, 0.1, 6.0, 0.1, frame, templ, &scratch, &s);
  ASSERT_GE(s.rhos.size(), 3u);
  EXPECT_DOUBLE_EQ(s.rhos.front(), 0.1);
  EXPECT_DOUBLE_EQ(s.rhos.back(), 6.0);
  EXPECT_NEAR(s.rhos[1] - s.rhos[0], s.rhos.back() - s.rhos[s.rhos.size() - 2], 1e-12);
  EXPECT_EQ(s.scores.back(), kNoScore);  // column 64 - 72 < 0: off the image
  // The true depth (rho = 0.5) matches perfectly: the plane's image only shifts. Half a stripe
  // period (2 px, rho = 0.5 + 1/6) further along, the stripes are inverted.
  double best = kNoScore, at_half_period = 1.0;
  for (size_t i = 0; i < s.rhos.size(); ++i) {
    if (std::abs(s.rhos[i] - 0.5) < 0.01) best = std::max(best, s.scores[i]);
    if (std::abs(s.rhos[i] - (0.5 + 1.0 / 6)) < 0.01)
      at_half_period = std::min(at_half_period, s.scores[i]);
  }
  EXPECT_GT(best, 0.99);
  EXPECT_LT(at_half_period, -0.9);
}

// ---------------------------------------------------------------------------- find_peaks

CurveScores scores_of(const std::function<double(double)>& score, double lo, double hi, int n) {
  CurveScores s;
  s.rho_lo = lo;
  s.rho_hi = hi;
  for (int i = 0; i < n; ++i) {
    const double rho = lo + (hi - lo) * i / (n - 1);
    s.rhos.push_back(rho);
    s.scores.push_back(score(rho));
    s.pixels.emplace_back(100.0 * rho, 0.0);
  }
  return s;
}

TEST(FindPeaks, ParabolaIsRefinedToItsVertex) {
  const auto parabola = [](double rho) { return 0.95 - 4.0 * (rho - 0.523) * (rho - 0.523); };
  std::vector<Peak> peaks;
  find_peaks(scores_of(parabola, 0.0, 1.0, 21), 0.75, &peaks);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0].rho, 0.523, 1e-9);  // exact for a parabola, not the sample at 0.5
  EXPECT_FALSE(peaks[0].at_window_edge);
  EXPECT_NEAR(peaks[0].pixel.x(), 50.0, 1e-9);  // the sample's pixel
}

TEST(FindPeaks, BestFirstAboveMinScoreAndPlateausOnce) {
  CurveScores s = scores_of([](double) { return 0.0; }, 0.0, 1.0, 11);
  s.scores = {0.1, 0.8, 0.3, 0.9, 0.9, 0.2, 0.7, 0.1, 0.85, 0.4, 0.0};
  std::vector<Peak> peaks;
  find_peaks(s, 0.75, &peaks);
  ASSERT_EQ(peaks.size(), 3u);  // 0.7 is below min_score; the 0.9 plateau counts once
  EXPECT_FLOAT_EQ(peaks[0].score, 0.9f);
  EXPECT_FLOAT_EQ(peaks[1].score, 0.85f);
  EXPECT_FLOAT_EQ(peaks[2].score, 0.8f);
  EXPECT_NEAR(peaks[0].pixel.x(), 40.0, 1e-9);  // the plateau's last sample,
  EXPECT_NEAR(peaks[0].rho, 0.35, 1e-9);        // refined to its middle
}

TEST(FindPeaks, MaximumAtTheWindowEdgeIsFlagged) {
  std::vector<Peak> peaks;
  find_peaks(scores_of([](double rho) { return 0.9 - 0.1 * rho; }, 0.0, 1.0, 11), 0.75, &peaks);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_TRUE(peaks[0].at_window_edge);
  find_peaks(scores_of([](double rho) { return 0.8 + 0.1 * rho; }, 0.0, 1.0, 11), 0.75, &peaks);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_TRUE(peaks[0].at_window_edge);
}

TEST(FindPeaks, NoRefinementNextToAMissingSample) {
  CurveScores s = scores_of([](double) { return 0.0; }, 0.0, 1.0, 5);
  s.scores = {0.1, kNoScore, 0.9, 0.5, 0.1};
  std::vector<Peak> peaks;
  find_peaks(s, 0.75, &peaks);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_DOUBLE_EQ(peaks[0].rho, 0.5);
  EXPECT_FALSE(peaks[0].at_window_edge);
}

// ---------------------------------------------------------------------------- ambiguity rules

TEST(AmbiguityRule0, EdgeAlongItsEpipolarCurve) {
  const Camera camera = small_pinhole();
  const Eigen::Vector2d p0(kCx, kCy);
  const Eigen::Vector3d r0(0, 0, -1);
  const Eigen::Vector3d baseline(0.3, 0, 0);  // the curve through p0 runs along the image rows
  const double min_sin = std::sin(12.0 * M_PI / 180.0);
  // An edge at angle a to the rows has its gradient at a to the columns: (-sin a, cos a).
  const auto gradient_at = [](double deg) {
    const double a = deg * M_PI / 180.0;
    return Eigen::Vector2d(-std::sin(a), std::cos(a));
  };
  EXPECT_EQ(edge_curve_geometry(camera, p0, r0, gradient_at(0.0), baseline, min_sin),
            CurveGeometry::kAlongCurve);
  EXPECT_EQ(edge_curve_geometry(camera, p0, r0, gradient_at(11.0), baseline, min_sin),
            CurveGeometry::kAlongCurve);
  EXPECT_EQ(edge_curve_geometry(camera, p0, r0, gradient_at(13.0), baseline, min_sin),
            CurveGeometry::kCrosses);
  EXPECT_EQ(edge_curve_geometry(camera, p0, r0, gradient_at(90.0), baseline, min_sin),
            CurveGeometry::kCrosses);
  // Moving along the ray itself: no epipolar plane.
  EXPECT_EQ(
      edge_curve_geometry(camera, p0, r0, gradient_at(90.0), Eigen::Vector3d(0, 0, -0.3), min_sin),
      CurveGeometry::kAlongBaseline);
}

TEST(AmbiguityRule1, TooManyComparablePeaksInTheFirstFrame) {
  EdgeOptions o = test_options();
  o.max_hypotheses = 3;
  o.hypothesis_margin = 0.1;
  o.ambiguity_separation_px = 2.0;
  // Four separate peaks within the margin of the best: a repetitive pattern.
  std::vector<Peak> peaks = {peak_at(0.2, 0.95f, 10), peak_at(0.4, 0.93f, 20),
                             peak_at(0.6, 0.9f, 30), peak_at(0.8, 0.86f, 40)};
  std::vector<Peak> starts = hypothesis_starts(peaks, o);
  EXPECT_EQ(starts.size(), 4u);
  EXPECT_TRUE(too_many_hypotheses(starts, o));
  // The fourth drops below the margin: three starts are allowed.
  peaks[3].score = 0.84f;
  starts = hypothesis_starts(peaks, o);
  EXPECT_EQ(starts.size(), 3u);
  EXPECT_FALSE(too_many_hypotheses(starts, o));
  // Peaks closer than ambiguity_separation_px to a better one are the same match.
  peaks = {peak_at(0.2, 0.95f, 10), peak_at(0.21, 0.94f, 11), peak_at(0.4, 0.93f, 20),
           peak_at(0.6, 0.9f, 30)};
  starts = hypothesis_starts(peaks, o);
  EXPECT_EQ(starts.size(), 3u);
  // A maximum at the window's edge starts nothing.
  peaks[2].at_window_edge = true;
  starts = hypothesis_starts(peaks, o);
  EXPECT_EQ(starts.size(), 2u);
}

TEST(AmbiguityRule1, StripesAlongTheCurveAreAmbiguous) {
  const Camera camera = small_pinhole();
  EdgeOptions o = test_options();
  // Vertical stripes 0.2 m apart on a plane 2 m away: 4 px apart in the image, and the first
  // frame's curve (0.3 m baseline) crosses about a dozen of them, each matching perfectly.
  const auto stripes = [](double x) { return 128.0 + 60.0 * std::sin(2 * M_PI * x / 0.2); };
  const std::vector<cv::Mat> frames = {plane_image(0.0, 2.0, stripes),
                                       plane_image(0.3, 2.0, stripes)};
  const std::vector<FramePose> poses = {{1, moved_along_x(0.3)}};
  Patch templ(o.patch_radius_px);
  ASSERT_TRUE(templ.sample(frames[0], Eigen::Vector2d(kCx, kCy)));
  FollowScratch scratch(o.patch_radius_px);
  const Track track =
      follow_edge(camera, frames, poses, Eigen::Vector3d(0, 0, -1), templ, 0.1, 3.0, o, &scratch);
  EXPECT_TRUE(track.ambiguous);
  // Searched over a range that holds only one stripe, the same pixel is not ambiguous.
  const Track narrow =
      follow_edge(camera, frames, poses, Eigen::Vector3d(0, 0, -1), templ, 0.45, 0.55, o, &scratch);
  EXPECT_FALSE(narrow.ambiguous);
  ASSERT_TRUE(narrow.best.has_value());
  EXPECT_NEAR(narrow.best->rho, 0.5, 0.01);
}

TEST(AmbiguityRule2, TwoPeaksAlikeInALaterWindow) {
  EdgeOptions o = test_options();
  o.ambiguity_margin = 0.05;
  o.ambiguity_separation_px = 2.0;
  EXPECT_TRUE(two_peaks_alike({peak_at(0.5, 0.9f, 10), peak_at(0.52, 0.86f, 13)}, o));
  EXPECT_FALSE(two_peaks_alike({peak_at(0.5, 0.9f, 10), peak_at(0.52, 0.84f, 13)}, o));  // worse
  EXPECT_FALSE(two_peaks_alike({peak_at(0.5, 0.9f, 10), peak_at(0.5, 0.89f, 11)}, o));   // near
  EXPECT_FALSE(two_peaks_alike({peak_at(0.5, 0.9f, 10)}, o));
  // Any later peak counts, not only the second.
  EXPECT_TRUE(two_peaks_alike(
      {peak_at(0.5, 0.9f, 10), peak_at(0.5, 0.89f, 11), peak_at(0.6, 0.88f, 20)}, o));
}

TEST(AmbiguityRule2, FoundFromAScoreCurveWithTwoComparableBumps) {
  EdgeOptions o = test_options();
  // Two bumps 0.3 apart in rho (30 px along the curve), scoring 0.92 and 0.9.
  const auto two_bumps = [](double rho) {
    return std::max(0.92 - 20 * (rho - 0.4) * (rho - 0.4), 0.9 - 20 * (rho - 0.7) * (rho - 0.7));
  };
  std::vector<Peak> peaks;
  find_peaks(scores_of(two_bumps, 0.0, 1.0, 101), o.min_score, &peaks);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_TRUE(two_peaks_alike(peaks, o));
  // The second bump 0.1 lower: a clear winner.
  const auto one_winner = [](double rho) {
    return std::max(0.92 - 20 * (rho - 0.4) * (rho - 0.4), 0.8 - 20 * (rho - 0.7) * (rho - 0.7));
  };
  find_peaks(scores_of(one_winner, 0.0, 1.0, 101), o.min_score, &peaks);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_FALSE(two_peaks_alike(peaks, o));
}

Hypothesis hypothesis(double rho, int matched, float score) {
  return {rho, 1.0, Patch(1), matched, matched, score, true, {}, 0.0, 0.0, Patch(1)};
}

TEST(AmbiguityRule3, TwoHypothesesFollowedAsFarAtDistinctDepths) {
  std::vector<Hypothesis> hyps;
  hyps.push_back(hypothesis(0.5, 4, 0.9f));
  hyps.push_back(hypothesis(0.8, 4, 0.85f));
  hyps.push_back(hypothesis(0.2, 2, 0.95f));
  const Hypothesis* best = furthest_hypothesis(hyps);
  ASSERT_EQ(best, &hyps[0]);  // most frames, then the better last score
  EXPECT_TRUE(distinct_depths_tie(hyps, *best));
  // Within kDistinctDepthFraction of the winner's inverse depth: the same edge.
  hyps[1].rho = 0.5 * (1.0 + 0.9 * kDistinctDepthFraction);
  EXPECT_FALSE(distinct_depths_tie(hyps, *best));
  // Followed less far: dropped, not a tie.
  hyps[1].rho = 0.8;
  hyps[1].matched = 3;
  EXPECT_FALSE(distinct_depths_tie(hyps, *best));
  // Followed further, it wins.
  hyps[1].matched = 5;
  EXPECT_EQ(furthest_hypothesis(hyps), &hyps[1]);
  EXPECT_EQ(furthest_hypothesis({}), nullptr);
}

// ---------------------------------------------------------------------------- following

TEST(FollowEdge, SingleEdgeIsFollowedToItsDepth) {
  const Camera camera = small_pinhole();
  EdgeOptions o = test_options();
  // One smooth step at world x = 0 on a plane 2 m away; the camera moves 5 cm per frame.
  const auto step = [](double x) { return 128.0 + 80.0 * std::tanh(x / 0.08); };
  std::vector<cv::Mat> frames;
  std::vector<FramePose> poses;
  for (int k = 0; k <= 4; ++k) {
    frames.push_back(plane_image(0.05 * k, 2.0, step));
    if (k > 0) poses.push_back({k, moved_along_x(0.05 * k)});
  }
  Patch templ(o.patch_radius_px);
  ASSERT_TRUE(templ.sample(frames[0], Eigen::Vector2d(kCx, kCy)));
  FollowScratch scratch(o.patch_radius_px);
  const Track track = follow_edge(camera, frames, poses, Eigen::Vector3d(0, 0, -1), templ,
                                  1.0 / o.max_depth_m, 1.0 / o.min_depth_m, o, &scratch);
  EXPECT_FALSE(track.ambiguous);
  ASSERT_TRUE(track.best.has_value());
  EXPECT_EQ(track.best->matched, 4);
  EXPECT_EQ(track.best->last_frame, 4);
  EXPECT_NEAR(1.0 / track.best->rho, 2.0, 0.05);
  EXPECT_NEAR(track.best->gain, kF * 0.2, 1e-3);  // f * baseline pixels per unit rho
  EXPECT_GT(track.best->score, 0.99f);
}

TEST(FollowEdge, FlatImageIsLostNotAmbiguous) {
  const Camera camera = small_pinhole();
  EdgeOptions o = test_options();
  const auto step = [](double x) { return 128.0 + 80.0 * std::tanh(x / 0.08); };
  const std::vector<cv::Mat> frames = {plane_image(0.0, 2.0, step),
                                       cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(100.0f))};
  Patch templ(o.patch_radius_px);
  ASSERT_TRUE(templ.sample(frames[0], Eigen::Vector2d(kCx, kCy)));
  FollowScratch scratch(o.patch_radius_px);
  const Track track = follow_edge(camera, frames, {{1, moved_along_x(0.2)}},
                                  Eigen::Vector3d(0, 0, -1), templ, 0.1, 3.0, o, &scratch);
  EXPECT_FALSE(track.ambiguous);
  EXPECT_FALSE(track.best.has_value());
}

// ---------------------------------------------------------------------------- depth sigma

TEST(DepthSigma, MatchingTermIsThePixelPrecisionThroughTheGain) {
  EdgeOptions o = test_options();
  o.motion_angle_sigma_deg = 0.0;
  o.localization_sigma_px = 0.3;
  // d = 1/rho: a rho error of sigma_px / gain is a depth error of that over rho^2.
  const double rho = 0.5, gain = 12.0;
  EXPECT_NEAR(depth_sigma(rho, gain, 0.3, o), 0.3 / 12.0 / 0.25, 1e-12);
  // Against the depths a shift of sigma_px / gain either way gives.
  const double d_rho = 0.3 / gain;
  EXPECT_NEAR(depth_sigma(rho, gain, 0.3, o), 0.5 * (1 / (rho - d_rho) - 1 / (rho + d_rho)), 0.01);
  EXPECT_NEAR(depth_sigma(rho, 2 * gain, 0.3, o), 0.5 * depth_sigma(rho, gain, 0.3, o), 1e-12);
}

TEST(DepthSigma, MotionTermGrowsAsParallaxShrinksUpToTheCap) {
  EdgeOptions o = test_options();
  o.localization_sigma_px = 1e-12;  // the matching term vanishes
  o.motion_angle_sigma_deg = 0.15;
  const double sigma_rad = 0.15 * M_PI / 180.0;
  EXPECT_NEAR(depth_sigma(0.5, 10.0, 0.1, o), 2.0 * sigma_rad / 0.1, 1e-9);
  EXPECT_NEAR(depth_sigma(0.5, 10.0, 0.05, o), 2.0 * depth_sigma(0.5, 10.0, 0.1, o), 1e-9);
  EXPECT_NEAR(depth_sigma(0.5, 10.0, 0.0, o), 2.0 * sigma_rad / kMinParallaxForSigmaRad, 1e-9);
}

TEST(DepthSigma, TermsAddInQuadrature) {
  EdgeOptions match_only = test_options(), motion_only = test_options(), both = test_options();
  match_only.motion_angle_sigma_deg = 0.0;
  motion_only.localization_sigma_px = 1e-12;
  const double a = depth_sigma(0.4, 8.0, 0.2, match_only);
  const double b = depth_sigma(0.4, 8.0, 0.2, motion_only);
  EXPECT_GT(a, 0.0);
  EXPECT_GT(b, 0.0);
  EXPECT_NEAR(depth_sigma(0.4, 8.0, 0.2, both), std::hypot(a, b), 1e-9);
}

TEST(EdgePointStep, DepthAlongTheRayAndParallaxFromTheLastCamera) {
  EdgeOptions o = test_options();
  const Hypothesis best = hypothesis(0.5, 3, 0.9f);
  const Eigen::Vector3d r0(0, 0, -1), last_centre(2.0, 0, 0);
  const EdgePoint p = edge_point({64, 32}, {1, 0}, r0, best, last_centre, o);
  EXPECT_TRUE(p.position.isApprox(Eigen::Vector3d(0, 0, -2)));
  EXPECT_DOUBLE_EQ(p.depth, 2.0);
  EXPECT_NEAR(p.parallax_deg, 45.0, 1e-9);  // seen from 2 m aside at 2 m depth
  EXPECT_EQ(p.num_frames, 4);
  EXPECT_FLOAT_EQ(p.score, 0.9f);
  EXPECT_NEAR(p.depth_sigma, depth_sigma(0.5, best.gain, M_PI / 4, o), 1e-12);
}

}  // namespace
}  // namespace omninav::edge_steps

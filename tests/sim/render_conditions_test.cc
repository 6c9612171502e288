#include "sim/render_conditions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "sim/world_io.h"

namespace omninav::sim {
namespace {

// A short corridor (quick to bake) with a door on the left wall and two lamps on the centre line.
const char* kShortCorridor = R"(name: short
floor:   {albedo: 0.35}
ceiling: {height: 2.6, albedo: 0.85}
walls:
  - {from: [-0.9, -1.0], to: [-0.9, 7.0]}
  - {from: [ 0.9, -1.0], to: [ 0.9, 7.0]}
  - {from: [-0.9, 7.0], to: [0.9, 7.0]}
  - {from: [-0.9, -1.0], to: [0.9, -1.0]}
panels:
  - {from: [-0.9, 3.0], to: [-0.9, 3.9], bottom: 0.0, top: 2.0, albedo: 0.45}
lights:
  - {position: [0.0, 1.0, 2.5]}
  - {position: [0.0, 4.0, 2.5]}
start: {position: [0.0, 0.0], heading_deg: 90.0}
)";

Pose2 pose(double x, double y, double heading_deg) {
  Pose2 p;
  p.position_m = {x, y};
  p.heading_rad = heading_deg * M_PI / 180.0;
  return p;
}

class RenderConditions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(parse_world(kShortCorridor, "short.yaml"));
    calib_ = new Calibration(load_calibration("default"));
  }
  static void TearDownTestSuite() {
    delete world_;
    delete calib_;
  }
  // One sample per pixel and no noise unless a test asks: the effect under test alone.
  static RenderOptions plain() {
    RenderOptions options;
    options.samples_per_pixel = 1;
    options.noise_sigma = 0.0;
    return options;
  }
  static Renderer renderer(const RenderOptions& options) {
    return Renderer(*world_, *calib_, options);
  }
  // The pixel of a world point seen from the robot pose.
  static Eigen::Vector2d pixel(const Pose2& robot, const Eigen::Vector3d& world_point) {
    const Rigid3d cam_from_world =
        (robot.world_from_robot() * calib_->mount.robot_from_cam()).inverse();
    const auto p = calib_->camera.project(cam_from_world * world_point);
    EXPECT_TRUE(p.has_value());
    return p.value_or(calib_->camera.center_px());
  }
  static double mean_around(const cv::Mat& image, const Eigen::Vector2d& p, int half) {
    const cv::Rect box(static_cast<int>(std::lround(p.x())) - half,
                       static_cast<int>(std::lround(p.y())) - half, 2 * half + 1, 2 * half + 1);
    return cv::mean(image(box))[0];
  }
  static World* world_;
  static Calibration* calib_;
};
World* RenderConditions::world_ = nullptr;
Calibration* RenderConditions::calib_ = nullptr;

void expect_same_options(const RenderOptions& a, const RenderOptions& b) {
  EXPECT_EQ(a.samples_per_pixel, b.samples_per_pixel);
  EXPECT_EQ(a.noise_sigma, b.noise_sigma);
  EXPECT_EQ(a.blur_sigma_px, b.blur_sigma_px);
  EXPECT_EQ(a.ambient, b.ambient);
  EXPECT_EQ(a.exposure, b.exposure);
  EXPECT_EQ(a.exposure_jitter, b.exposure_jitter);
  EXPECT_EQ(a.vignetting, b.vignetting);
  EXPECT_EQ(a.motion_blur_m, b.motion_blur_m);
  EXPECT_EQ(a.jpeg_quality, b.jpeg_quality);
  EXPECT_EQ(a.texture_contrast, b.texture_contrast);
  EXPECT_EQ(a.floor_gloss, b.floor_gloss);
}

TEST(RenderConditionNames, CleanIsTheDefaultsAndRealIsEveryPreset) {
  const RenderOptions defaults;
  // Every effect is off by default: today's images are unchanged.
  EXPECT_EQ(defaults.exposure_jitter, 0.0);
  EXPECT_EQ(defaults.vignetting, 0.0);
  EXPECT_EQ(defaults.motion_blur_m, 0.0);
  EXPECT_EQ(defaults.jpeg_quality, 0);
  EXPECT_EQ(defaults.texture_contrast, 0.0);
  EXPECT_EQ(defaults.floor_gloss, 0.0);
  expect_same_options(apply_conditions(defaults, "clean"), defaults);

  const RenderOptions real = apply_conditions(defaults, "real");
  EXPECT_EQ(real.exposure_jitter, 0.3);
  EXPECT_EQ(real.vignetting, 0.4);
  EXPECT_EQ(real.motion_blur_m, 0.01);
  EXPECT_EQ(real.jpeg_quality, 75);
  EXPECT_EQ(real.noise_sigma, 3.0);
  EXPECT_EQ(real.texture_contrast, 0.08);
  EXPECT_EQ(real.floor_gloss, 0.15);
  EXPECT_EQ(real.samples_per_pixel, defaults.samples_per_pixel);  // not a condition

  // A list applies each name; the rest stays as given.
  RenderOptions base;
  base.samples_per_pixel = 16;
  RenderOptions expected = base;
  expected.jpeg_quality = 75;
  expected.floor_gloss = 0.15;
  expect_same_options(apply_conditions(base, " jpeg, gloss "), expected);
  // Every name (except the union) names one effect, and the union is all of them.
  RenderOptions each = defaults;
  for (const std::string& name : condition_names()) {
    if (name != "real") each = apply_conditions(each, name);
  }
  expect_same_options(each, real);
  EXPECT_EQ(condition_names().front(), "clean");
  EXPECT_EQ(condition_names().back(), "real");
}

TEST(RenderConditionNames, UnknownOrEmptyNamesAreInputErrorsNamingTheField) {
  for (const char* spec : {"bogus", "noise,bogus", "", "noise,,jpeg", "Noise"}) {
    try {
      apply_conditions({}, spec);
      ADD_FAILURE() << "accepted '" << spec << "'";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("conditions: "), std::string::npos) << what;
      EXPECT_EQ(what.find("--conditions"), std::string::npos) << what;  // no CLI flag here
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      if (std::string(spec).find("ogus") != std::string::npos) {
        EXPECT_NE(what.find("'bogus'"), std::string::npos) << what;
      }
    }
  }
}

TEST(RenderConditionNames, ImpossibleValuesAreInputErrorsNamingTheOption) {
  const auto expect_rejected = [](RenderOptions options, const std::string& field) {
    try {
      options.check();
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field + ": "), std::string::npos) << e.what();
    }
  };
  RenderOptions o;
  o.exposure_jitter = 1.0;
  expect_rejected(o, "exposure_jitter");
  o = {};
  o.exposure_jitter = -0.1;
  expect_rejected(o, "exposure_jitter");
  o = {};
  o.vignetting = 1.5;
  expect_rejected(o, "vignetting");
  o = {};
  o.motion_blur_m = -0.01;
  expect_rejected(o, "motion_blur_m");
  o = {};
  o.motion_blur_m = std::nan("");
  expect_rejected(o, "motion_blur_m");
  o = {};
  o.jpeg_quality = 101;
  expect_rejected(o, "jpeg_quality");
  o = {};
  o.jpeg_quality = -1;
  expect_rejected(o, "jpeg_quality");
  o = {};
  o.texture_contrast = 2.0;
  expect_rejected(o, "texture_contrast");
  o = {};
  o.floor_gloss = -0.5;
  expect_rejected(o, "floor_gloss");
  EXPECT_NO_THROW(apply_conditions({}, "real").check());
}

// Each frame's exposure is the unjittered one times a factor in [1 - j, 1 + j] drawn from the
// frame's seed; frames differ, the same seed repeats.
TEST_F(RenderConditions, ExposureJitterScalesEachFrameWithinItsRange) {
  RenderOptions options = plain();
  options.exposure_jitter = 0.3;
  const Renderer jittered = renderer(options);
  const Pose2 robot = pose(0.0, 1.0, 90.0);
  const cv::Mat reference = jittered.render_radiance(robot);  // never jittered
  const auto factor = [&](uint64_t seed) {
    const cv::Mat image = jittered.render(robot, seed);
    double sum = 0.0, sum_ref = 0.0;
    for (int row = 0; row < image.rows; ++row) {
      for (int col = 0; col < image.cols; ++col) {
        const float r = reference.at<float>(row, col);
        if (r < 20.0f || r > 180.0f) continue;  // clipped at 255 in neither
        sum += image.at<unsigned char>(row, col);
        sum_ref += r;
      }
    }
    return sum / sum_ref;
  };
  double lo = 2.0, hi = 0.0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const double f = factor(seed);
    EXPECT_GE(f, 0.7 - 0.005) << "seed " << seed;
    EXPECT_LE(f, 1.3 + 0.005) << "seed " << seed;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_GT(hi - lo, 0.05);  // the exposure does change between frames
  EXPECT_EQ(factor(3), factor(3));
  // Off, the frame is the radiance rounded.
  const Renderer steady = renderer(plain());
  EXPECT_NEAR(cv::mean(steady.render(robot, 3))[0], cv::mean(steady.render_radiance(robot))[0],
              0.01);
}

// Brightness falls off as 1 - v (r / r_max)^2 from the camera's centre.
TEST_F(RenderConditions, VignettingDarkensTheRimNotTheCentre) {
  RenderOptions options = plain();
  options.vignetting = 0.4;
  const Pose2 robot = pose(0.0, 1.0, 90.0);
  const cv::Mat clean = renderer(plain()).render_radiance(robot);
  const cv::Mat dim = renderer(options).render_radiance(robot);
  const Annulus& annulus = *calib_->camera.annulus();
  const Eigen::Vector2d centre = calib_->camera.center_px();
  double inner = 0, outer = 0, worst_formula = 0;
  int n_inner = 0, n_outer = 0;
  for (int row = 0; row < clean.rows; ++row) {
    for (int col = 0; col < clean.cols; ++col) {
      const float c = clean.at<float>(row, col);
      if (c < 20.0f || c > 250.0f) continue;
      const double ratio = dim.at<float>(row, col) / c;
      const double r = (Eigen::Vector2d(col, row) - centre).norm() / annulus.outer_px;
      worst_formula = std::max(worst_formula, std::abs(ratio - (1.0 - 0.4 * r * r)));
      if (r < 0.3) {
        inner += ratio;
        ++n_inner;
      } else if (r > 0.9) {
        outer += ratio;
        ++n_outer;
      }
    }
  }
  ASSERT_GT(n_inner, 1000);
  ASSERT_GT(n_outer, 1000);
  EXPECT_GT(inner / n_inner, 0.96);
  EXPECT_LT(outer / n_outer, 0.7);
  EXPECT_LT(worst_formula, 1e-4);
}

// The largest step of a profile across an edge, in grey levels per pixel.
double steepest_step(const cv::Mat& image, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  constexpr int kSteps = 100;
  double steepest = 0.0, previous = 0.0;
  const double step_px = (to - from).norm() / kSteps;
  for (int i = 0; i <= kSteps; ++i) {
    const Eigen::Vector2d p = from + (to - from) * (static_cast<double>(i) / kSteps);
    cv::Mat patch;
    cv::getRectSubPix(image, {1, 1},
                      cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())), patch);
    const double v = patch.at<float>(0, 0);
    if (i > 0) steepest = std::max(steepest, std::abs(v - previous) / step_px);
    previous = v;
  }
  return steepest;
}

// Driving forward smears what moves across the image (the door's edge beside the robot) and
// leaves what moves along itself (the floor-wall boundary of the corridor it drives along; a
// blur sideways would smear it by about 3 px here).
TEST_F(RenderConditions, MotionBlurSmearsAlongTheDirectionOfTravelOnly) {
  RenderOptions options = plain();
  options.motion_blur_m = 0.03;  // three times the preset, for clear smears
  const Pose2 robot = pose(0.0, 2.4, 90.0);
  const cv::Mat clean = renderer(plain()).render_radiance(robot);
  const cv::Mat blurred = renderer(options).render_radiance(robot);
  // Across the door's near edge (y = 3.0) at 1 m height: a profile along the wall.
  const auto door = [&](const cv::Mat& image) {
    return steepest_step(image, pixel(robot, {-0.9, 2.93, 1.0}), pixel(robot, {-0.9, 3.07, 1.0}));
  };
  // Across the right wall's floor boundary 2 m ahead: a profile up the wall from the floor.
  const auto boundary = [&](const cv::Mat& image) {
    return steepest_step(image, pixel(robot, {0.75, 4.4, 0.0}), pixel(robot, {0.9, 4.4, 0.15}));
  };
  EXPECT_GT(door(clean), 10.0);
  EXPECT_LT(door(blurred), 0.5 * door(clean));
  EXPECT_GT(boundary(clean), 10.0);
  EXPECT_GT(boundary(blurred), 0.8 * boundary(clean));
  // Off (0 m) is the clean image exactly.
  options.motion_blur_m = 0.0;
  EXPECT_EQ(cv::norm(clean, renderer(options).render_radiance(robot), cv::NORM_INF), 0.0);
}

TEST_F(RenderConditions, JpegChangesTheImageSlightly) {
  RenderOptions options = plain();
  options.noise_sigma = 1.0;
  const Pose2 robot = pose(0.0, 1.0, 90.0);
  const cv::Mat raw = renderer(options).render(robot, 4);
  options.jpeg_quality = 75;
  const cv::Mat jpeg = renderer(options).render(robot, 4);
  ASSERT_EQ(jpeg.type(), CV_8UC1);
  ASSERT_EQ(jpeg.size(), raw.size());
  EXPECT_GT(cv::norm(raw, jpeg, cv::NORM_INF), 0.0);
  const double psnr = cv::PSNR(raw, jpeg);
  EXPECT_GT(psnr, 30.0);
  EXPECT_LT(psnr, 60.0);
}

// The texture varies a plain wall by at most the contrast, visibly but without corners as strong
// as a door's (the tracker keeps corners above 3 % of the frame's strongest).
TEST_F(RenderConditions, TextureIsSlightButVisibleOnAPlainWall) {
  RenderOptions options = plain();
  options.texture_contrast = 0.08;
  const Pose2 robot = pose(0.0, 1.0, 90.0);
  const cv::Mat clean = renderer(plain()).render_radiance(robot);
  const cv::Mat textured = renderer(options).render_radiance(robot);
  double worst = 0.0, mean_change = 0.0;
  int n = 0;
  for (int row = 0; row < clean.rows; ++row) {
    for (int col = 0; col < clean.cols; ++col) {
      const float c = clean.at<float>(row, col), t = textured.at<float>(row, col);
      if (c < 5.0f || c > 250.0f || t > 250.0f) continue;
      worst = std::max(worst, std::abs(t / c - 1.0));
      mean_change += std::abs(t / c - 1.0);
      ++n;
    }
  }
  ASSERT_GT(n, 100000);
  EXPECT_LE(worst, 0.08 + 1e-4);
  EXPECT_GT(mean_change / n, 0.005);

  // A window on the plain left wall: its fine-scale variance (the image minus its local mean).
  const Eigen::Vector2d wall = pixel(robot, {-0.9, 2.0, 1.2});
  const cv::Rect box(static_cast<int>(wall.x()) - 15, static_cast<int>(wall.y()) - 15, 31, 31);
  const auto fine_variance = [&](const cv::Mat& image) {
    cv::Mat smooth, detail;
    cv::GaussianBlur(image, smooth, cv::Size(0, 0), 4.0);
    detail = image(box) - smooth(box);
    cv::Scalar mean, stddev;
    cv::meanStdDev(detail, mean, stddev);
    return stddev[0] * stddev[0];
  };
  EXPECT_GT(fine_variance(textured), 4.0 * fine_variance(clean) + 0.05);

  cv::Mat strength_clean, strength_textured;
  cv::cornerMinEigenVal(clean, strength_clean, 7);
  cv::cornerMinEigenVal(textured, strength_textured, 7);
  double strongest = 0.0, wall_strongest = 0.0;
  cv::minMaxLoc(strength_clean, nullptr, &strongest);
  cv::minMaxLoc(strength_textured(box), nullptr, &wall_strongest);
  EXPECT_LT(wall_strongest, 0.03 * strongest);
}

// A glossy floor mirrors the bright ceiling above a lamp: a bright spot where the mirrored ray
// from the camera meets the floor; elsewhere the floor brightens by at most gloss x 255.
TEST_F(RenderConditions, GlossMirrorsTheLampsInTheFloor) {
  RenderOptions options = plain();
  options.floor_gloss = 0.15;
  const Pose2 robot = pose(0.0, 1.5, 90.0);
  const cv::Mat clean = renderer(plain()).render_radiance(robot);
  const cv::Mat glossy = renderer(options).render_radiance(robot);
  // The lamp at (0, 4, 2.5) lights the ceiling (z = 2.6) above it most; its mirror image is
  // 2.6 m below the floor, so the ray to it from the camera (1 m up) meets the floor 1 / 3.6 of
  // the way there.
  const Eigen::Vector3d camera(0.0, 1.5, 1.0), mirrored_spot(0.0, 4.0, -2.6);
  const Eigen::Vector3d spot = camera + (mirrored_spot - camera) * (1.0 / 3.6);
  const Eigen::Vector2d p = pixel(robot, spot);
  EXPECT_GT(mean_around(glossy, p, 2), mean_around(clean, p, 2) + 60.0);
  // On the floor to the side the reflection is a wall's: a little brighter, never more than
  // gloss x 255.
  const Eigen::Vector2d side = pixel(robot, {0.6, 1.0, 0.0});
  EXPECT_GT(mean_around(glossy, side, 2), mean_around(clean, side, 2) + 3.0);
  EXPECT_LT(mean_around(glossy, side, 2), mean_around(clean, side, 2) + 0.15 * 255.0);
  // Walls are not glossy.
  const Eigen::Vector2d wall = pixel(robot, {-0.9, 2.0, 1.2});
  EXPECT_EQ(mean_around(glossy, wall, 2), mean_around(clean, wall, 2));
}

// The union at work: a `real` frame is an 8-bit image of the calibration's size, black outside
// the annulus' neighbourhood, and deterministic per seed.
TEST_F(RenderConditions, RealConditionsRenderDeterministically) {
  RenderOptions options = apply_conditions(plain(), "real");
  const Renderer real = renderer(options);
  const Pose2 robot = pose(0.0, 1.0, 90.0);
  const cv::Mat a = real.render(robot, 11), b = real.render(robot, 11);
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(a.cols, calib_->camera.width_px());
  EXPECT_EQ(a.rows, calib_->camera.height_px());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::mean(a)[0], 20.0);
}

}  // namespace
}  // namespace omninav::sim

#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/error.h"
#include "sim/world_io.h"
#include "support/test_util.h"

namespace omninav::sim {
namespace {

// A plain corridor (no panels, so the floor-wall boundary is one clean step in albedo).
const char* kPlainCorridor = R"(name: plain
floor:   {albedo: 0.3}
ceiling: {height: 2.6, albedo: 0.8}
walls:
  - {from: [-0.9, -5.0], to: [-0.9, 25.0], albedo: 0.8}
  - {from: [ 0.9, -5.0], to: [ 0.9, 25.0], albedo: 0.8}
start: {position: [0.0, 0.0], heading_deg: 90.0}
)";

Pose2 pose(double x, double y, double heading_deg) {
  Pose2 p;
  p.position_m = {x, y};
  p.heading_rad = heading_deg * M_PI / 180.0;
  return p;
}

float bilinear(const cv::Mat& image, const Eigen::Vector2d& p) {
  const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
  const float fx = static_cast<float>(p.x() - x0), fy = static_cast<float>(p.y() - y0);
  const auto at = [&](int x, int y) { return image.at<float>(y, x); };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// For points along the true floor-wall boundary line, the offset (pixels, along the image
// direction from floor to wall) between the projected 3-D line and the intensity step's
// half-way crossing in the rendered image.
std::vector<double> boundary_offsets(const World& world, const Calibration& calib,
                                     const Pose2& robot, double wall_x, double y0, double y1) {
  const Renderer renderer(world, calib);
  const cv::Mat image = renderer.render_radiance(robot);
  const Rigid3d cam_from_world =
      (robot.world_from_robot() * calib.mount.robot_from_cam()).inverse();
  const Camera& cam = calib.camera;
  std::vector<double> offsets;
  for (double y = y0; y <= y1; y += 0.05) {
    const auto p0 = cam.project(cam_from_world * Eigen::Vector3d(wall_x, y, 0.0));
    const auto p_up = cam.project(cam_from_world * Eigen::Vector3d(wall_x, y, 0.1));
    const auto p_in = cam.project(cam_from_world * Eigen::Vector3d(wall_x * 0.8, y, 0.0));
    if (!p0 || !p_up || !p_in) continue;
    // Step across the boundary: perpendicular to the projected boundary curve, toward the wall.
    const auto p_next = cam.project(cam_from_world * Eigen::Vector3d(wall_x, y + 0.01, 0.0));
    if (!p_next) continue;
    const Eigen::Vector2d tangent = (*p_next - *p0).normalized();
    Eigen::Vector2d normal(-tangent.y(), tangent.x());
    if (normal.dot(*p_up - *p0) < 0) normal = -normal;
    constexpr double kHalf = 5.0;
    const Eigen::Vector2d a = *p0 - kHalf * normal, b = *p0 + kHalf * normal;
    if (!cam.in_valid_region(a) || !cam.in_valid_region(b)) continue;
    // Stay 2 px away from the image of the wall top, the corridor's far end and the lamps' glare:
    // only the floor and the wall may be on the profile.
    std::vector<float> profile;
    for (double s = -kHalf; s <= kHalf + 1e-9; s += 0.05)
      profile.push_back(bilinear(image, *p0 + s * normal));
    const float lo = profile.front(), hi = profile.back();
    if (!(hi - lo > 20.0f)) continue;  // not a clean floor-to-wall step here
    const float mid = 0.5f * (lo + hi);
    for (size_t i = 1; i < profile.size(); ++i) {
      if (profile[i - 1] < mid && profile[i] >= mid) {
        const double frac = (mid - profile[i - 1]) / (profile[i] - profile[i - 1]);
        offsets.push_back(-kHalf + 0.05 * (i - 1 + frac));
        break;
      }
    }
  }
  return offsets;
}

TEST(Renderer, FloorWallBoundaryWithinOnePixelOfProjectedLine) {
  const World world = parse_world(kPlainCorridor, "plain.yaml");
  const Calibration calib = load_calibration("default");
  for (const Pose2& robot : {pose(0.0, 0.0, 90.0), pose(0.3, 2.0, 75.0)}) {
    for (double wall_x : {-0.9, 0.9}) {
      const auto offsets = boundary_offsets(world, calib, robot, wall_x, robot.position_m.y() - 4.0,
                                            robot.position_m.y() + 8.0);
      ASSERT_GT(offsets.size(), 150u);
      double worst = 0.0, sum = 0.0;
      for (double o : offsets) {
        worst = std::max(worst, std::abs(o));
        sum += o;
      }
      RecordProperty("worst_offset_px", std::to_string(worst));
      std::cout << "boundary offsets: n=" << offsets.size() << " worst=" << worst
                << " mean=" << sum / offsets.size() << "\n";
      EXPECT_LT(worst, 1.0) << "wall " << wall_x;
      EXPECT_LT(std::abs(sum / offsets.size()), 0.25) << "wall " << wall_x;  // no systematic bias
    }
  }
}

// A 200 m hall, a real building's size, renders lit from its default lamps (before the lamps
// were gathered from a grid this took 23 s), with lamps and walls in view.
TEST(Renderer, DrawsALargeHall) {
  const World world = parse_world(omninav::testing::square_hall_yaml(100), "hall.yaml");
  const Calibration calib = load_calibration("default");
  const cv::Mat image = Renderer(world, calib).render(pose(3.0, 2.0, 90.0), 1);
  const Annulus& annulus = *calib.camera.annulus();
  int inside = 0, dark = 0, bright = 0;
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const double r = (Eigen::Vector2d(col, row) - annulus.center_px).norm();
      if (r > annulus.outer_px - 1.0 || r < annulus.inner_px + 1.0) continue;
      const int v = image.at<unsigned char>(row, col);
      ++inside;
      dark += v < 10;
      bright += v > 240;  // the lamps above the horizon
    }
  }
  EXPECT_LT(dark, inside / 100);
  EXPECT_GT(bright, inside / 1000);
}

TEST(Renderer, BlackOutsideTheAnnulusAndLitInside) {
  const World world = load_world("corridor_20m");
  const Calibration calib = load_calibration("default");
  const Camera& cam = calib.camera;
  const cv::Mat image = Renderer(world, calib).render(pose(0.0, 2.0, 90.0), 3);
  ASSERT_EQ(image.type(), CV_8UC1);
  ASSERT_EQ(image.cols, cam.width_px());
  ASSERT_EQ(image.rows, cam.height_px());
  const Annulus& annulus = *cam.annulus();
  int outside_nonzero = 0, inside_dark = 0, inside = 0;
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const double r = (Eigen::Vector2d(col, row) - annulus.center_px).norm();
      const int v = image.at<unsigned char>(row, col);
      if (r > annulus.outer_px + 1.0 || r < annulus.inner_px - 1.0) outside_nonzero += v != 0;
      if (r < annulus.outer_px - 1.0 && r > annulus.inner_px + 1.0) {
        ++inside;
        inside_dark += v < 10;
      }
    }
  }
  EXPECT_EQ(outside_nonzero, 0);
  EXPECT_LT(inside_dark, inside / 100);
}

// The renderer draws with any camera model and its mask (the simulator can be the user's own
// camera): a Mei camera whose mask blacks out a strut across the image and one quadrant. Every
// pixel the camera calls invalid stays black; the valid ones see the corridor.
TEST(Renderer, DrawsAnyModelAndItsMask) {
  const World world = load_world("corridor_20m");
  Calibration calib = load_calibration("mei_1280x960");
  const Camera& mei = calib.camera;
  cv::Mat mask(mei.height_px(), mei.width_px(), CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(0, 0, mei.width_px() / 2, mei.height_px() / 2)).setTo(0);
  mask(cv::Rect(mei.width_px() / 2 - 10, 0, 20, mei.height_px())).setTo(0);
  calib.camera = Camera(mei.model(), mei.width_px(), mei.height_px(), mei.annulus(), mask);
  RenderOptions options;
  options.samples_per_pixel = 1;  // one ray through each pixel centre, where validity is decided
  const cv::Mat image = Renderer(world, calib, options).render(pose(0.0, 2.0, 90.0), 3);
  ASSERT_EQ(image.cols, mei.width_px());
  ASSERT_EQ(image.rows, mei.height_px());
  const cv::Mat valid = calib.camera.valid_mask();
  int invalid_lit = 0, valid_dark = 0, valid_count = 0;
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const int v = image.at<unsigned char>(row, col);
      if (!valid.at<unsigned char>(row, col)) {
        invalid_lit += v != 0;
      } else {
        ++valid_count;
        valid_dark += v < 10;
      }
    }
  }
  EXPECT_EQ(invalid_lit, 0);
  EXPECT_GT(valid_count, cv::countNonZero(mei.valid_mask()) / 2);
  EXPECT_LT(valid_dark, valid_count / 100);
  // The masked quadrant is invalid even inside the annulus.
  EXPECT_FALSE(
      calib.camera.unproject(mei.center_px() + Eigen::Vector2d(-200.0, -200.0)).has_value());
  EXPECT_TRUE(calib.camera.unproject(mei.center_px() + Eigen::Vector2d(200.0, 200.0)).has_value());
}

TEST(Renderer, DeterministicPerSeedWithTheConfiguredNoise) {
  const World world = load_world("corridor_20m");
  const Calibration calib = load_calibration("default");
  RenderOptions options;
  options.noise_sigma = 2.0;
  const Renderer renderer(world, calib, options);
  const Pose2 p = pose(0.0, 4.0, 90.0);
  const cv::Mat a = renderer.render(p, 7), b = renderer.render(p, 7), c = renderer.render(p, 8);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  // The difference of two independent noisy images has sigma * sqrt(2) where nothing clips.
  double sum2 = 0;
  int n = 0;
  for (int row = 0; row < a.rows; ++row) {
    for (int col = 0; col < a.cols; ++col) {
      const int va = a.at<unsigned char>(row, col), vc = c.at<unsigned char>(row, col);
      if (va < 10 || va > 245 || (va == 0 && vc == 0)) continue;
      sum2 += (va - vc) * (va - vc);
      ++n;
    }
  }
  ASSERT_GT(n, 100000);
  EXPECT_NEAR(std::sqrt(sum2 / n / 2.0), 2.0, 0.2);
}

TEST(Renderer, AntiAliasingGivesIntermediateBoundaryPixels) {
  const World world = parse_world(kPlainCorridor, "plain.yaml");
  const Calibration calib = load_calibration("default");
  const Pose2 robot = pose(0.0, 0.0, 90.0);
  const Rigid3d cam_from_world =
      (robot.world_from_robot() * calib.mount.robot_from_cam()).inverse();
  const auto count_mixed = [&](int spp) {
    RenderOptions options;
    options.samples_per_pixel = spp;
    const cv::Mat image = Renderer(world, calib, options).render_radiance(robot);
    int mixed = 0, total = 0;
    for (double y = -3.0; y <= 6.0; y += 0.02) {
      const auto p = calib.camera.project(cam_from_world * Eigen::Vector3d(-0.9, y, 0.0));
      if (!p) continue;
      const int col = static_cast<int>(std::lround(p->x())),
                row = static_cast<int>(std::lround(p->y()));
      // Floor and wall levels from pixels 4 px to either side of the boundary, radially.
      const Eigen::Vector2d radial = (*p - calib.camera.center_px()).normalized();
      const auto level = [&](double s) {
        const Eigen::Vector2d q = *p + s * radial;
        return image.at<float>(static_cast<int>(std::lround(q.y())),
                               static_cast<int>(std::lround(q.x())));
      };
      const float a = level(-4.0), b = level(4.0);
      const float v = image.at<float>(row, col);
      const float lo = std::min(a, b), hi = std::max(a, b);
      if (hi - lo < 20) continue;
      ++total;
      if (v > lo + 0.2f * (hi - lo) && v < hi - 0.2f * (hi - lo)) ++mixed;
    }
    EXPECT_GT(total, 100);
    return static_cast<double>(mixed) / std::max(total, 1);
  };
  const double mixed_aa = count_mixed(4);
  const double mixed_point = count_mixed(1);
  EXPECT_GT(mixed_aa, 0.3);
  EXPECT_LT(mixed_point, 0.05);
}

TEST(Renderer, WallsBrighterThanFloorAndPanelsVisible) {
  const World world = load_world("corridor_20m");
  const Calibration calib = load_calibration("default");
  const Pose2 robot = pose(0.0, 1.0, 90.0);
  const Rigid3d cam_from_world =
      (robot.world_from_robot() * calib.mount.robot_from_cam()).inverse();
  const cv::Mat image = Renderer(world, calib).render_radiance(robot);
  const auto value_at = [&](const Eigen::Vector3d& world_point) {
    const auto p = calib.camera.project(cam_from_world * world_point);
    EXPECT_TRUE(p.has_value());
    return p ? bilinear(image, *p) : 0.0f;
  };
  const float floor = value_at({-0.5, 2.0, 0.0});
  const float wall = value_at({-0.9, 2.0, 0.8});
  const float door = value_at({-0.9, 3.45, 0.8});  // the door panel at y 3.0-3.9
  EXPECT_GT(wall, floor + 30.0f);
  EXPECT_LT(door, wall - 30.0f);
}

// The plain corridor with `objects` (YAML lines) added.
World corridor_with(const std::string& objects) {
  return parse_world(std::string(kPlainCorridor) + objects, "objects.yaml");
}

// The radiance where a world point projects, seen from `robot`.
float radiance_at(const cv::Mat& image, const Calibration& calib, const Pose2& robot,
                  const Eigen::Vector3d& world_point) {
  const Rigid3d cam_from_world =
      (robot.world_from_robot() * calib.mount.robot_from_cam()).inverse();
  const auto p = calib.camera.project(cam_from_world * world_point);
  EXPECT_TRUE(p.has_value());
  return p ? bilinear(image, *p) : 0.0f;
}

TEST(Renderer, DrawsCylindersWithTheirTops) {
  const Calibration calib = load_calibration("default");
  const World plain = corridor_with("");
  const World pillar = corridor_with(
      "cylinders:\n  - {center: [0.3, 2.0], radius: 0.2, height: 0.8, albedo: 0.9}\n");
  const Pose2 robot = pose(-0.3, 0.0, 90.0);
  const cv::Mat without = Renderer(plain, calib).render_radiance(robot);
  const cv::Mat with = Renderer(pillar, calib).render_radiance(robot);
  // The pillar's side facing the robot (its nearest point to (-0.3, 0)) and its top disk (below
  // the camera, 1 m above the floor).
  const Eigen::Vector2d c(0.3, 2.0);
  const Eigen::Vector2d facing = c + 0.2 * (Eigen::Vector2d(-0.3, 0.0) - c).normalized();
  for (const Eigen::Vector3d& point :
       {Eigen::Vector3d(facing.x(), facing.y(), 0.6), Eigen::Vector3d(c.x(), c.y(), 0.8)}) {
    SCOPED_TRACE(point.transpose());
    const float a = radiance_at(without, calib, robot, point);
    const float b = radiance_at(with, calib, robot, point);
    EXPECT_GT(std::abs(a - b), 10.0f) << a << " vs " << b;
  }
  // Far from it (the other wall, behind the robot) nothing changed.
  EXPECT_NEAR(radiance_at(without, calib, robot, {-0.9, -2.0, 1.0}),
              radiance_at(with, calib, robot, {-0.9, -2.0, 1.0}), 1.0f);
}

TEST(Renderer, DrawsATableTopAndItsThinLegs) {
  const Calibration calib = load_calibration("default");
  const World plain = corridor_with("");
  const World table = corridor_with(
      "tables:\n  - {center: [0.3, 2.0], size: [0.8, 0.6], height: 0.74, leg_radius: 0.03, "
      "albedo: 0.95}\n");
  const Pose2 robot = pose(-0.4, 0.5, 90.0);
  const cv::Mat without = Renderer(plain, calib).render_radiance(robot);
  const cv::Mat with = Renderer(table, calib).render_radiance(robot);
  const Table& t = table.tables[0];
  // The top's upper face.
  EXPECT_GT(std::abs(radiance_at(with, calib, robot, {0.3, 2.0, 0.74}) -
                     radiance_at(without, calib, robot, {0.3, 2.0, 0.74})),
            10.0f);
  // The nearest leg (centre inset by its radius from the corner), at half its height, on its
  // side facing the robot: a bright, thin thing in front of the darker floor and wall.
  const std::vector<Cylinder> legs = t.legs();
  const Eigen::Vector2d from(-0.4, 0.5);
  const Cylinder* nearest = &legs[0];
  for (const Cylinder& leg : legs) {
    if ((leg.center - from).norm() < (nearest->center - from).norm()) nearest = &leg;
  }
  const Eigen::Vector2d face =
      nearest->center + 0.8 * nearest->radius_m * (from - nearest->center).normalized();
  const float leg_with = radiance_at(with, calib, robot, {face.x(), face.y(), 0.35});
  const float leg_without = radiance_at(without, calib, robot, {face.x(), face.y(), 0.35});
  EXPECT_GT(std::abs(leg_with - leg_without), 10.0f) << leg_with << " vs " << leg_without;
  // A little beside the leg, the floor behind it as without the table: the leg is thin.
  const Eigen::Vector2d beside = nearest->center + Eigen::Vector2d(-0.12, 0.0);
  EXPECT_NEAR(radiance_at(with, calib, robot, {beside.x(), beside.y(), 0.0}),
              radiance_at(without, calib, robot, {beside.x(), beside.y(), 0.0}), 3.0f);
}

TEST(Renderer, DrawsPeopleWhereTheyAreAtTheFramesTime) {
  const Calibration calib = load_calibration("default");
  // One person walking across the corridor 2.5 m ahead: at x = -0.5 at t = 0, x = 0.5 at t = 1.
  const World world = corridor_with(
      "people:\n  - {path: [[-0.5, 2.5], [0.5, 2.5]], speed: 1.0, radius: 0.25, height: 1.7, "
      "albedo: 0.95}\n");
  const World plain = corridor_with("");
  const Renderer renderer(world, calib);
  const Pose2 robot = pose(0.0, 0.0, 90.0);
  const cv::Mat at0 = renderer.render_radiance(robot, 0.0);
  const cv::Mat at1 = renderer.render_radiance(robot, 1.0);
  const cv::Mat empty = Renderer(plain, calib).render_radiance(robot);
  const Eigen::Vector3d left(-0.5, 2.25, 1.0), right(0.5, 2.25, 1.0);  // the person's near side
  EXPECT_GT(std::abs(radiance_at(at0, calib, robot, left) - radiance_at(empty, calib, robot, left)),
            10.0f);
  EXPECT_NEAR(radiance_at(at0, calib, robot, right), radiance_at(empty, calib, robot, right), 1.0f);
  EXPECT_GT(
      std::abs(radiance_at(at1, calib, robot, right) - radiance_at(empty, calib, robot, right)),
      10.0f);
  EXPECT_NEAR(radiance_at(at1, calib, robot, left), radiance_at(empty, calib, robot, left), 1.0f);
  // Deterministic in the time: the same frame twice.
  EXPECT_EQ(cv::norm(at1, renderer.render_radiance(robot, 1.0), cv::NORM_INF), 0.0);
}

TEST(Renderer, RejectsImpossibleOptions) {
  const World world = load_world("corridor_20m");
  const Calibration calib = load_calibration("default");
  RenderOptions options;
  options.samples_per_pixel = 3;
  EXPECT_THROW(Renderer(world, calib, options), InputError);
  options = {};
  options.noise_sigma = -1;
  EXPECT_THROW(Renderer(world, calib, options), InputError);
}

// A camera at or above the ceiling sees nothing the renderer can draw (reliability case D23: a
// ceiling 0.01 m up under a 1 m camera): refused, naming the calibration's field and the world.
TEST(Renderer, RefusesACameraAboveTheCeiling) {
  const World world = load_world("corridor_20m");
  Calibration calib = load_calibration("default");
  calib.mount.height_m = world.ceiling_height_m;
  const std::string msg = omninav::testing::input_error_of([&] { const Renderer r(world, calib); });
  EXPECT_NE(msg.find("mount.height_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("corridor_20m"), std::string::npos) << msg;
  calib.mount.height_m = 0.99 * world.ceiling_height_m;
  EXPECT_NO_THROW(const Renderer r(world, calib));
}

}  // namespace
TEST(Renderer, ExposingTheRadianceIsRendering) {
  // A camera standing still re-exposes one radiance (the ROS simulator does): the same images.
  const World world = load_world("corner");
  const Calibration calib = load_calibration("default");
  RenderOptions options;
  options.blur_sigma_px = 0.8;
  options.jpeg_quality = 90;
  const Renderer renderer(world, calib, options);
  const Pose2 p = pose(0.3, 2.0, 80.0);
  const cv::Mat radiance = renderer.render_radiance(p);
  for (uint64_t seed : {3u, 4u}) {
    EXPECT_EQ(
        cv::norm(renderer.render(p, seed), renderer.expose(radiance.clone(), seed), cv::NORM_INF),
        0.0);
  }
  EXPECT_GT(cv::norm(renderer.expose(radiance.clone(), 3), renderer.expose(radiance.clone(), 4),
                     cv::NORM_INF),
            0.0);
}

}  // namespace omninav::sim

#include "camera/hyperboloid_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "camera/calibration.h"

namespace omninav {
namespace {

const Calibration& default_calib() {
  static const Calibration calib = load_calibration("default");
  return calib;
}
const Annulus& default_annulus() {
  return *default_calib().camera.annulus();
}

HyperboloidModel default_model() {
  return std::get<HyperboloidModel>(default_calib().camera.model());
}

HyperboloidModel distorted_model() {
  HyperboloidModel m = default_model();
  m.k1 = 0.04;
  m.k2 = -0.01;
  return m;
}

// The model behind the default camera's image and annulus.
Camera camera_of(const HyperboloidModel& m) {
  const Camera& d = default_calib().camera;
  return Camera(m, d.width_px(), d.height_px(), d.annulus());
}

// Pixels spread over the whole annulus.
std::vector<Eigen::Vector2d> annulus_pixels(int count, uint32_t seed) {
  const Annulus& a = default_annulus();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(a.inner_px, a.outer_px);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < count; ++i) {
    const double r = radius(rng), t = angle(rng);
    pixels.push_back(a.center_px + r * Eigen::Vector2d(std::cos(t), std::sin(t)));
  }
  return pixels;
}

// Mirror equation in the camera frame (origin at the focus): F < 0 inside either sheet's bowl.
double mirror_implicit(const HyperboloidModel& cam, const Eigen::Vector3d& p) {
  const double zm = p.z() + cam.c_m();  // mirror coordinates: centre of the hyperboloid at 0
  return (p.x() * p.x() + p.y() * p.y()) / (cam.a_m * cam.a_m) - zm * zm / (cam.b_m * cam.b_m) +
         1.0;
}

// Where the lens's line of sight through an (ideal) pixel meets the mirror's upper sheet, found by
// bisection on the mirror equation alone: no use of the papers' Eq. (2).
Eigen::Vector3d mirror_point_by_bisection(const HyperboloidModel& cam, const Eigen::Vector2d& uv) {
  const double c = cam.c_m();
  const Eigen::Vector3d lens(0.0, 0.0, -2.0 * c);
  const Eigen::Vector3d q = Eigen::Vector3d(uv.x(), uv.y(), cam.focal_px).normalized();
  // Start where the line crosses the hyperboloid's centre plane (between the sheets, F > 0) and
  // walk outward until inside the upper sheet (F < 0).
  double lo = c / q.z();
  EXPECT_GT(mirror_implicit(cam, lens + lo * q), 0.0);
  double hi = lo;
  while (mirror_implicit(cam, lens + hi * q) > 0.0) hi *= 1.5;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mirror_implicit(cam, lens + mid * q) > 0.0 ? lo : hi) = mid;
  }
  return lens + 0.5 * (lo + hi) * q;
}

TEST(HyperboloidModel, Eq2MatchesIndependentMirrorIntersection) {
  const HyperboloidModel cam = default_model();
  for (const Eigen::Vector2d& pixel : annulus_pixels(500, 1)) {
    const Eigen::Vector2d uv = pixel - cam.principal_point_px;
    const Eigen::Vector3d mirror = mirror_point_by_bisection(cam, uv);
    ASSERT_GT(mirror.z() + cam.c_m(), cam.b_m - 1e-12) << "not on the upper sheet";
    const auto ray = cam.unproject(pixel);
    ASSERT_TRUE(ray.has_value());
    EXPECT_NEAR(ray->norm(), 1.0, 1e-12);
    EXPECT_LT((*ray - mirror.normalized()).norm(), 1e-9) << "pixel " << pixel.transpose();
  }
}

TEST(HyperboloidModel, RayObeysLawOfReflectionTowardTheLens) {
  // Light travelling toward the focus along -r, reflected at the mirror point, must go to the
  // lens centre: the focal property that makes the camera single-viewpoint.
  const HyperboloidModel cam = default_model();
  const double c = cam.c_m();
  const Eigen::Vector3d lens(0.0, 0.0, -2.0 * c);
  for (const Eigen::Vector2d& pixel : annulus_pixels(200, 2)) {
    const Eigen::Vector3d r = *cam.unproject(pixel);
    const Eigen::Vector3d m = mirror_point_by_bisection(cam, pixel - cam.principal_point_px);
    const double zm = m.z() + c;
    const Eigen::Vector3d normal =
        Eigen::Vector3d(2 * m.x() / (cam.a_m * cam.a_m), 2 * m.y() / (cam.a_m * cam.a_m),
                        -2 * zm / (cam.b_m * cam.b_m))
            .normalized();
    const Eigen::Vector3d incoming = -r;
    const Eigen::Vector3d reflected = incoming - 2.0 * incoming.dot(normal) * normal;
    EXPECT_LT((reflected - (lens - m).normalized()).norm(), 1e-9);
  }
}

TEST(HyperboloidModel, FSqrtVariantOfEq2IsNotOnTheMirror) {
  // One seed text prints f*sqrt(u^2+v^2+f^2) in Eq. (2). That point is off the mirror surface
  // and its ray is wrong by a visible angle; the b*sqrt form used by the camera is exact.
  const HyperboloidModel cam = default_model();
  const double a2 = cam.a_m * cam.a_m, b2 = cam.b_m * cam.b_m, c = cam.c_m(), f = cam.focal_px;
  double worst_angle = 0.0;
  for (const Eigen::Vector2d& pixel : annulus_pixels(200, 3)) {
    const Eigen::Vector2d uv = pixel - cam.principal_point_px;
    const double rho2 = uv.squaredNorm();
    const double s_wrong = a2 * (f * c + f * std::sqrt(rho2 + f * f)) / (a2 * f * f - b2 * rho2);
    const Eigen::Vector3d p_wrong(s_wrong * uv.x(), s_wrong * uv.y(), s_wrong * f - 2 * c);
    EXPECT_GT(std::abs(mirror_implicit(cam, p_wrong)), 1.0);
    const Eigen::Vector3d truth = mirror_point_by_bisection(cam, uv).normalized();
    worst_angle = std::max(worst_angle, std::acos(std::min(1.0, truth.dot(p_wrong.normalized()))));
  }
  EXPECT_GT(worst_angle * 180 / M_PI, 1.0);
}

// Round trips and the Jacobian are the contract of every model (camera_model_contract_test.cc);
// here, that the default calibration's camera has them over its whole annulus: every pixel of the
// annulus has a ray, and every ray between the annulus' elevations a pixel (but where a corner of
// the annulus falls outside the image).
TEST(HyperboloidModel, DefaultCameraCoversItsAnnulus) {
  for (const HyperboloidModel& model : {default_model(), distorted_model()}) {
    const Camera cam = camera_of(model);
    for (const Eigen::Vector2d& pixel : annulus_pixels(2000, 4)) {
      EXPECT_TRUE(cam.unproject(pixel).has_value()) << pixel.transpose();
    }
    const double z_lo = std::sin(model.elevation_at_radius(default_annulus().inner_px));
    const double z_hi = std::sin(model.elevation_at_radius(default_annulus().outer_px));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> z(z_lo + 1e-6, z_hi - 1e-6), az(-M_PI, M_PI);
    int projected = 0;
    for (int i = 0; i < 2000; ++i) {
      const double zz = z(rng), a = az(rng), h = std::sqrt(1 - zz * zz);
      projected += cam.project(Eigen::Vector3d(h * std::cos(a), h * std::sin(a), zz)).has_value();
    }
    EXPECT_GT(projected, 1900);
  }
}

TEST(HyperboloidModel, ValidityAtTheAnnulusEdges) {
  const HyperboloidModel model = default_model();
  const Camera cam = camera_of(model);
  const Annulus& annulus = default_annulus();
  const Eigen::Vector2d dir = Eigen::Vector2d(1.0, 0.5).normalized();
  const auto at = [&](double r) { return annulus.center_px + r * dir; };
  EXPECT_FALSE(cam.unproject(at(annulus.inner_px - 1e-6)).has_value());
  EXPECT_TRUE(cam.unproject(at(annulus.inner_px + 1e-6)).has_value());
  EXPECT_TRUE(cam.unproject(at(annulus.outer_px - 1e-6)).has_value());
  EXPECT_FALSE(cam.unproject(at(annulus.outer_px + 1e-6)).has_value());
  EXPECT_FALSE(cam.unproject(annulus.center_px).has_value());
  EXPECT_FALSE(cam.unproject({-5.0, 10.0}).has_value());

  // Rays just inside / outside the field of view that the annulus implies.
  const Eigen::Vector3d ray_in = *cam.unproject(at(annulus.outer_px - 1e-3));
  const Eigen::Vector3d ray_inner = *cam.unproject(at(annulus.inner_px + 1e-3));
  EXPECT_TRUE(cam.project(ray_in).has_value());
  EXPECT_TRUE(cam.project(ray_inner).has_value());
  const auto tilt = [](const Eigen::Vector3d& r, double dz) {
    Eigen::Vector3d t = r;
    t.z() += dz;
    return t.normalized();
  };
  EXPECT_FALSE(cam.project(tilt(ray_in, 0.01)).has_value());      // above the outer edge
  EXPECT_FALSE(cam.project(tilt(ray_inner, -0.01)).has_value());  // below the inner edge
  EXPECT_FALSE(cam.project({0.0, 0.0, 1.0}).has_value());         // straight up: no mirror
  EXPECT_FALSE(cam.project({0.0, 0.0, -1.0}).has_value());        // the camera's own lens
  EXPECT_FALSE(cam.project(Eigen::Vector3d::Zero()).has_value());
  // Beyond the asymptote (z/|r| >= b/c) the ray never meets the mirror.
  const double zmax = model.b_m / model.c_m();
  EXPECT_FALSE(cam.project({std::sqrt(1 - zmax * zmax), 0.0, zmax + 1e-9}).has_value());
}

TEST(HyperboloidModel, DefaultCalibrationSeesCorridorFloorWallBoundary) {
  // From the centre of a 1.8 m corridor, the floor-wall boundary lines (0.9 m to each side, on
  // the floor) are in view from beside the robot to 20 m away, in every direction along them.
  const Calibration calib = load_calibration("default");
  const double h = calib.mount.height_m;
  for (double along = -20.0; along <= 20.0; along += 0.25) {
    for (double side : {-0.9, 0.9}) {
      for (double yaw_deg : {0.0, 37.0, 90.0}) {
        const double yaw = yaw_deg * M_PI / 180;
        const Eigen::Vector3d p(std::cos(yaw) * along - std::sin(yaw) * side,
                                std::sin(yaw) * along + std::cos(yaw) * side, -h);
        EXPECT_TRUE(calib.camera.project(p).has_value()) << along << " " << side;
      }
    }
  }
}

TEST(HyperboloidModel, FindProblemRejectsImpossibleParameters) {
  HyperboloidModel cam = default_model();
  const double outer = default_annulus().outer_px;
  EXPECT_FALSE(cam.find_problem(outer).has_value());
  const double beyond = cam.a_m * cam.focal_px / cam.b_m + 1.0;  // beyond the asymptote
  ASSERT_TRUE(cam.find_problem(beyond).has_value());
  EXPECT_EQ(cam.find_problem(beyond)->field, "valid_radius_px");
  cam.k1 = -2.0;  // folds over inside the annulus
  ASSERT_TRUE(cam.find_problem(outer).has_value());
  EXPECT_EQ(cam.find_problem(outer)->field, "distortion");
  cam = default_model();
  cam.focal_px = -1.0;
  ASSERT_TRUE(cam.find_problem(outer).has_value());
  EXPECT_EQ(cam.find_problem(outer)->field, "focal_px");
}

}  // namespace
}  // namespace omninav

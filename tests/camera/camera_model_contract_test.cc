// The contract every camera model keeps (camera/camera.h, "Adding a camera model"), one typed test
// over all the models: pixel -> ray -> pixel and ray -> pixel -> ray round trips over the model's
// domain, no pixel or ray outside it (the model's own unproject / project, and Camera's valid
// region), and the analytic Jacobian against central differences. For the models written on the
// scalar type, also: project_with is project (on doubles bit for bit), and its ceres::Jet
// derivatives are the analytic Jacobian and the parameters' finite differences (what the
// calibration's cost functions rely on).
//
// Each case says where its model's domain is from the formulas, computed here (an asymptote, a
// distortion's turning point, a sphere's cap, a polynomial's turning point), with a band around
// each edge left undecided.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "camera/calibration.h"
#include "camera/camera.h"
#include "camera/foreign_calibration.h"
#include "support/test_util.h"

namespace omninav {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Whether a pixel or a unit ray is in the model's domain: true or false when the formulas say so
// by a margin, nullopt within a band around an edge.
template <typename X>
using Verdict = std::function<std::optional<bool>(const X&)>;

std::optional<bool> below(double value, double edge, double band) {
  if (std::abs(value - edge) < band) return std::nullopt;
  return value < edge;
}

template <typename Model>
struct ContractCase {
  std::string name;
  Model model;
  int width_px = 0;
  int height_px = 0;
  Verdict<Eigen::Vector2d> pixel_in_domain;
  Verdict<Eigen::Vector3d> ray_in_domain;
  int min_outside_px = 0;  // of the image's pixels, at least this many are outside the domain
};

// The first r in (0, limit) at which `slope(r)` stops being positive (a scan), or +infinity.
double first_turn(const std::function<double(double)>& slope, double limit, double step) {
  for (double r = step; r < limit; r += step) {
    if (!(slope(r) > 0.0)) return r;
  }
  return kInfinity;
}

// ================================================================================================
// The cases
// ================================================================================================

// the papers' Eq. (1-2): the domain ends at the asymptote, ideal radius a f / b (elevation atan(b /
// a)), or nearer where the radial distortion turns over.
ContractCase<HyperboloidModel> hyperboloid_case(const std::string& name, const HyperboloidModel& m,
                                                int width_px, int height_px,
                                                int min_outside_px = 0) {
  const double f = m.focal_px, a = m.a_m, b = m.b_m, c = std::hypot(a, b);
  const double asymptote = a * f / b;
  const double fold = first_turn(
      [&](double rho) {
        const double q = rho * rho / (f * f);
        return 1.0 + 3.0 * m.k1 * q + 5.0 * m.k2 * q * q;
      },
      asymptote, 0.01);
  const double ideal_edge = std::min(asymptote, fold);
  const double q_edge = ideal_edge * ideal_edge / (f * f);
  const double observed_edge = ideal_edge * (1.0 + m.k1 * q_edge + m.k2 * q_edge * q_edge);
  double edge_elevation = std::atan2(b, a);
  if (fold < asymptote) {
    const double rho = fold;
    const double s =
        a * a * (f * c + b * std::sqrt(rho * rho + f * f)) / (a * a * f * f - b * b * rho * rho);
    edge_elevation = std::atan2(s * f - 2.0 * c, s * rho);
  }
  const Eigen::Vector2d pp = m.principal_point_px;
  return {name,
          m,
          width_px,
          height_px,
          [=](const Eigen::Vector2d& p) { return below((p - pp).norm(), observed_edge, 1.0); },
          [=](const Eigen::Vector3d& r) {
            return below(std::atan2(r.z(), r.head<2>().norm()), edge_elevation, 2e-3);
          },
          min_outside_px};
}

std::vector<ContractCase<HyperboloidModel>> hyperboloid_cases() {
  const HyperboloidModel standard =
      std::get<HyperboloidModel>(load_calibration("default").camera.model());
  HyperboloidModel distorted = standard;
  distorted.k1 = 0.04;
  distorted.k2 = -0.01;
  HyperboloidModel folding;  // folds at rho = 581 px (387 px observed), inside the asymptote
  folding.k1 = -0.2;
  HyperboloidModel narrow;  // the asymptote (228 px) inside the image
  narrow.a_m = 0.021;
  narrow.b_m = 0.035;
  narrow.focal_px = 380.0;
  narrow.principal_point_px = {512.3, 377.9};
  return {hyperboloid_case("default", standard, 800, 800),
          hyperboloid_case("distorted", distorted, 800, 800),
          hyperboloid_case("folding", folding, 800, 800, 100000),
          hyperboloid_case("narrow", narrow, 1024, 768, 500000)};
}

MeiModel mei(double xi, double fx, double fy, double skew, double cx, double cy, double k1 = 0.0,
             double k2 = 0.0, double p1 = 0.0, double p2 = 0.0) {
  const double params[MeiModel::kNumParams] = {xi, fx, fy, skew, cx, cy, k1, k2, p1, p2};
  return MeiModel::from_params(params);
}

// Mei and Rives as OpenCV defines it (camera/mei_model.h): the ray's sphere point must be on the
// one-to-one side, Zs > -min(xi, 1/xi); for xi > 1 the lift to the sphere needs an undistorted
// radius below 1 / sqrt(xi^2 - 1); and the distortion must not fold. Without tangential terms the
// fold is where the radial map r (1 + k1 r^2 + k2 r^4) turns over; with them the case gives a
// plane radius `one_to_one_radius` below which the distortion is known one-to-one (and says
// nothing beyond).
ContractCase<MeiModel> mei_case(const std::string& name, const MeiModel& m, int width_px,
                                int height_px, double one_to_one_radius = kInfinity,
                                int min_outside_px = 0) {
  const bool radial_only = m.p1 == 0.0 && m.p2 == 0.0;
  const auto radial = [m](double r) { return r * (1.0 + m.k1 * r * r + m.k2 * r * r * r * r); };
  const double fold =
      radial_only
          ? first_turn(
                [&](double r) { return 1.0 + 3.0 * m.k1 * r * r + 5.0 * m.k2 * r * r * r * r; },
                100.0, 1e-4)
          : kInfinity;
  const double lift_edge = m.xi > 1.0 ? 1.0 / std::sqrt(m.xi * m.xi - 1.0) : kInfinity;
  const double sphere_edge = -std::min(m.xi, 1.0 / m.xi);
  const auto pixel_verdict = [=](const Eigen::Vector2d& p) -> std::optional<bool> {
    const double yd = (p.y() - m.cy) / m.fy;
    const double xd = (p.x() - m.cx - m.skew * yd) / m.fx;
    const double rd = std::hypot(xd, yd);
    const double px = 1.0 / std::min(m.fx, m.fy);  // a pixel on the normalised plane
    if (!radial_only) {
      if (rd < 0.5 * std::min(one_to_one_radius, lift_edge)) return true;
      return std::nullopt;
    }
    // Beyond the radial map's peak no point has this pixel (a band of 2 px: the inverse is
    // ill-conditioned at the peak).
    if (std::isfinite(fold) && rd > radial(fold) + 2.0 * px) return false;
    if (std::isfinite(fold) && !(rd < radial(fold) - 2.0 * px)) return std::nullopt;
    if (!std::isfinite(lift_edge)) return true;
    // The undistorted radius, by bisection on the increasing part of the radial map.
    double lo = 0.0, hi = std::isfinite(fold) ? fold : 1e3;
    for (int i = 0; i < 64; ++i) (radial(0.5 * (lo + hi)) < rd ? lo : hi) = 0.5 * (lo + hi);
    return below(0.5 * (lo + hi), lift_edge, px);
  };
  const auto ray_verdict = [=](const Eigen::Vector3d& r) -> std::optional<bool> {
    const double zs = -r.z();  // OpenCV's sphere point
    const std::optional<bool> side = below(-zs, -sphere_edge, 1e-3);
    if (!side || !*side) return side;
    const double plane_radius = r.head<2>().norm() / (zs + m.xi);
    if (!radial_only) {
      if (plane_radius < one_to_one_radius) return true;
      return std::nullopt;
    }
    if (!std::isfinite(fold)) return true;
    return below(plane_radius, fold, 1e-3 * fold);
  };
  return {name, m, width_px, height_px, pixel_verdict, ray_verdict, min_outside_px};
}

std::vector<ContractCase<MeiModel>> mei_cases() {
  // xi < 1, xi ~ 1 and xi > 1, each plain and with distortion and skew (as the OpenCV comparisons
  // of camera_models_test.cc: their distortion is one-to-one out to plane radius 2); a xi > 1 and
  // a strong distortion whose domain ends inside the image; a fold with tangential terms.
  return {
      mei_case("xi0.6", mei(0.6, 290.0, 290.0, 0.0, 320.0, 240.0), 640, 480),
      mei_case("xi0.6_distorted_skew",
               mei(0.6, 290.0, 296.0, 1.5, 322.4, 238.1, -0.08, 0.01, 0.0015, -0.001), 640, 480,
               2.0),
      mei_case("xi0.999_distorted_skew",
               mei(0.999, 250.0, 252.0, 0.7, 318.0, 243.0, -0.05, 0.004, -0.0008, 0.0012), 640, 480,
               2.0),
      mei_case("xi1", mei(1.0, 260.0, 260.0, 0.0, 320.0, 240.0), 640, 480),
      mei_case("xi1.001_distorted_skew",
               mei(1.001, 255.0, 251.0, -0.9, 321.0, 236.5, -0.06, 0.008, 0.001, 0.0005), 640, 480,
               2.0),
      mei_case("xi1.6", mei(1.6, 420.0, 420.0, 0.0, 320.0, 240.0), 640, 480),
      mei_case("xi1.6_distorted_skew",
               mei(1.6, 420.0, 415.0, 2.0, 317.0, 244.0, -0.3, 0.1, 0.002, -0.003), 640, 480, 2.0),
      // Pixels beyond gamma / sqrt(xi^2 - 1) = 134 px from the centre have no ray.
      mei_case("xi1.5_edge_in_image", mei(1.5, 150.0, 150.0, 0.0, 160.0, 120.0), 320, 240,
               kInfinity, 1),
      // k1 = -0.3: the distorted radius r (1 - 0.3 r^2) peaks at r = 1/sqrt(0.9), 140.5 px.
      mei_case("k1-0.3_fold_in_image", mei(0.8, 200.0, 200.0, 0.0, 160.0, 120.0, -0.3), 320, 240,
               kInfinity, 10000),
      mei_case("xi1.2_fold_tangential",
               mei(1.2, 200.0, 200.0, 0.0, 160.0, 120.0, -0.25, 0.0, 0.002, 0.001), 320, 240, 0.8),
  };
}

// Scaramuzza's model as OCamCalib defines it (camera/ocam_model.h): radii in the affine-corrected
// plane up to where the elevation atan2(ss(r), r) stops rising, at most the image's farthest
// corner; rays below the elevation reached there.
ContractCase<OcamModel> ocam_case(const std::string& name, const OcamModel& m, int width_px,
                                  int height_px, int min_outside_px = 0) {
  const auto ss = [m](double r) {
    double value = 0.0;
    for (size_t i = m.ss.size(); i-- > 0;) value = value * r + m.ss[i];
    return value;
  };
  const double invdet = 1.0 / (m.c - m.d * m.e);
  const auto radius = [=](const Eigen::Vector2d& p) {
    const double row = p.y() - m.xc_row, col = p.x() - m.yc_col;
    return std::hypot(invdet * (row - m.d * col), invdet * (-m.e * row + m.c * col));
  };
  double far = 0.0;
  for (const double row : {-0.5, height_px - 0.5}) {
    for (const double col : {-0.5, width_px - 0.5}) far = std::max(far, radius({col, row}));
  }
  const double step = 0.01;
  const double turn = first_turn(
      [&](double r) { return std::atan2(ss(r + step), r + step) - std::atan2(ss(r), r); }, far,
      step);
  const double edge = std::min(turn, far);
  const double top = std::atan2(ss(edge), edge);
  return {name,
          m,
          width_px,
          height_px,
          [=](const Eigen::Vector2d& p) { return below(radius(p), edge, 1.0); },
          [=](const Eigen::Vector3d& r) {
            return below(std::atan2(r.z(), r.head<2>().norm()), top, 2e-3);
          },
          min_outside_px};
}

std::vector<ContractCase<OcamModel>> ocam_cases() {
  const OcamFile sample =
      read_ocam_file(std::string(OMNINAV_SOURCE_DIR) + "/tests/data/ocam/calib_results.txt");
  // ss(r) = -200 + 0.004 r^2 - 1.2e-8 r^4 turns over at r = 378 px, inside the image.
  OcamModel turning;
  turning.ss = {-200.0, 0.0, 0.004, 0.0, -1.2e-8};
  turning.xc_row = 300.0;
  turning.yc_col = 400.0;
  turning.set_domain(800, 600);
  return {ocam_case("toolbox_sample", sample.model, sample.image.width_px, sample.image.height_px),
          ocam_case("turning_polynomial", turning, 800, 600, 10000)};
}

template <typename Model>
const std::vector<ContractCase<Model>>& contract_cases();
template <>
const std::vector<ContractCase<HyperboloidModel>>& contract_cases() {
  static const auto cases = hyperboloid_cases();
  return cases;
}
template <>
const std::vector<ContractCase<MeiModel>>& contract_cases() {
  static const auto cases = mei_cases();
  return cases;
}
template <>
const std::vector<ContractCase<OcamModel>>& contract_cases() {
  static const auto cases = ocam_cases();
  return cases;
}

// Pixels over the image and half again on each side (where most models' domains end).
std::vector<Eigen::Vector2d> sample_pixels(int width_px, int height_px, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> col(-0.5 * width_px, 1.5 * width_px),
      row(-0.5 * height_px, 1.5 * height_px);
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < count; ++i) pixels.emplace_back(col(rng), row(rng));
  return pixels;
}

// `count` unit rays the case's verdict puts in the domain.
template <typename Model>
std::vector<Eigen::Vector3d> rays_in_domain(const ContractCase<Model>& c, int count,
                                            uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> rays;
  for (int tries = 0; static_cast<int>(rays.size()) < count && tries < 1000000; ++tries) {
    const Eigen::Vector3d ray = testing::random_unit(rng);
    if (c.ray_in_domain(ray).value_or(false)) rays.push_back(ray);
  }
  EXPECT_EQ(static_cast<int>(rays.size()), count);
  return rays;
}

double angle_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// ================================================================================================
// Every model
// ================================================================================================

template <typename Model>
class CameraModelContract : public ::testing::Test {};
using AllModels = ::testing::Types<HyperboloidModel, MeiModel, OcamModel>;
TYPED_TEST_SUITE(CameraModelContract, AllModels);

TYPED_TEST(CameraModelContract, PixelRayPixelOverTheDomainNothingOutside) {
  for (const ContractCase<TypeParam>& c : contract_cases<TypeParam>()) {
    SCOPED_TRACE(c.name);
    int inside = 0, outside = 0;
    double worst_px = 0.0;
    for (const Eigen::Vector2d& pixel : sample_pixels(c.width_px, c.height_px, 4000, 1)) {
      const std::optional<bool> verdict = c.pixel_in_domain(pixel);
      if (!verdict) continue;
      const auto ray = c.model.unproject(pixel);
      if (!*verdict) {
        EXPECT_FALSE(ray.has_value()) << pixel.transpose();
        ++outside;
        continue;
      }
      ++inside;
      ASSERT_TRUE(ray.has_value()) << pixel.transpose();
      EXPECT_NEAR(ray->norm(), 1.0, 1e-12);
      const auto back = c.model.project(*ray);
      ASSERT_TRUE(back.has_value()) << pixel.transpose();
      worst_px = std::max(worst_px, (*back - pixel).norm());
    }
    std::printf(
        "[ measured ] %s: %d pixels in the domain, %d outside; max |project(unproject(p)) "
        "- p| = %.3g px\n",
        c.name.c_str(), inside, outside, worst_px);
    EXPECT_GT(inside, 100);
    EXPECT_LT(worst_px, 1e-9);
  }
}

TYPED_TEST(CameraModelContract, RayPixelRayAtAnyScaleNothingOutside) {
  for (const ContractCase<TypeParam>& c : contract_cases<TypeParam>()) {
    SCOPED_TRACE(c.name);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> log_scale(std::log(0.01), std::log(100.0));
    int inside = 0, outside = 0;
    double worst_rad = 0.0, worst_scale = 0.0;
    for (int i = 0; i < 4000; ++i) {
      const Eigen::Vector3d ray = testing::random_unit(rng);
      const double scale = std::exp(log_scale(rng));
      const std::optional<bool> verdict = c.ray_in_domain(ray);
      if (!verdict) continue;
      const auto pixel = c.model.project(scale * ray);
      if (!*verdict) {
        EXPECT_FALSE(pixel.has_value()) << ray.transpose();
        ++outside;
        continue;
      }
      ++inside;
      ASSERT_TRUE(pixel.has_value()) << ray.transpose();
      // Any positive multiple of the ray is the same point (to rounding, relative to the pixel's
      // distance from the centre: rays near a domain's edge land far outside the image).
      const auto unit = c.model.project(ray);
      ASSERT_TRUE(unit.has_value());
      worst_scale = std::max(
          worst_scale, (*unit - *pixel).norm() / (1.0 + (*unit - c.model.center_px()).norm()));
      const auto back = c.model.unproject(*pixel);
      ASSERT_TRUE(back.has_value()) << ray.transpose() << " -> " << pixel->transpose();
      worst_rad = std::max(worst_rad, angle_rad(*back, ray));
    }
    std::printf(
        "[ measured ] %s: %d rays in the domain, %d outside; max angle(unproject("
        "project(r)), r) = %.3g rad\n",
        c.name.c_str(), inside, outside, worst_rad);
    EXPECT_GT(inside, 500);
    EXPECT_LT(worst_rad, 1e-9);
    EXPECT_LT(worst_scale, 1e-12);
    EXPECT_FALSE(c.model.project(Eigen::Vector3d::Zero()).has_value());
  }
}

using ProjectFn = std::function<std::optional<Eigen::Vector2d>(const Eigen::Vector3d&,
                                                               Eigen::Matrix<double, 2, 3>*)>;

// max |J - J_fd| / max |J| over the given points (J must come back finite from a NaN start).
double jacobian_error(const ProjectFn& project, const std::vector<Eigen::Vector3d>& points) {
  double worst = 0.0;
  const double h = 1e-6;
  for (const Eigen::Vector3d& p : points) {
    Eigen::Matrix<double, 2, 3> J;
    J.setConstant(std::nan(""));
    EXPECT_TRUE(project(p, &J).has_value()) << p.transpose();
    EXPECT_TRUE(J.allFinite()) << p.transpose() << "\n" << J;
    Eigen::Matrix<double, 2, 3> fd;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d step = h * p.norm() * Eigen::Vector3d::Unit(k);
      const auto plus = project(p + step, nullptr);
      const auto minus = project(p - step, nullptr);
      EXPECT_TRUE(plus && minus) << p.transpose();
      if (!plus || !minus) return 1e9;
      fd.col(k) = (*plus - *minus) / (2.0 * step.norm());
    }
    worst = std::max(worst, (J - fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff());
  }
  return worst;
}

TYPED_TEST(CameraModelContract, JacobianMatchesCentralDifferences) {
  for (const ContractCase<TypeParam>& c : contract_cases<TypeParam>()) {
    SCOPED_TRACE(c.name);
    std::vector<Eigen::Vector3d> points = rays_in_domain(c, 300, 3);
    for (size_t i = 0; i < points.size(); ++i) points[i] *= 0.5 + 0.01 * static_cast<double>(i);
    // The axis, straight down: the centre pixel, smooth in the point although the ray's azimuth
    // is undefined there.
    const Eigen::Vector3d down(0.0, 0.0, -1.0);
    ASSERT_TRUE(c.ray_in_domain(down).value_or(false));
    points.push_back(1.5 * down);
    const double err =
        jacobian_error([&](const Eigen::Vector3d& p,
                           Eigen::Matrix<double, 2, 3>* J) { return c.model.project(p, J); },
                       points);
    std::printf("[ measured ] %s Jacobian vs central differences: %.3g (relative)\n",
                c.name.c_str(), err);
    EXPECT_LT(err, 1e-6);
  }
}

TYPED_TEST(CameraModelContract, CameraValidRegionIsTheDomain) {
  for (const ContractCase<TypeParam>& c : contract_cases<TypeParam>()) {
    SCOPED_TRACE(c.name);
    const Camera camera(c.model, c.width_px, c.height_px);
    const cv::Mat valid = camera.valid_mask();
    ASSERT_EQ(valid.cols, c.width_px);
    ASSERT_EQ(valid.rows, c.height_px);
    int wrong = 0, outside = 0;
    for (int row = 0; row < valid.rows; ++row) {
      for (int col = 0; col < valid.cols; ++col) {
        const bool is_valid = valid.at<unsigned char>(row, col) != 0;
        outside += !is_valid;
        const Eigen::Vector2d pixel(col, row);
        const std::optional<bool> verdict = c.pixel_in_domain(pixel);
        if (verdict && *verdict != is_valid && ++wrong < 5) {
          ADD_FAILURE() << "pixel (" << col << ", " << row << ") valid " << is_valid;
        }
        if (verdict && !*verdict) {
          EXPECT_FALSE(camera.unproject(pixel).has_value());
        }
      }
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GE(outside, c.min_outside_px);
    EXPECT_LT(outside, c.width_px * c.height_px);
    // No ray outside the domain has a pixel of the camera either.
    std::mt19937 rng(4);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d ray = testing::random_unit(rng);
      if (!c.ray_in_domain(ray).value_or(true)) {
        EXPECT_FALSE(camera.project(ray).has_value()) << ray.transpose();
      }
    }
  }
}

// ================================================================================================
// The models written on the scalar type
// ================================================================================================

template <typename Model>
class ScalarTemplatedModel : public ::testing::Test {};
using ScalarTemplatedModels = ::testing::Types<HyperboloidModel, MeiModel>;
TYPED_TEST_SUITE(ScalarTemplatedModel, ScalarTemplatedModels);

TYPED_TEST(ScalarTemplatedModel, ProjectWithIsProjectOnDoublesAndJets) {
  using Jet3 = ceres::Jet<double, 3>;
  for (const ContractCase<TypeParam>& c : contract_cases<TypeParam>()) {
    SCOPED_TRACE(c.name);
    const auto params = c.model.params();
    EXPECT_EQ(TypeParam::from_params(params.data()).params(), params);
    std::array<Jet3, TypeParam::kNumParams> jet_params;
    for (int i = 0; i < TypeParam::kNumParams; ++i) jet_params[i] = Jet3(params[i]);
    std::mt19937 rng(5);
    double worst_value = 0.0, worst_derivative = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d point = 2.0 * testing::random_unit(rng);
      Eigen::Matrix<double, 2, 3> J, J_with;
      const auto pixel = c.model.project(point, &J);
      const auto pixel_with = TypeParam::project_with(params.data(), point, &J_with);
      ASSERT_EQ(pixel.has_value(), pixel_with.has_value()) << point.transpose();
      const Eigen::Matrix<Jet3, 3, 1> jet_point(Jet3(point.x(), 0), Jet3(point.y(), 1),
                                                Jet3(point.z(), 2));
      const auto jet_pixel = TypeParam::project_with(jet_params.data(), jet_point);
      ASSERT_EQ(pixel.has_value(), jet_pixel.has_value()) << point.transpose();
      if (!pixel) continue;
      EXPECT_EQ(*pixel, *pixel_with);
      EXPECT_EQ(J, J_with);
      // Jets round differently from Eigen's vectorised doubles: relative to the pixel's distance
      // from the centre (rays near a domain's edge land far outside the image, where cancellation,
      // e.g. in Mei's Zs + xi, amplifies the rounding).
      const double scale = 1.0 + (*pixel - c.model.center_px()).norm();
      for (int r = 0; r < 2; ++r) {
        worst_value = std::max(worst_value, std::abs((*jet_pixel)(r).a - (*pixel)(r)) / scale);
        worst_derivative =
            std::max(worst_derivative,
                     ((*jet_pixel)(r).v.transpose() - J.row(r)).norm() / J.cwiseAbs().maxCoeff());
      }
    }
    std::printf(
        "[ measured ] %s: project_with on jets vs project, value %.3g, Jacobian %.3g "
        "(relative)\n",
        c.name.c_str(), worst_value, worst_derivative);
    EXPECT_LT(worst_value, 1e-11);
    EXPECT_LT(worst_derivative, 1e-11);
  }
}

TYPED_TEST(ScalarTemplatedModel, ParameterDerivativesMatchFiniteDifferences) {
  constexpr int kN = TypeParam::kNumParams;
  using Jet = ceres::Jet<double, kN>;
  for (const ContractCase<TypeParam>& c : contract_cases<TypeParam>()) {
    SCOPED_TRACE(c.name);
    const auto params = c.model.params();
    std::array<Jet, kN> jet_params;
    for (int i = 0; i < kN; ++i) jet_params[i] = Jet(params[i], i);
    double worst = 0.0;
    for (const Eigen::Vector3d& ray : rays_in_domain(c, 50, 6)) {
      const auto jet_pixel =
          TypeParam::project_with(jet_params.data(), Eigen::Matrix<Jet, 3, 1>(ray.cast<Jet>()));
      ASSERT_TRUE(jet_pixel.has_value());
      for (int k = 0; k < kN; ++k) {
        const double h = 1e-6 * std::max(1.0, std::abs(params[k]));
        auto plus = params, minus = params;
        plus[k] += h;
        minus[k] -= h;
        const auto p_plus = TypeParam::from_params(plus.data()).project(ray);
        const auto p_minus = TypeParam::from_params(minus.data()).project(ray);
        ASSERT_TRUE(p_plus && p_minus) << "parameter " << k;
        const Eigen::Vector2d fd = (*p_plus - *p_minus) / (2.0 * h);
        const Eigen::Vector2d ad((*jet_pixel)(0).v(k), (*jet_pixel)(1).v(k));
        worst = std::max(worst, (ad - fd).norm() / (1.0 + ad.norm()));
      }
    }
    std::printf("[ measured ] %s parameter derivatives vs central differences: %.3g\n",
                c.name.c_str(), worst);
    EXPECT_LT(worst, 1e-5);
  }
}

}  // namespace
}  // namespace omninav

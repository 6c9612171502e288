// The camera models against independent references: the Mei model against OpenCV's own
// cv::omnidir, the OCam model against a re-implementation of OCamCalib's C functions on the
// toolbox's sample file, the hyperboloid against the Mei model through the mirror's focal
// distance and latus rectum; and Camera's valid region against the annulus and the mask. The
// contract every model keeps (round trips, Jacobians, nothing outside the domain) is
// camera_model_contract_test.cc.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "camera/foreign_calibration.h"
#include "support/test_util.h"

namespace omninav {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegPerRad;
}

// ================================================================================================
// Mei vs OpenCV's cv::omnidir
// ================================================================================================

MeiModel mei(double xi, double fx, double fy, double skew, double cx, double cy, double k1 = 0.0,
             double k2 = 0.0, double p1 = 0.0, double p2 = 0.0) {
  MeiModel m;
  m.xi = xi;
  m.fx = fx;
  m.fy = fy;
  m.skew = skew;
  m.cx = cx;
  m.cy = cy;
  m.k1 = k1;
  m.k2 = k2;
  m.p1 = p1;
  m.p2 = p2;
  return m;
}

struct MeiCase {
  std::string name;
  MeiModel model;
};

// xi < 1, xi ~ 1 and xi > 1, each plain and with distortion and skew (the distortion monotonic
// over the sampled radii, as a calibration's is over its image).
std::vector<MeiCase> mei_cases() {
  return {
      {"xi0.6", mei(0.6, 290.0, 290.0, 0.0, 320.0, 240.0)},
      {"xi0.6_distorted_skew",
       mei(0.6, 290.0, 296.0, 1.5, 322.4, 238.1, -0.08, 0.01, 0.0015, -0.001)},
      {"xi0.999_distorted_skew",
       mei(0.999, 250.0, 252.0, 0.7, 318.0, 243.0, -0.05, 0.004, -0.0008, 0.0012)},
      {"xi1", mei(1.0, 260.0, 260.0, 0.0, 320.0, 240.0)},
      {"xi1.001_distorted_skew",
       mei(1.001, 255.0, 251.0, -0.9, 321.0, 236.5, -0.06, 0.008, 0.001, 0.0005)},
      {"xi1.6", mei(1.6, 420.0, 420.0, 0.0, 320.0, 240.0)},
      {"xi1.6_distorted_skew", mei(1.6, 420.0, 415.0, 2.0, 317.0, 244.0, -0.3, 0.1, 0.002, -0.003)},
  };
}

cv::Matx33d opencv_k(const MeiModel& m) {
  return {m.fx, m.skew, m.cx, 0.0, m.fy, m.cy, 0.0, 0.0, 1.0};
}
cv::Vec4d opencv_d(const MeiModel& m) {
  return {m.k1, m.k2, m.p1, m.p2};
}

// cv::omnidir::projectPoints (rvec = tvec = 0) of rays given in our frame.
std::vector<Eigen::Vector2d> opencv_project(const MeiModel& m,
                                            const std::vector<Eigen::Vector3d>& rays) {
  cv::Mat object(static_cast<int>(rays.size()), 1, CV_64FC3);
  for (size_t i = 0; i < rays.size(); ++i) {
    // Our ray (x, y, z) is OpenCV's (x, y, -z).
    object.at<cv::Vec3d>(static_cast<int>(i)) = cv::Vec3d(rays[i].x(), rays[i].y(), -rays[i].z());
  }
  cv::Mat image;
  cv::omnidir::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), opencv_k(m),
                             m.xi, opencv_d(m));
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < rays.size(); ++i) {
    const cv::Vec2d p = image.at<cv::Vec2d>(static_cast<int>(i));
    out.emplace_back(p[0], p[1]);
  }
  return out;
}

// cv::omnidir::undistortPoints (R = I). OpenCV 4.6 returns the sphere point's perspective
// image (Xs.x / Xs.z, Xs.y / Xs.z) (not the point on Mei's plane, Xs / (Xs.z + xi)), and NaN where
// the lift to the sphere has no solution.
std::vector<Eigen::Vector2d> opencv_undistort(const MeiModel& m,
                                              const std::vector<Eigen::Vector2d>& pixels) {
  cv::Mat distorted(static_cast<int>(pixels.size()), 1, CV_64FC2);
  for (size_t i = 0; i < pixels.size(); ++i) {
    distorted.at<cv::Vec2d>(static_cast<int>(i)) = cv::Vec2d(pixels[i].x(), pixels[i].y());
  }
  cv::Mat undistorted;
  cv::omnidir::undistortPoints(distorted, undistorted, opencv_k(m), opencv_d(m),
                               cv::Matx<double, 1, 1>(m.xi), cv::Matx33d::eye());
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const cv::Vec2d p = undistorted.at<cv::Vec2d>(static_cast<int>(i));
    out.emplace_back(p[0], p[1]);
  }
  return out;
}

// OpenCV's distortion written out here (Mei's model as OpenCV documents it), to tell whether
// OpenCV's 20 fixed-point iterations of undistortPoints converged for a pixel.
Eigen::Vector2d reference_distort(const MeiModel& m, const Eigen::Vector2d& xu) {
  const double x = xu.x(), y = xu.y(), r2 = x * x + y * y;
  const double radial = 1.0 + m.k1 * r2 + m.k2 * r2 * r2;
  return {x * radial + 2.0 * m.p1 * x * y + m.p2 * (r2 + 2.0 * x * x),
          y * radial + m.p1 * (r2 + 2.0 * y * y) + 2.0 * m.p2 * x * y};
}
Eigen::Vector2d reference_normalised(const MeiModel& m, const Eigen::Vector2d& pixel) {
  const double yd = (pixel.y() - m.cy) / m.fy;
  return {(pixel.x() - m.cx - m.skew * yd) / m.fx, yd};
}

// Rays in the model's one-to-one side of the sphere (OpenCV's Zs > -min(xi, 1/xi)), kept away
// from its edge and within `max_plane_radius` on the normalised plane.
std::vector<Eigen::Vector3d> mei_domain_rays(const MeiModel& m, int count, uint32_t seed,
                                             double max_plane_radius = 2.0) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> rays;
  while (static_cast<int>(rays.size()) < count) {
    const Eigen::Vector3d ray = testing::random_unit(rng);
    const double zs = -ray.z();  // OpenCV's
    if (!(zs > -std::min(m.xi, 1.0 / m.xi) + 0.02)) continue;
    if (ray.head<2>().norm() / (zs + m.xi) > max_plane_radius) continue;
    rays.push_back(ray);
  }
  return rays;
}

TEST(MeiVsOpencv, ProjectAgreesWithProjectPoints) {
  for (const MeiCase& c : mei_cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<Eigen::Vector3d> rays = mei_domain_rays(c.model, 3000, 11);
    const std::vector<Eigen::Vector2d> expected = opencv_project(c.model, rays);
    double worst = 0.0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const auto pixel = c.model.project(rays[i]);
      ASSERT_TRUE(pixel.has_value()) << rays[i].transpose();
      worst = std::max(worst, (*pixel - expected[i]).norm());
      // Any positive multiple of the ray is the same point.
      const auto scaled = c.model.project(7.3 * rays[i]);
      ASSERT_TRUE(scaled.has_value());
      EXPECT_LT((*scaled - *pixel).norm(), 1e-9);
    }
    std::printf("[ measured ] Mei %s: max |project - cv::omnidir::projectPoints| = %.3g px\n",
                c.name.c_str(), worst);
    EXPECT_LT(worst, 1e-3) << "max |ours - cv::omnidir::projectPoints| px";
    EXPECT_LT(worst, 1e-7);  // the same formula: only rounding differs
  }
}

TEST(MeiVsOpencv, UnprojectAgreesWithUndistortPointsLifted) {
  for (const MeiCase& c : mei_cases()) {
    SCOPED_TRACE(c.name);
    const MeiModel& m = c.model;
    // Pixels over a 640 x 480 image, in and out of the domain.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> col(0.0, 640.0), row(0.0, 480.0);
    std::vector<Eigen::Vector2d> pixels;
    for (int i = 0; i < 3000; ++i) pixels.emplace_back(col(rng), row(rng));
    const std::vector<Eigen::Vector2d> undistorted = opencv_undistort(m, pixels);
    int compared = 0, outside = 0;
    double worst_deg = 0.0;
    std::vector<Eigen::Vector3d> ours_ok;
    std::vector<Eigen::Vector2d> pixels_ok;
    for (size_t i = 0; i < pixels.size(); ++i) {
      const auto ray = m.unproject(pixels[i]);
      if (ray) {
        EXPECT_NEAR(ray->norm(), 1.0, 1e-12);
        ours_ok.push_back(*ray);
        pixels_ok.push_back(pixels[i]);
      }
      const Eigen::Vector2d& uv = undistorted[i];
      if (!uv.allFinite()) {
        // OpenCV's lift found no point of the sphere for this pixel: ours must refuse it too.
        EXPECT_FALSE(ray.has_value()) << pixels[i].transpose();
        ++outside;
        continue;
      }
      // The sphere point on the line through (u, v, 1); of its two signs, the one whose Mei
      // plane point lies on the pixel's side of the centre (Zs + xi > 0 keeps the sign).
      const Eigen::Vector2d xd = reference_normalised(m, pixels[i]);
      Eigen::Vector3d xs = Eigen::Vector3d(uv.x(), uv.y(), 1.0).normalized();
      if (uv.dot(xd) < 0.0) xs = -xs;
      if (!(xs.z() + m.xi > 1e-6)) continue;
      // Where OpenCV's 20 fixed-point iterations converged, the point re-projects onto the pixel.
      const Eigen::Vector2d xu = xs.head<2>() / (xs.z() + m.xi);
      if ((reference_distort(m, xu) - xd).norm() > 1e-10) continue;
      ASSERT_TRUE(ray.has_value()) << pixels[i].transpose();
      // OpenCV's sphere point (X, Y, Z) is our ray (X, Y, -Z).
      worst_deg = std::max(worst_deg, angle_deg(*ray, Eigen::Vector3d(xs.x(), xs.y(), -xs.z())));
      ++compared;
    }
    EXPECT_GT(compared, 1000);
    EXPECT_LT(worst_deg, 1e-3) << "max angle, ours vs undistortPoints lifted, deg";
    if (m.xi > 1.2) {
      EXPECT_GT(outside, 100);  // xi > 1: the image's corners are outside
    }
    // And OpenCV's projection of our ray is the pixel, for every pixel ours accepts.
    const std::vector<Eigen::Vector2d> back = opencv_project(m, ours_ok);
    double worst_px = 0.0;
    for (size_t i = 0; i < back.size(); ++i)
      worst_px = std::max(worst_px, (back[i] - pixels_ok[i]).norm());
    std::printf(
        "[ measured ] Mei %s: %d pixels vs undistortPoints lifted, max %.3g deg; %d outside; "
        "max |projectPoints(unproject(p)) - p| = %.3g px\n",
        c.name.c_str(), compared, worst_deg, outside, worst_px);
    EXPECT_LT(worst_px, 1e-3) << "max |projectPoints(unproject(p)) - p| px";
  }
}

TEST(MeiVsOpencv, UnprojectInvertsProjectPointsOverTheDomain) {
  for (const MeiCase& c : mei_cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<Eigen::Vector3d> rays = mei_domain_rays(c.model, 3000, 23);
    const std::vector<Eigen::Vector2d> pixels = opencv_project(c.model, rays);
    double worst_deg = 0.0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const auto ray = c.model.unproject(pixels[i]);
      ASSERT_TRUE(ray.has_value()) << pixels[i].transpose();
      worst_deg = std::max(worst_deg, angle_deg(*ray, rays[i]));
    }
    EXPECT_LT(worst_deg, 1e-3);
    EXPECT_LT(worst_deg, 1e-8);
  }
}

TEST(MeiVsOpencv, ProjectRefusesTheFoldedSideOfTheSphere) {
  for (const MeiCase& c : mei_cases()) {
    SCOPED_TRACE(c.name);
    const MeiModel& m = c.model;
    const double edge = -std::min(m.xi, 1.0 / m.xi);  // OpenCV's Zs at the domain's edge
    std::mt19937 rng(3);
    int folded = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d ray = testing::random_unit(rng);
      const double zs = -ray.z();
      if (!(zs < edge - 1e-6)) continue;
      EXPECT_FALSE(m.project(ray).has_value()) << ray.transpose();
      // For xi > 1 OpenCV still gives these rays a pixel, one that an in-domain ray also has: two
      // rays, one pixel. Our unproject gives the in-domain one.
      if (m.xi > 1.2 && zs + m.xi > 0.05 && ray.head<2>().norm() / (zs + m.xi) < 0.9) {
        const Eigen::Vector2d pixel = opencv_project(m, {ray})[0];
        const auto twin = m.unproject(pixel);
        ASSERT_TRUE(twin.has_value());
        EXPECT_GT(-twin->z(), edge);
        EXPECT_GT(angle_deg(*twin, ray), 0.01);
        EXPECT_LT((opencv_project(m, {*twin})[0] - pixel).norm(), 1e-6);
        ++folded;
      }
    }
    if (m.xi > 1.2) {
      EXPECT_GT(folded, 50);
    }
  }
}

// ================================================================================================
// OCam vs OCamCalib's C functions (ocam_functions.cpp), written here from the published formulas
// ================================================================================================

std::string ocam_sample_path() {
  return std::string(OMNINAV_SOURCE_DIR) + "/tests/data/ocam/calib_results.txt";
}

// OCamCalib's struct ocam_model, read the way get_ocam_model reads calib_results.txt: the five
// non-comment lines are pol (count first), invpol (count first), xc yc, c d e, height width.
struct ToolboxOcam {
  std::vector<double> pol, invpol;
  double xc = 0, yc = 0, c = 0, d = 0, e = 0;
  int height = 0, width = 0;
};

ToolboxOcam read_toolbox_ocam(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<double>> data;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> v;
    double x;
    while (ls >> x) v.push_back(x);
    data.push_back(v);
  }
  ToolboxOcam o;
  if (data.size() != 5) {
    ADD_FAILURE() << "not 5 data lines";
    return o;
  }
  o.pol.assign(data[0].begin() + 1, data[0].end());
  o.invpol.assign(data[1].begin() + 1, data[1].end());
  EXPECT_EQ(o.pol.size(), static_cast<size_t>(data[0][0]));
  EXPECT_EQ(o.invpol.size(), static_cast<size_t>(data[1][0]));
  o.xc = data[2][0];
  o.yc = data[2][1];
  o.c = data[3][0];
  o.d = data[3][1];
  o.e = data[3][2];
  o.height = static_cast<int>(data[4][0]);
  o.width = static_cast<int>(data[4][1]);
  return o;
}

// cam2world: point2D = (row, col) -> unit point3D in OCamCalib's frame.
Eigen::Vector3d toolbox_cam2world(const ToolboxOcam& o, double row, double col) {
  const double invdet = 1.0 / (o.c - o.d * o.e);  // A = [c d; e 1]
  const double xp = invdet * ((row - o.xc) - o.d * (col - o.yc));
  const double yp = invdet * (-o.e * (row - o.xc) + o.c * (col - o.yc));
  const double r = std::sqrt(xp * xp + yp * yp);
  double zp = o.pol[0], r_i = 1.0;
  for (size_t i = 1; i < o.pol.size(); ++i) {
    r_i *= r;
    zp += r_i * o.pol[i];
  }
  const double invnorm = 1.0 / std::sqrt(xp * xp + yp * yp + zp * zp);
  return {invnorm * xp, invnorm * yp, invnorm * zp};
}

// world2cam: point3D (OCamCalib's frame) -> (row, col), through the inverse polynomial.
Eigen::Vector2d toolbox_world2cam(const ToolboxOcam& o, const Eigen::Vector3d& p) {
  const double norm = std::sqrt(p.x() * p.x() + p.y() * p.y());
  if (norm == 0.0) return {o.xc, o.yc};
  const double theta = std::atan(p.z() / norm);
  double rho = o.invpol[0], t_i = 1.0;
  for (size_t i = 1; i < o.invpol.size(); ++i) {
    t_i *= theta;
    rho += t_i * o.invpol[i];
  }
  const double x = p.x() / norm * rho, y = p.y() / norm * rho;
  return {x * o.c + y * o.d + o.xc, x * o.e + y + o.yc};
}

// OCamCalib's (x, y, z) is our (y, x, z); its (row, col) is our (col, row).
Eigen::Vector3d ours_from_toolbox(const Eigen::Vector3d& p) {
  return {p.y(), p.x(), p.z()};
}
Eigen::Vector3d toolbox_from_ours(const Eigen::Vector3d& p) {
  return {p.y(), p.x(), p.z()};
}

const OcamFile& sample_ocam() {
  static const OcamFile file = read_ocam_file(ocam_sample_path());
  return file;
}

TEST(OcamVsToolbox, ReaderGivesTheFileNumbers) {
  const ToolboxOcam ref = read_toolbox_ocam(ocam_sample_path());
  const OcamFile& f = sample_ocam();
  EXPECT_EQ(f.model.ss, ref.pol);
  EXPECT_EQ(f.model.invpol, ref.invpol);
  EXPECT_EQ(f.model.xc_row, ref.xc);
  EXPECT_EQ(f.model.yc_col, ref.yc);
  EXPECT_EQ(f.model.c, ref.c);
  EXPECT_EQ(f.model.d, ref.d);
  EXPECT_EQ(f.model.e, ref.e);
  EXPECT_EQ(f.image.width_px, ref.width);
  EXPECT_EQ(f.image.height_px, ref.height);
  EXPECT_EQ(f.image.width_px, 748);
  EXPECT_EQ(f.image.height_px, 480);
}

TEST(OcamVsToolbox, OverTheSampleImage) {
  const ToolboxOcam ref = read_toolbox_ocam(ocam_sample_path());
  const OcamModel& m = sample_ocam().model;
  const Camera camera(m, ref.width, ref.height);
  const cv::Mat valid = camera.valid_mask();
  double unproject_deg = 0.0, toolbox_round_trip_px = 0.0, ours_vs_world2cam_px = 0.0,
         ours_round_trip_px = 0.0, invpol_vs_world2cam_px = 0.0;
  int in_domain = 0;
  for (int row = 0; row < ref.height; ++row) {
    for (int col = 0; col < ref.width; ++col) {
      const Eigen::Vector2d pixel(col, row);
      const Eigen::Vector3d toolbox_ray = toolbox_cam2world(ref, row, col);
      const auto ray = m.unproject(pixel);
      if (valid.at<unsigned char>(row, col) == 0) continue;
      ++in_domain;
      ASSERT_TRUE(ray.has_value());
      unproject_deg = std::max(unproject_deg, angle_deg(*ray, ours_from_toolbox(toolbox_ray)));
      // The toolbox's own round trip, cam2world -> world2cam.
      const Eigen::Vector2d rc = toolbox_world2cam(ref, toolbox_ray);
      toolbox_round_trip_px =
          std::max(toolbox_round_trip_px, (rc - Eigen::Vector2d(row, col)).norm());
      // Our project (the exact inverse of ss) vs world2cam (invpol) of the same ray.
      const auto back = m.project(*ray);
      ASSERT_TRUE(back.has_value());
      const Eigen::Vector2d w2c = toolbox_world2cam(ref, toolbox_from_ours(*ray));
      ours_vs_world2cam_px =
          std::max(ours_vs_world2cam_px, (*back - Eigen::Vector2d(w2c.y(), w2c.x())).norm());
      ours_round_trip_px = std::max(ours_round_trip_px, (*back - pixel).norm());
      const auto invpol = m.project_invpol(*ray);
      ASSERT_TRUE(invpol.has_value());
      invpol_vs_world2cam_px =
          std::max(invpol_vs_world2cam_px, (*invpol - Eigen::Vector2d(w2c.y(), w2c.x())).norm());
    }
  }
  std::printf(
      "[ measured ] OCam sample, %d of %d pixels in the domain (max_radius %.2f px):\n"
      "             unproject vs cam2world %.3g deg; toolbox cam2world->world2cam %.4f px;\n"
      "             our project vs world2cam %.4f px; our project(unproject(p)) - p %.3g px;\n"
      "             project_invpol vs world2cam %.3g px\n",
      in_domain, ref.width * ref.height, m.max_radius, unproject_deg, toolbox_round_trip_px,
      ours_vs_world2cam_px, ours_round_trip_px, invpol_vs_world2cam_px);
  EXPECT_GT(in_domain, ref.width * ref.height * 9 / 10);
  EXPECT_LT(unproject_deg, 1e-3);
  EXPECT_LT(unproject_deg, 1e-9);
  // What the toolbox's fitted inverse polynomial costs, measured on this file.
  EXPECT_LT(toolbox_round_trip_px, 0.05);
  EXPECT_LT(ours_vs_world2cam_px, 0.2);
  EXPECT_LT(ours_round_trip_px, 1e-6);
  EXPECT_LT(invpol_vs_world2cam_px, 1e-9);
}

TEST(OcamVsToolbox, CentreAndAxis) {
  const OcamModel& m = sample_ocam().model;
  // The centre looks straight down (-z), and the straight-down ray projects to the centre.
  const auto centre_ray = m.unproject(m.center_px());
  ASSERT_TRUE(centre_ray.has_value());
  EXPECT_LT(angle_deg(*centre_ray, Eigen::Vector3d(0, 0, -1)), 1e-12);
  const auto centre = m.project(Eigen::Vector3d(0, 0, -2.5));
  ASSERT_TRUE(centre.has_value());
  EXPECT_LT((*centre - m.center_px()).norm(), 1e-12);
  EXPECT_FALSE(m.project(Eigen::Vector3d(0, 0, 1)).has_value());
  EXPECT_FALSE(m.project(Eigen::Vector3d::Zero()).has_value());
}

// ================================================================================================
// Hyperboloid == Mei
// ================================================================================================

TEST(HyperboloidIsMei, SameRaysSamePixels) {
  struct Mirror {
    double a, b, f;
    Eigen::Vector2d pp;
  };
  for (const Mirror& mirror :
       {Mirror{0.030, 0.020, 450.0, {399.5, 399.5}}, Mirror{0.021, 0.035, 380.0, {512.3, 377.9}},
        Mirror{0.040, 0.010, 300.0, {320.0, 240.0}}}) {
    HyperboloidModel h;
    h.a_m = mirror.a;
    h.b_m = mirror.b;
    h.focal_px = mirror.f;
    h.principal_point_px = mirror.pp;
    // Independently: for a hyperbolic mirror Mei's xi = d / sqrt(d^2 + 4p^2) and
    // gamma = 2 p f / sqrt(d^2 + 4p^2), with d the distance between the foci (2c) and 4p the
    // latus rectum (2 a^2 / b for the sheet Z^2/b^2 - (X^2+Y^2)/a^2 = 1).
    const double d = 2.0 * std::hypot(mirror.a, mirror.b);
    const double four_p = 2.0 * mirror.a * mirror.a / mirror.b;
    const double p = 0.25 * four_p;
    const double xi = d / std::sqrt(d * d + 4.0 * p * p);
    const double gamma = 2.0 * p * mirror.f / std::sqrt(d * d + 4.0 * p * p);
    EXPECT_NEAR(h.mei_xi(), xi, 1e-14);
    EXPECT_NEAR(h.mei_gamma_px(), gamma, 1e-10);
    const MeiModel m = mei(xi, gamma, gamma, 0.0, mirror.pp.x(), mirror.pp.y());

    // Pixels inside the asymptote radius a f / b (where the hyperboloid sees its mirror).
    const double asymptote_px = mirror.a * mirror.f / mirror.b;
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> radius(0.0, 0.98 * asymptote_px), angle(-M_PI, M_PI);
    double ray_diff = 0.0, pixel_diff = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const double r = radius(rng), t = angle(rng);
      const Eigen::Vector2d pixel = mirror.pp + r * Eigen::Vector2d(std::cos(t), std::sin(t));
      const auto rh = h.unproject(pixel);
      const auto rm = m.unproject(pixel);
      ASSERT_TRUE(rh && rm);
      ray_diff = std::max(ray_diff, (*rh - *rm).norm());
      const auto ph = h.project(*rh);
      const auto pm = m.project(*rh);
      ASSERT_TRUE(ph && pm);
      pixel_diff = std::max(pixel_diff, (*ph - *pm).norm());
    }
    std::printf(
        "[ measured ] hyperboloid a=%g b=%g: xi %.6f gamma %.4f px; max ray diff %.3g, pixel diff "
        "%.3g px\n",
        mirror.a, mirror.b, xi, gamma, ray_diff, pixel_diff);
    EXPECT_LT(ray_diff, 1e-9);
    EXPECT_LT(pixel_diff, 1e-7);
  }
}

// ================================================================================================
// Camera: the valid region
// ================================================================================================

// Every pixel of `camera.valid_mask()` is the test's own verdict, except within `band` of a
// boundary where `expected` returns nullopt (undecided).
void expect_mask(const Camera& camera,
                 const std::function<std::optional<bool>(const Eigen::Vector2d&)>& expected,
                 int* valid_count = nullptr) {
  const cv::Mat valid = camera.valid_mask();
  ASSERT_EQ(valid.type(), CV_8UC1);
  ASSERT_EQ(valid.cols, camera.width_px());
  ASSERT_EQ(valid.rows, camera.height_px());
  int wrong = 0, count = 0;
  for (int row = 0; row < valid.rows; ++row) {
    for (int col = 0; col < valid.cols; ++col) {
      const unsigned char v = valid.at<unsigned char>(row, col);
      EXPECT_TRUE(v == 0 || v == 255);
      count += v != 0;
      const auto e = expected(Eigen::Vector2d(col, row));
      if (e && *e != (v != 0)) {
        if (++wrong < 5) ADD_FAILURE() << "pixel (" << col << ", " << row << ") valid " << int(v);
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  if (valid_count != nullptr) *valid_count = count;
}

TEST(CameraRegion, AnnulusAndMaskAndPlainMeiDomain) {
  // xi < 1, no distortion: the whole image is in the model's domain.
  const MeiModel m = mei(0.8, 200.0, 200.0, 0.0, 158.0, 121.0);
  const Annulus annulus{Eigen::Vector2d(160.0, 120.0), 30.0, 110.0};
  cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(150, 0, 20, 240)).setTo(0);  // a strut
  mask.at<unsigned char>(60, 120) = 0;       // one pixel (row 60, column 120)
  const Camera plain(m, 320, 240);
  const Camera with_annulus(m, 320, 240, annulus);
  const Camera masked(m, 320, 240, annulus, mask);
  int n_plain = 0, n_annulus = 0, n_masked = 0;
  expect_mask(
      plain, [](const Eigen::Vector2d&) { return std::optional<bool>(true); }, &n_plain);
  const auto in_annulus = [&](const Eigen::Vector2d& p) {
    const double r = (p - annulus.center_px).norm();
    return r >= annulus.inner_px && r <= annulus.outer_px;
  };
  expect_mask(
      with_annulus, [&](const Eigen::Vector2d& p) { return std::optional<bool>(in_annulus(p)); },
      &n_annulus);
  expect_mask(
      masked,
      [&](const Eigen::Vector2d& p) {
        return std::optional<bool>(in_annulus(p) &&
                                   mask.at<unsigned char>(int(p.y()), int(p.x())) != 0);
      },
      &n_masked);
  EXPECT_EQ(n_plain, 320 * 240);
  EXPECT_GT(n_annulus, 30000);
  EXPECT_LT(n_masked, n_annulus - 3000);
  EXPECT_FALSE(masked.in_valid_region({120.0, 60.0}));
  EXPECT_FALSE(masked.unproject({120.2, 59.8}).has_value());  // nearest pixel centre is masked
  EXPECT_TRUE(masked.in_valid_region({121.0, 60.0}));
  EXPECT_TRUE(masked.unproject({120.6, 60.0}).has_value());
  EXPECT_TRUE(with_annulus.in_valid_region({120.0, 60.0}));
  EXPECT_FALSE(masked.in_valid_region({160.0, 200.0}));        // the strut
  EXPECT_FALSE(with_annulus.in_valid_region({160.0, 120.0}));  // the annulus' hole
  EXPECT_TRUE(plain.in_valid_region({160.0, 120.0}));
  // The image's edge: pixel centres from 0 to size - 1, each half a pixel wide.
  EXPECT_TRUE(plain.in_valid_region({-0.5, -0.5}));
  EXPECT_FALSE(plain.in_valid_region({-0.51, 10.0}));
  EXPECT_TRUE(plain.in_valid_region({319.49, 239.49}));
  EXPECT_FALSE(plain.in_valid_region({319.5, 10.0}));
  EXPECT_FALSE(plain.in_valid_region({10.0, 239.5}));
}

// The valid region of this camera against the turning point is in camera_model_contract_test.cc.
TEST(CameraRegion, OcamMaxRadiusIsWherePolynomialTurnsOver) {
  // ss(r) = -200 + 0.004 r^2 - 1.2e-8 r^4: the elevation atan2(ss, r) rises while
  // r ss' - ss = 200 + 0.004 r^2 - 3.6e-8 r^4 > 0, i.e. out to r^2 = (0.004 + sqrt(0.004^2 +
  // 4 * 3.6e-8 * 200)) / (2 * 3.6e-8).
  OcamModel m;
  m.ss = {-200.0, 0.0, 0.004, 0.0, -1.2e-8};
  m.xc_row = 300.0;
  m.yc_col = 400.0;
  m.set_domain(800, 600);
  const double turn =
      std::sqrt((0.004 + std::sqrt(0.004 * 0.004 + 4.0 * 3.6e-8 * 200.0)) / (2.0 * 3.6e-8));
  EXPECT_NEAR(m.max_radius, turn, 0.5);
  const Camera camera(m, 800, 600);
  // A ray above the highest elevation the domain reaches has no pixel.
  const double top = m.elevation(m.max_radius);
  const Eigen::Vector3d above(std::cos(top + 0.01), 0.0, std::sin(top + 0.01));
  EXPECT_FALSE(m.project(above).has_value());
  EXPECT_FALSE(camera.project(above).has_value());
  const Eigen::Vector3d below(std::cos(top - 0.01), 0.0, std::sin(top - 0.01));
  EXPECT_TRUE(camera.project(below).has_value());
}

TEST(CameraRegion, UnprojectProjectAndInValidRegionAgree) {
  const MeiModel m = mei(1.3, 170.0, 168.0, 0.5, 161.0, 118.0, -0.1, 0.01, 0.001, -0.0005);
  cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(0, 100, 140, 15)).setTo(0);
  cv::Mat ocam_mask(480, 748, CV_8UC1, cv::Scalar(255));
  ocam_mask(cv::Rect(380, 0, 12, 240)).setTo(0);
  HyperboloidModel h;
  h.k1 = 0.04;
  h.k2 = -0.01;
  const std::vector<Camera> cameras = {
      Camera(m, 320, 240, Annulus{m.center_px(), 15.0, 150.0}, mask),
      Camera(sample_ocam().model, 748, 480, Annulus{sample_ocam().model.center_px(), 60.0, 230.0},
             ocam_mask),
      Camera(h, 800, 800, Annulus{h.center_px(), 45.0, 390.0}),
  };
  for (const Camera& camera : cameras) {
    SCOPED_TRACE(camera.model_name());
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> col(-0.5, camera.width_px() - 0.5),
        row(-0.5, camera.height_px() - 0.5);
    int valid = 0;
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector2d p(col(rng), row(rng));
      const auto ray = camera.unproject(p);
      ASSERT_EQ(ray.has_value(), camera.in_valid_region(p)) << p.transpose();
      if (!ray) continue;
      ++valid;
      const auto back = camera.project(*ray);
      ASSERT_TRUE(back.has_value()) << p.transpose();
      EXPECT_LT((*back - p).norm(), 1e-6);
    }
    EXPECT_GT(valid, 1000);
    int projected = 0;
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector3d ray = testing::random_unit(rng);
      const auto pixel = camera.project(ray);
      if (!pixel) continue;
      ++projected;
      EXPECT_TRUE(camera.in_valid_region(*pixel));
      const auto again = camera.unproject(*pixel);
      ASSERT_TRUE(again.has_value());
      EXPECT_LT(angle_deg(*again, ray), 1e-6);
    }
    EXPECT_GT(projected, 500);
  }
}

// A ray's pixel, when it has one, is the pixel whose ray it is: no two rays share a pixel, also
// where the distortion folds over beyond the calibrated region (rays past the fold would otherwise
// land back inside the image, on pixels that belong to other rays).
TEST(CameraRegion, ProjectIsOneToOneBeyondADistortionFold) {
  HyperboloidModel
      folding;  // a f / b = 675 px; the distortion folds at rho = 581 px (387 px observed)
  folding.k1 = -0.2;
  ASSERT_FALSE(folding.find_problem(380.0).has_value());  // a legal calibration for this annulus
  const std::vector<Camera> cameras = {
      Camera(mei(0.8, 200.0, 200.0, 0.0, 160.0, 120.0, -0.3), 320, 240),
      Camera(mei(1.2, 200.0, 200.0, 0.0, 160.0, 120.0, -0.25, 0.0, 0.002, 0.001), 320, 240),
      Camera(folding, 800, 800, Annulus{{399.5, 399.5}, 45.0, 380.0}),
  };
  for (const Camera& camera : cameras) {
    SCOPED_TRACE(camera.model_name());
    std::mt19937 rng(6);
    int projected = 0, wrong = 0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d ray = testing::random_unit(rng);
      const auto pixel = camera.project(ray);
      if (!pixel) continue;
      ++projected;
      const auto again = camera.unproject(*pixel);
      ASSERT_TRUE(again.has_value());
      if (angle_deg(*again, ray) > 1e-6 && ++wrong < 4) {
        ADD_FAILURE() << "ray " << ray.transpose() << " -> pixel " << pixel->transpose()
                      << " -> ray " << again->transpose();
      }
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(projected, 2000);
  }
}

TEST(CameraRegion, MarginShrinksTheMask) {
  const MeiModel m = mei(0.9, 150.0, 150.0, 0.0, 80.0, 60.0);
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(100, 20, 6, 50)).setTo(0);
  const Camera camera(m, 160, 120, Annulus{Eigen::Vector2d(78.0, 61.0), 12.0, 55.0}, mask);
  const cv::Mat valid = camera.valid_mask();
  for (const double margin : {1.0, 2.5, 3.0, 7.2}) {
    SCOPED_TRACE(margin);
    const cv::Mat shrunk = camera.valid_mask(margin);
    ASSERT_EQ(shrunk.size(), valid.size());
    ASSERT_EQ(shrunk.type(), CV_8UC1);
    const int reach = static_cast<int>(std::ceil(margin));
    int wrong = 0, kept = 0;
    for (int row = 0; row < valid.rows; ++row) {
      for (int col = 0; col < valid.cols; ++col) {
        // Kept when every pixel within margin (outside the image counts as invalid) is valid.
        bool all_valid = true;
        for (int dr = -reach; dr <= reach && all_valid; ++dr) {
          for (int dc = -reach; dc <= reach && all_valid; ++dc) {
            if (dr * dr + dc * dc > margin * margin) continue;
            const int r = row + dr, c = col + dc;
            all_valid = r >= 0 && c >= 0 && r < valid.rows && c < valid.cols &&
                        valid.at<unsigned char>(r, c) != 0;
          }
        }
        const bool got = shrunk.at<unsigned char>(row, col) != 0;
        kept += got;
        wrong += got != all_valid;
      }
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(kept, 1000);
    EXPECT_LT(kept, cv::countNonZero(valid));
  }
  // No margin: the mask itself.
  EXPECT_EQ(cv::countNonZero(camera.valid_mask(0.0) != valid), 0);
}

TEST(CameraRegion, PixelsPerRadianMatchesFiniteDifferences) {
  const OcamModel ocam = sample_ocam().model;
  const std::vector<Camera> cameras = {
      Camera(mei(1.3, 170.0, 168.0, 0.5, 161.0, 118.0, -0.1, 0.01, 0.001, -0.0005), 320, 240),
      Camera(mei(0.7, 250.0, 250.0, 0.0, 161.0, 118.0), 320, 240),
      Camera(ocam, 748, 480),
      Camera(HyperboloidModel{}, 800, 800, Annulus{{399.5, 399.5}, 45.0, 390.0}),
  };
  for (const Camera& camera : cameras) {
    SCOPED_TRACE(camera.model_name());
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> col(0.0, camera.width_px() - 1.0),
        row(0.0, camera.height_px() - 1.0);
    std::vector<double> scales;
    int checked = 0;
    for (int i = 0; i < 3000 && checked < 300; ++i) {
      const Eigen::Vector2d p(col(rng), row(rng));
      const auto ppr = camera.pixels_per_radian(p);
      const double h = 0.05;
      const auto cx0 = camera.unproject(p - Eigen::Vector2d(h, 0)),
                 cx1 = camera.unproject(p + Eigen::Vector2d(h, 0));
      const auto cy0 = camera.unproject(p - Eigen::Vector2d(0, h)),
                 cy1 = camera.unproject(p + Eigen::Vector2d(0, h));
      if (!camera.unproject(p)) {
        EXPECT_FALSE(ppr.has_value());
        continue;
      }
      ASSERT_TRUE(ppr.has_value());
      scales.push_back(*ppr);
      if (!(cx0 && cx1 && cy0 && cy1)) continue;
      // Solid angle per square pixel from the rays of the neighbouring pixels.
      const Eigen::Vector3d du = (*cx1 - *cx0) / (2 * h), dv = (*cy1 - *cy0) / (2 * h);
      const double fd = 1.0 / std::sqrt(du.cross(dv).norm());
      EXPECT_NEAR(*ppr / fd, 1.0, 1e-4) << p.transpose();
      ++checked;
    }
    EXPECT_GE(checked, 300);
    std::sort(scales.begin(), scales.end());
    const double median = camera.median_pixels_per_radian();
    EXPECT_GT(median, scales[scales.size() / 4]);
    EXPECT_LT(median, scales[scales.size() * 3 / 4]);
  }
}

TEST(CameraRegion, EmptyCamera) {
  const Camera empty;
  EXPECT_EQ(empty.width_px(), 0);
  EXPECT_FALSE(empty.in_valid_region({0.0, 0.0}));
  EXPECT_FALSE(empty.unproject({0.0, 0.0}).has_value());
  EXPECT_TRUE(empty.valid_mask().empty());
}

}  // namespace
}  // namespace omninav

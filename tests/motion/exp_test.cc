#include "motion/leg_motion.h"
#include <gtest/gtest.h>
#include <iostream>
#include <cstdlib>
#include "support/rendered_leg.h"
#include "sim/ground_truth.h"
#include "geometry/bearing.h"
namespace omninav {
TEST(Exp, TrackErrors) {
  auto spec = testing::corridor_leg(-0.2, 13.0, 97.0, 0.3);
  if (getenv("NOISE")) spec.noise_sigma = atof(getenv("NOISE"));
  const auto leg = testing::render_leg(spec);
  TrackerOptions opt;
  if (getenv("QL")) opt.quality_level = atof(getenv("QL"));
  if (getenv("WIN")) opt.window_px = atoi(getenv("WIN"));
  if (getenv("SUB")) opt.subpixel_window_px = atoi(getenv("SUB"));
  const auto tr = track_features(leg.images, {}, leg.calib.camera, opt);
  const Rigid3d rfc = leg.calib.mount.robot_from_cam();
  const Rigid3d w_c0 = leg.poses[0].world_from_robot() * rfc;
  std::vector<double> errs; double sx=0, sy=0; int n=0;
  for (const auto& t : tr.tracks) {
    if (t.first_frame != 0 || t.pixels.size() < 10) continue;
    const Eigen::Vector3d dir = w_c0.rotation * t.bearings[0];
    auto depth = sim::ray_depth(leg.world, w_c0.translation, dir);
    if (!depth) continue;
    const Eigen::Vector3d X = w_c0.translation + *depth * dir;
    const Rigid3d w_c9 = leg.poses[9].world_from_robot() * rfc;
    auto px = leg.calib.camera.project(w_c9.inverse() * X);
    if (!px) continue;
    Eigen::Vector2d e = t.pixels[9] - *px;
    errs.push_back(e.norm()); sx += e.x(); sy += e.y(); ++n;
    if (getenv("ALL") || e.norm() > 1.0) std::cout << "track at " << t.pixels[0].transpose() << " X " << X.transpose() << " err " << e.transpose() << "\n";
  }
  std::sort(errs.begin(), errs.end());
  std::cout << "n " << n << " median err px " << errs[n/2] << " p90 " << errs[n*9/10] << " mean " << sx/n << "," << sy/n << "\n";
}
}

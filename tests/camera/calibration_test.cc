#include "camera/calibration.h"

#include <gtest/gtest.h>

#include <regex>

#include "common/error.h"
#include "support/test_util.h"

namespace omninav {
namespace {

const char* kValid = R"(model: hyperboloid
image: {width: 640, height: 480}
mirror: {a: 0.030, b: 0.020}
focal_px: 300.0
principal_point: [320.0, 240.0]
valid_radius_px: [40.0, 230.0]
distortion: [0.01, 0.0]
mount: {height_m: 0.8, yaw_deg: 90.0}
)";

using testing::replace_once;

// The one-line error for a calibration text; fails the test if it parses.
std::string error_of(const std::string& text) {
  return testing::input_error_of([&] { parse_calibration(text, "calib.yaml"); });
}

TEST(Calibration, ParsesEveryField) {
  const Calibration calib = parse_calibration(kValid, "calib.yaml");
  EXPECT_EQ(calib.camera.width_px(), 640);
  EXPECT_EQ(calib.camera.height_px(), 480);
  ASSERT_EQ(calib.camera.model_name(), "hyperboloid");
  const auto& m = std::get<HyperboloidModel>(calib.camera.model());
  EXPECT_DOUBLE_EQ(m.a_m, 0.030);
  EXPECT_DOUBLE_EQ(m.b_m, 0.020);
  EXPECT_DOUBLE_EQ(m.focal_px, 300.0);
  EXPECT_DOUBLE_EQ(m.principal_point_px.x(), 320.0);
  ASSERT_TRUE(calib.camera.annulus().has_value());
  EXPECT_DOUBLE_EQ(calib.camera.annulus()->inner_px, 40.0);
  EXPECT_DOUBLE_EQ(calib.camera.annulus()->outer_px, 230.0);
  EXPECT_DOUBLE_EQ(m.k1, 0.01);
  EXPECT_DOUBLE_EQ(calib.mount.height_m, 0.8);
  EXPECT_NEAR(calib.mount.yaw_rad, M_PI / 2, 1e-15);
  // Camera +x at yaw 90 deg is the robot's left (+y).
  const Eigen::Vector3d x_in_robot =
      calib.mount.robot_from_cam().rotation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_in_robot.y(), 1.0, 1e-12);
  EXPECT_NEAR(calib.mount.robot_from_cam().translation.z(), 0.8, 1e-15);
}

// The ray meeting the floor has one owner, the mount: z-up, the floor height_m below the camera,
// whatever the yaw; rays at or above the depression limit meet nothing.
TEST(CameraMount, RaysMeetTheFloorBelowTheCamera) {
  CameraMount mount;
  mount.height_m = 0.8;
  mount.yaw_rad = 0.7;
  const Eigen::Vector3d down45 = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  const auto p = mount.floor_point_in_cam(down45, 0.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR((*p - Eigen::Vector3d(0.8, 0.0, -0.8)).norm(), 0.0, 1e-12);
  // In the robot frame that point is on the floor.
  EXPECT_NEAR((mount.robot_from_cam() * *p).z(), 0.0, 1e-12);
  const Eigen::Vector3d shallow = Eigen::Vector3d(1.0, 0.0, -0.05).normalized();  // 2.9 deg
  EXPECT_TRUE(mount.floor_point_in_cam(shallow, 0.04));
  EXPECT_FALSE(mount.floor_point_in_cam(shallow, 0.06));
  EXPECT_FALSE(mount.floor_point_in_cam(Eigen::Vector3d::UnitZ(), 0.0));
  EXPECT_FALSE(mount.floor_point_in_cam(Eigen::Vector3d::UnitX(), 0.0));
}

TEST(Calibration, BuiltinDefaultLoads) {
  const Calibration calib = load_calibration("default");
  EXPECT_EQ(calib.source, "builtin:default");
  const auto& m = std::get<HyperboloidModel>(calib.camera.model());
  EXPECT_FALSE(m.find_problem(calib.camera.annulus()->outer_px).has_value());
}

TEST(Calibration, UnknownKeyNamesFileLineAndField) {
  const std::string msg = error_of(replace_once(kValid, "mirror: {a: 0.030, b: 0.020}",
                                                "mirror: {a: 0.030, b: 0.020, c: 0.036}"));
  EXPECT_NE(msg.find("calib.yaml:3: mirror.c: unknown key"), std::string::npos) << msg;
  const std::string top = error_of(std::string(kValid) + "skew: 0\n");
  EXPECT_NE(top.find("calib.yaml:9: skew: unknown key"), std::string::npos) << top;
}

TEST(Calibration, MissingKeyIsAnError) {
  const std::string msg = error_of(replace_once(kValid, "focal_px: 300.0\n", ""));
  EXPECT_NE(msg.find("calib.yaml:1: focal_px: missing required key"), std::string::npos) << msg;
  const std::string nested = error_of(replace_once(kValid, ", height: 480", ""));
  EXPECT_NE(nested.find("calib.yaml:2: image.height: missing required key"), std::string::npos)
      << nested;
}

TEST(Calibration, ImpossibleValuesNameTheField) {
  EXPECT_NE(error_of(replace_once(kValid, "a: 0.030", "a: -0.030"))
                .find("calib.yaml:3: mirror.a: must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kValid, "focal_px: 300.0", "focal_px: abc"))
                .find("calib.yaml:4: focal_px: expected a finite number"),
            std::string::npos);
  // a f / b = 450 px: an outer radius of 480 px looks past the mirror's asymptote.
  EXPECT_NE(error_of(replace_once(kValid, "[40.0, 230.0]", "[40.0, 480.0]"))
                .find("calib.yaml:6: valid_radius_px:"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kValid, "[0.01, 0.0]", "[-3.0, 0.0]"))
                .find("calib.yaml:7: distortion:"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kValid, "model: hyperboloid", "model: pinhole"))
                .find("calib.yaml:1: model: unsupported"),
            std::string::npos);
  EXPECT_NE(error_of(replace_once(kValid, "[320.0, 240.0]", "[320.0]"))
                .find("principal_point: expected [x, y]"),
            std::string::npos);
}

// Sizes and angles a camera cannot have are refused before anything is allocated (a 2e9-pixel
// image went to OpenCV's allocator as an internal error).
TEST(Calibration, ImpossibleSizesAndAnglesAreRefused) {
  const auto expect = [](const std::string& text, const std::string& needle) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  };
  expect(replace_once(kValid, "width: 640", "width: 2000000000"),
         "image: at most 16384 px a side (got 2e+09 x 480)");
  expect(replace_once(kValid, "width: 640, height: 480", "width: 16000, height: 16000"),
         "image: at most 64 Mpx (got 16000 x 16000)");
  expect(replace_once(kValid, "width: 640", "width: 640.5"),
         "image: width and height must be whole pixels");
  expect(replace_once(kValid, "width: 640", "width: 0"), "image: width and height must be > 0");
  expect(replace_once(kValid, "yaw_deg: 90.0", "yaw_deg: 1e308"),
         "mount.yaw_deg: magnitude at most 360 degrees");
  expect(replace_once(kValid, "height_m: 0.8", "height_m: 1e9"),
         "mount.height_m: must be between 0.05 and 100 m");
}

// Models without usable rays (the reliability cases D14): a mirror flattened to a line, a focal
// length of 1e-300, a polynomial whose rays all point up, a camera 1e-300 m above the floor.
TEST(Calibration, DegenerateModelsAreRefused) {
  const auto expect = [](const std::string& text, const std::string& needle) {
    const std::string msg = error_of(text);
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  };
  expect(replace_once(kValid, "b: 0.020", "b: 1e-300"),
         "calib.yaml:3: mirror.b: b / a must be between 0.001 and 1000 (a degenerate mirror)");
  expect(replace_once(kValid, "height_m: 0.8", "height_m: 1e-300"),
         "mount.height_m: must be between 0.05 and 100 m");
  const std::string mei = R"(model: mei
mei: {xi: 0.85, fx: 16.05, fy: 16.05, skew: 0.0, cx: 32.0, cy: 24.0, k1: -0.01, k2: 0.002, p1: 0.0, p2: 0.0}
image: {width: 64, height: 48}
valid_radius_px: [3.0, 23.0]
)";
  EXPECT_NO_THROW(parse_calibration(mei, "calib.yaml"));
  expect(replace_once(mei, "fx: 16.05", "fx: 1e-300"),
         "calib.yaml: model: the model maps a radian to");
  const std::string ocam = R"(model: ocam
ocam:
  ss: [-100, 0, 1, 1, 1]
  invpol: [237.644448, 296.943487, 247.780197, 251.635687, 280.474344, 405.546854, 591.380180, 619.739436, 397.924565, 139.046680, 20.227529]
  center_row_col: [383.6, 511.3]
  affine: [1.0004, 0.0011, -0.0007]
image: {width: 1024, height: 768}
valid_radius_px: [60.0, 370.0]
)";
  expect(ocam, "a degenerate model");
}

TEST(Calibration, MalformedYamlAndMissingFile) {
  const std::string msg = error_of("model: hyperboloid\nimage: {width: 640, height: 480\n");
  EXPECT_TRUE(std::regex_search(msg, std::regex("^calib\\.yaml:[0-9]+: malformed YAML"))) << msg;
  EXPECT_NE(error_of("- 1\n- 2\n").find("must be a YAML map"), std::string::npos);
  try {
    load_calibration("/nonexistent/calib.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/calib.yaml: cannot open file");
  }
}

}  // namespace
}  // namespace omninav

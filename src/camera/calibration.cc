#include "camera/calibration.h"

#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/yaml_util.h"

namespace omninav {

extern const std::vector<std::pair<std::string_view, std::string_view>> kBuiltinCalibrations;

Rigid3d CameraMount::robot_from_cam() const {
  return {rotation_z(yaw_rad), Eigen::Vector3d(0.0, 0.0, height_m)};
}

std::string builtin_calibration_text(const std::string& name) {
  for (const auto& [stem, text] : kBuiltinCalibrations) {
    if (stem == name) return std::string(text);
  }
  return {};
}

namespace {

Calibration parse_root(const YamlField& root) {
  root.check_keys({"model", "image", "mirror", "focal_px", "principal_point", "valid_radius_px"},
                  {"distortion", "mount"});
  const YamlField model = root["model"];
  model.require(model.as_string() == "hyperboloid",
                "unsupported model '" + model.as_string() + "' (supported: hyperboloid)");

  Calibration calib;
  HyperboloidCamera& cam = calib.camera;
  const YamlField image = root["image"];
  image.check_keys({"width", "height"});
  cam.width_px = image["width"].as_int();
  cam.height_px = image["height"].as_int();
  image["width"].require(cam.width_px > 0, "must be > 0");
  image["height"].require(cam.height_px > 0, "must be > 0");

  const YamlField mirror = root["mirror"];
  mirror.check_keys({"a", "b"});
  cam.a_m = mirror["a"].as_positive();
  cam.b_m = mirror["b"].as_positive();
  cam.focal_px = root["focal_px"].as_positive();
  cam.principal_point_px = root["principal_point"].as_vec2();
  const Eigen::Vector2d radii = root["valid_radius_px"].as_vec2();
  cam.min_radius_px = radii.x();
  cam.max_radius_px = radii.y();
  if (root.has("distortion")) {
    const Eigen::Vector2d k = root["distortion"].as_vec2();
    cam.k1 = k.x();
    cam.k2 = k.y();
  }
  if (root.has("mount")) {
    const YamlField mount = root["mount"];
    mount.check_keys({"height_m"}, {"yaw_deg"});
    calib.mount.height_m = mount["height_m"].as_positive();
    if (mount.has("yaw_deg")) calib.mount.yaw_rad = mount["yaw_deg"].as_double() * M_PI / 180.0;
  }

  if (const auto problem = cam.find_problem()) {
    // Point at the offending field's line where it has one of its own.
    const std::string& field = problem->field;
    const std::string top = field.substr(0, field.find('.'));
    int line = root.line();
    if (root.has(top)) line = root[top].line();
    throw_input_error(root.file(), line, field, problem->reason);
  }
  return calib;
}

}  // namespace

Calibration parse_calibration(const std::string& yaml_text, const std::string& display_name) {
  Calibration calib = parse_root(load_yaml_string(yaml_text, display_name));
  calib.source = display_name;
  return calib;
}

Calibration load_calibration(const std::string& file_or_name) {
  const std::string builtin = builtin_calibration_text(file_or_name);
  if (!builtin.empty() && !std::filesystem::exists(file_or_name)) {
    return parse_calibration(builtin, "builtin:" + file_or_name);
  }
  Calibration calib = parse_root(load_yaml_file(file_or_name));
  calib.source = file_or_name;
  return calib;
}

}  // namespace omninav

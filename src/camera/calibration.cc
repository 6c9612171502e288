#include "camera/calibration.h"

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "camera/foreign_calibration.h"
#include "camera/image.h"
#include "common/error.h"
#include "common/text_parse.h"
#include "common/units.h"
#include "common/yaml_util.h"

namespace omninav {

extern const std::vector<std::pair<std::string_view, std::string_view>> kBuiltinCalibrations;

Rigid3d CameraMount::robot_from_cam() const {
  return {rotation_z(yaw_rad), Eigen::Vector3d(0.0, 0.0, height_m)};
}

Eigen::Vector3d CameraMount::forward_in_cam() const {
  return robot_from_cam().rotation.transpose() * Eigen::Vector3d::UnitX();
}

std::optional<Eigen::Vector3d> CameraMount::floor_point_in_cam(const Eigen::Vector3d& ray_cam,
                                                               double min_depression_rad) const {
  // The camera is mounted z-up: the floor is z = -height_m in its frame, whatever the yaw.
  const double down = -ray_cam.z();
  if (!(down > 0.0) || down < std::sin(min_depression_rad) * ray_cam.norm()) return std::nullopt;
  return ray_cam * (height_m / down);
}

Eigen::Vector3d CameraMount::up_in_cam() const {
  return robot_from_cam().rotation.transpose() * Eigen::Vector3d::UnitZ();
}

std::string builtin_calibration_text(const std::string& name) {
  for (const auto& [stem, text] : kBuiltinCalibrations) {
    if (stem == name) return std::string(text);
  }
  return {};
}

namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? file : (fs::path(base_dir) / p).lexically_normal().string();
}

// A file referenced from the YAML: its resolved path, or an error at the referring field.
// The error at the referring field for a file that is not there: `ec` (from the filesystem query)
// tells a link loop or an unreadable folder from a missing file.
[[noreturn]] void fail_missing(const YamlField& field, const std::string& path,
                               const std::error_code& ec) {
  if (ec && ec != std::errc::no_such_file_or_directory)
    field.fail("cannot open '" + path + "': " + ec.message());
  field.fail("no such file '" + path + "'");
}

std::string existing_file(const YamlField& field, const std::string& base_dir) {
  const std::string path = resolve(base_dir, field.as_string());
  std::error_code ec;  // a link loop is told, not thrown as a filesystem error
  if (fs::is_regular_file(path, ec)) return path;
  if (ec && ec != std::errc::no_such_file_or_directory) fail_missing(field, path, ec);
  std::error_code exists_ec;
  if (fs::exists(path, exists_ec))  // a FIFO, a folder, a device
    field.fail("not a regular file '" + path + "'");
  fail_missing(field, path, ec);
}

// Everything a calibration says about the image besides the model.
struct ImageRegion {
  std::optional<ImageSize> size;
  std::optional<Eigen::Vector2d> radii;  // valid_radius_px
  cv::Mat mask;                          // 255 = usable
};

CameraMount parse_mount(const YamlField& root) {
  CameraMount mount;
  if (!root.has("mount")) return mount;
  const YamlField m = root["mount"];
  m.check_keys({"height_m"}, {"yaw_deg"});
  mount.height_m = m["height_m"].as_positive();
  m["height_m"].require(mount.height_m >= kMinMountHeightM && mount.height_m <= kMaxMountHeightM,
                        "must be between 0.05 and 100 m");
  if (m.has("yaw_deg")) {
    const double yaw_deg = m["yaw_deg"].as_double();
    m["yaw_deg"].require(std::abs(yaw_deg) <= 360.0, "magnitude at most 360 degrees");
    mount.yaw_rad = yaw_deg * kRadPerDeg;
  }
  return mount;
}

std::optional<ImageSize> parse_image_size(const YamlField& root) {
  if (!root.has("image")) return std::nullopt;
  const YamlField image = root["image"];
  image.check_keys({"width", "height"});
  const double width = image["width"].as_double(), height = image["height"].as_double();
  const std::string problem = image_size_problem(width, height);
  image.require(problem.empty(), problem);
  return ImageSize{static_cast<int>(width), static_cast<int>(height)};
}

cv::Mat parse_mask(const YamlField& root, const std::string& base_dir) {
  if (!root.has("mask")) {
    if (root.has("mask_usable")) root["mask_usable"].fail("given without a mask");
    return {};
  }
  const YamlField field = root["mask"];
  const std::string path = resolve(base_dir, field.as_string());
  std::error_code ec;  // a link loop is told, not thrown as a filesystem error
  if (!fs::exists(path, ec)) fail_missing(field, path, ec);
  cv::Mat mask;
  try {
    mask = read_grey_image(path);
  } catch (const InputError& e) {
    field.fail(std::string("cannot read image ") + e.what());
  }
  bool usable_white = true;
  if (root.has("mask_usable")) {
    const YamlField usable = root["mask_usable"];
    const std::string v = usable.as_string();
    usable.require(v == "white" || v == "black", "must be white or black (got '" + v + "')");
    usable_white = v == "white";
  }
  return usable_white ? (mask > 127) : (mask <= 127);
}

ImageRegion parse_region(const YamlField& root, const std::string& base_dir) {
  ImageRegion region;
  region.size = parse_image_size(root);
  if (root.has("valid_radius_px")) region.radii = root["valid_radius_px"].as_vec2();
  region.mask = parse_mask(root, base_dir);
  return region;
}

// The field to blame for a model problem: the deepest of "top.sub" that the YAML has, at its
// own line ("ocam.ss" at the ss line, not only "ocam").
[[noreturn]] void fail_model(const YamlField& root, const ModelProblem& problem) {
  const std::string reason = problem.reason.empty() ? "invalid" : problem.reason;
  const size_t dot = problem.field.find('.');
  const std::string top = problem.field.substr(0, dot);
  if (root.has(top)) {
    const YamlField field = root[top];
    if (dot != std::string::npos && field.is_map()) {
      const std::string sub = problem.field.substr(dot + 1);
      if (field.has(sub)) field[sub].fail(reason);
    }
    field.fail(reason);
  }
  throw_input_error(root.file(), root.line(), problem.field, reason);
}

HyperboloidModel parse_hyperboloid(const YamlField& root) {
  root.check_keys({"model", "image", "mirror", "focal_px", "principal_point", "valid_radius_px"},
                  {"distortion", "mount", "mask", "mask_usable"});
  HyperboloidModel m;
  const YamlField mirror = root["mirror"];
  mirror.check_keys({"a", "b"});
  m.a_m = mirror["a"].as_positive();
  m.b_m = mirror["b"].as_positive();
  // A mirror flattened to a plane or a line (b or a vanishing beside the other) has no single
  // viewpoint the model can use.
  mirror["b"].require(m.b_m >= kMinMirrorRatio * m.a_m && m.b_m <= m.a_m / kMinMirrorRatio,
                      "b / a must be between 0.001 and 1000 (a degenerate mirror)");
  m.focal_px = root["focal_px"].as_positive();
  m.principal_point_px = root["principal_point"].as_vec2();
  if (root.has("distortion")) {
    const Eigen::Vector2d k = root["distortion"].as_vec2();
    m.k1 = k.x();
    m.k2 = k.y();
  }
  return m;
}

MeiModel parse_mei_inline(const YamlField& node) {
  node.check_keys({"xi", "fx", "fy", "cx", "cy"}, {"skew", "k1", "k2", "p1", "p2"});
  MeiModel m;
  m.xi = node["xi"].as_nonnegative();
  m.fx = node["fx"].as_positive();
  m.fy = node["fy"].as_positive();
  m.cx = node["cx"].as_double();
  m.cy = node["cy"].as_double();
  const auto optional = [&](const char* key, double& v) {
    if (node.has(key)) v = node[key].as_double();
  };
  optional("skew", m.skew);
  optional("k1", m.k1);
  optional("k2", m.k2);
  optional("p1", m.p1);
  optional("p2", m.p2);
  return m;
}

std::vector<double> parse_coefficients(const YamlField& node) {
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) out.push_back(node.at(i).as_double());
  return out;
}

OcamModel parse_ocam_inline(const YamlField& node) {
  node.check_keys({"ss", "center_row_col", "affine"}, {"invpol"});
  OcamModel m;
  m.ss = parse_coefficients(node["ss"]);
  if (node.has("invpol")) m.invpol = parse_coefficients(node["invpol"]);
  const Eigen::Vector2d center = node["center_row_col"].as_vec2();
  m.xc_row = center.x();
  m.yc_col = center.y();
  const Eigen::Vector3d affine = node["affine"].as_vec3();
  m.c = affine.x();
  m.d = affine.y();
  m.e = affine.z();
  return m;
}

// The image size: from the calibration's own `image` key, or the referenced file's; both must
// agree when both are given.
ImageSize settle_size(const YamlField& root, const std::optional<ImageSize>& own,
                      const std::optional<ImageSize>& from_file, const std::string& file_field) {
  if (own && from_file &&
      (own->width_px != from_file->width_px || own->height_px != from_file->height_px)) {
    root["image"].fail("differs from the size in " + file_field + " (" +
                       std::to_string(from_file->width_px) + "x" +
                       std::to_string(from_file->height_px) + ")");
  }
  if (own) return *own;
  if (from_file) return *from_file;
  root.fail("image: missing required key (the image size: image: {width: W, height: H})");
}

Camera build_camera(const YamlField& root, Camera::Model model, const ImageSize& size,
                    const ImageRegion& region) {
  std::optional<Annulus> annulus;
  const Eigen::Vector2d center = std::visit([](const auto& m) { return m.center_px(); }, model);
  if (region.radii) {
    const YamlField field = root["valid_radius_px"];
    field.require(region.radii->x() >= 0.0 && region.radii->x() < region.radii->y(),
                  "must be [inner, outer] with 0 <= inner < outer");
    annulus = Annulus{center, region.radii->x(), region.radii->y()};
  }
  if (!region.mask.empty() &&
      (region.mask.cols != size.width_px || region.mask.rows != size.height_px)) {
    root["mask"].fail("is " + std::to_string(region.mask.cols) + "x" +
                      std::to_string(region.mask.rows) + ", the image is " +
                      std::to_string(size.width_px) + "x" + std::to_string(size.height_px));
  }
  Camera camera(std::move(model), size.width_px, size.height_px, annulus, region.mask);
  if (cv::countNonZero(camera.valid_mask()) == 0) {
    root.fail(
        "no pixel is valid: the annulus, the mask and the model's domain do not overlap in "
        "the image");
  }
  return camera;
}

// A model whose parameters come from a toolbox's file (`file_key`, relative to the calibration)
// or inline (`model_key: {...}`): exactly one of the two. The image size may come from either.
template <typename Model, typename ReadFile, typename ParseInline>
Camera parse_model_with_file(const YamlField& root, const std::string& base_dir,
                             const std::string& model_key, const std::string& file_key,
                             ReadFile read_file, ParseInline parse_inline) {
  root.check_keys(
      {"model"}, {file_key, model_key, "image", "valid_radius_px", "mask", "mask_usable", "mount"});
  root.require(
      root.has(file_key) != root.has(model_key),
      "model " + model_key + " needs exactly one of " + file_key + " or " + model_key + ": {...}");
  Model m;
  std::optional<ImageSize> file_size;
  if (root.has(file_key)) {
    std::tie(m, file_size) = read_file(existing_file(root[file_key], base_dir));
  } else {
    m = parse_inline(root[model_key]);
    if (const auto problem = m.find_problem()) fail_model(root, *problem);
  }
  const ImageRegion region = parse_region(root, base_dir);
  const ImageSize size = settle_size(root, region.size, file_size, file_key);
  if constexpr (std::is_same_v<Model, OcamModel>) m.set_domain(size.width_px, size.height_px);
  return build_camera(root, m, size, region);
}

Camera parse_camera(const YamlField& root, const std::string& base_dir) {
  const YamlField model_field = root["model"];
  const std::string model = model_field.as_string();
  if (model == "hyperboloid") {
    HyperboloidModel m = parse_hyperboloid(root);
    const ImageRegion region = parse_region(root, base_dir);
    const Eigen::Vector2d radii = *region.radii;
    root["valid_radius_px"].require(radii.x() >= 0.0 && radii.x() < radii.y(),
                                    "must be [inner, outer] with 0 <= inner < outer");
    if (!(m.principal_point_px.x() >= 0.0 && m.principal_point_px.x() <= region.size->width_px &&
          m.principal_point_px.y() >= 0.0 && m.principal_point_px.y() <= region.size->height_px)) {
      root["principal_point"].fail("must lie inside the image");
    }
    if (const auto problem = m.find_problem(radii.y())) fail_model(root, *problem);
    return build_camera(root, m, *region.size, region);
  }
  if (model == "mei") {
    return parse_model_with_file<MeiModel>(
        root, base_dir, "mei", "opencv_file",
        [](const std::string& path) {
          const OpencvOmnidirFile file = read_opencv_omnidir_file(path);
          return std::pair(file.model, file.image);
        },
        parse_mei_inline);
  }
  if (model == "ocam") {
    return parse_model_with_file<OcamModel>(
        root, base_dir, "ocam", "ocam_file",
        [](const std::string& path) {
          const OcamFile file = read_ocam_file(path);
          return std::pair(file.model, std::optional(file.image));
        },
        parse_ocam_inline);
  }
  model_field.fail("unsupported model '" + model + "' (supported: hyperboloid, mei, ocam)");
}

Calibration parse_root(const YamlField& root, const std::string& base_dir) {
  Calibration calib;
  calib.camera = parse_camera(root, base_dir);
  calib.mount = parse_mount(root);
  return calib;
}

// A toolbox's file given directly: the model's domain inside the image is the valid region, the
// mount is the default one (docs/reference/calibration.md: wrap it in an omninav YAML to add a
// mask, an annulus or the mount).
Calibration foreign_calibration(const std::string& path, CalibrationKind kind) {
  Calibration calib;
  if (kind == CalibrationKind::kOcamResults) {
    OcamFile file = read_ocam_file(path);
    calib.camera = Camera(file.model, file.image.width_px, file.image.height_px);
  } else {
    const OpencvOmnidirFile file = read_opencv_omnidir_file(path);
    if (!file.image) {
      throw_input_error(path, 0, "image_width",
                        "missing: the image size is needed; write an omninav YAML with model: mei, "
                        "opencv_file: and image: {width, height}");
    }
    calib.camera = Camera(file.model, file.image->width_px, file.image->height_px);
  }
  if (cv::countNonZero(calib.camera.valid_mask()) == 0) {
    throw_input_error(path, 0, "", "no pixel of the image is in the model's domain");
  }
  return calib;
}

void emit_number(std::ostream& out, double v) {
  out << std::setprecision(17) << v;
}

// A model that maps a radian to less than a pixel or to more than the widest image has no
// usable rays (a focal length of 1e-300, a polynomial whose rays all point up): refused, naming
// the file.
void check_usable_model(const Calibration& calib) {
  const double scale = calib.camera.median_pixels_per_radian();
  if (!(scale >= kMinPixelsPerRadian && scale <= kMaxPixelsPerRadian)) {
    std::ostringstream what;
    what << "the model maps a radian to " << scale << " px in the valid region (expected "
         << kMinPixelsPerRadian << " to " << kMaxPixelsPerRadian << "): a degenerate model";
    throw_input_error(calib.source, 0, "model", what.str());
  }
}

}  // namespace

Calibration parse_calibration(const std::string& yaml_text, const std::string& display_name,
                              const std::string& base_dir) {
  Calibration calib = parse_root(load_yaml_string(yaml_text, display_name), base_dir);
  calib.source = display_name;
  check_usable_model(calib);
  return calib;
}

std::optional<Eigen::Vector2d> floor_point_pixel(const Calibration& calib,
                                                 const Eigen::Vector2d& robot_xy) {
  const Rigid3d cam_from_robot = calib.mount.robot_from_cam().inverse();
  return calib.camera.project(cam_from_robot * Eigen::Vector3d(robot_xy.x(), robot_xy.y(), 0.0));
}

Calibration load_calibration(const std::string& file_or_name) {
  const std::string builtin = builtin_calibration_text(file_or_name);
  std::error_code ec;  // a link loop is read_text_file's error to tell
  if (!builtin.empty() && !fs::exists(file_or_name, ec) && ec.value() != ELOOP) {
    return parse_calibration(builtin, "builtin:" + file_or_name);
  }
  const std::string text = read_text_file(file_or_name);
  const CalibrationKind kind = detect_calibration_kind(text);
  Calibration calib =
      kind == CalibrationKind::kOmninavYaml
          ? parse_calibration(text, file_or_name, fs::path(file_or_name).parent_path().string())
          : foreign_calibration(file_or_name, kind);
  calib.source = file_or_name;
  check_usable_model(calib);
  return calib;
}

std::string format_calibration_yaml(const Calibration& calib, const std::string& mask_file) {
  std::ostringstream out;
  out << std::setprecision(17);
  const Camera& cam = calib.camera;
  out << "model: " << cam.model_name() << "\n";
  out << "image: {width: " << cam.width_px() << ", height: " << cam.height_px() << "}\n";
  if (const auto* h = std::get_if<HyperboloidModel>(&cam.model())) {
    out << "mirror: {a: " << h->a_m << ", b: " << h->b_m << "}\n";
    out << "focal_px: " << h->focal_px << "\n";
    out << "principal_point: [" << h->principal_point_px.x() << ", " << h->principal_point_px.y()
        << "]\n";
    out << "distortion: [" << h->k1 << ", " << h->k2 << "]\n";
  } else if (const auto* m = std::get_if<MeiModel>(&cam.model())) {
    out << "mei: {xi: " << m->xi << ", fx: " << m->fx << ", fy: " << m->fy << ", skew: " << m->skew
        << ", cx: " << m->cx << ", cy: " << m->cy << ", k1: " << m->k1 << ", k2: " << m->k2
        << ", p1: " << m->p1 << ", p2: " << m->p2 << "}\n";
  } else if (const auto* o = std::get_if<OcamModel>(&cam.model())) {
    const auto list = [&](const std::vector<double>& v) {
      out << "[";
      for (size_t i = 0; i < v.size(); ++i) {
        if (i) out << ", ";
        emit_number(out, v[i]);
      }
      out << "]";
    };
    out << "ocam:\n  ss: ";
    list(o->ss);
    out << "\n  invpol: ";
    list(o->invpol);
    out << "\n  center_row_col: [" << o->xc_row << ", " << o->yc_col << "]\n";
    out << "  affine: [" << o->c << ", " << o->d << ", " << o->e << "]\n";
  }
  if (const auto& a = cam.annulus()) {
    out << "valid_radius_px: [" << a->inner_px << ", " << a->outer_px << "]\n";
  }
  if (!mask_file.empty()) out << "mask: " << mask_file << "\n";
  out << "mount: {height_m: " << calib.mount.height_m
      << ", yaw_deg: " << calib.mount.yaw_rad * kDegPerRad << "}\n";
  return out.str();
}

}  // namespace omninav

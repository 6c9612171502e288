// omninav's Python module (_omninav, wrapped by the package omninav/__init__.py): calibrations and
// their cameras on numpy arrays, one leg through the perception pipeline, the image reader.
// InputError becomes omninav.InputError (a ValueError) with the CLI's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <variant>
#include <vector>

#include "camera/calibration.h"
#include "camera/image.h"
#include "common/error.h"
#include "common/options.h"
#include "pipeline/leg_io.h"
#include "pipeline/process_leg.h"
#include "report/drawing.h"

namespace py = pybind11;

namespace omninav {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An (N, cols) array of doubles, or an InputError naming `what`; a 1-D array of `cols` values is
// one row.
Array rows_of(Array a, py::ssize_t cols, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == cols) return a.reshape({py::ssize_t{1}, cols});
  if (a.ndim() != 2 || a.shape(1) != cols) {
    throw InputError(std::string(what) + ": expected an array of shape (N, " +
                     std::to_string(cols) + ")");
  }
  return a;
}

// Each row of `in_rows` (an (N, In) array, named `what` in errors) through `f`, a vector of In
// -> an optional vector of Out: an (N, Out) array, NaN rows where f gives none.
template <int In, int Out, typename F>
Array map_rows(const Array& in_rows, const char* what, F&& f) {
  const Array in = rows_of(in_rows, In, what);
  const auto p = in.unchecked<2>();
  Array out({in.shape(0), py::ssize_t{Out}});
  auto r = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    Eigen::Matrix<double, In, 1> v;
    for (int k = 0; k < In; ++k) v(k) = p(i, k);
    const auto mapped = f(v);
    for (int k = 0; k < Out; ++k) r(i, k) = mapped ? (*mapped)(k) : kNaN;
  }
  return out;
}

// unproject: (N, 2) pixels (column, row) -> (N, 3) unit rays, NaN rows outside the valid region.
Array unproject_rows(const Camera& camera, const Array& pixels) {
  return map_rows<2, 3>(pixels, "pixels",
                        [&](const Eigen::Vector2d& v) { return camera.unproject(v); });
}

// project: (N, 3) points in the camera frame -> (N, 2) pixels, NaN rows where there is none.
Array project_rows(const Camera& camera, const Array& points) {
  return map_rows<3, 2>(points, "points",
                        [&](const Eigen::Vector3d& v) { return camera.project(v); });
}

// A numpy image as 8-bit grey: (H, W) uint8 as it is, (H, W, 3) uint8 as RGB (numpy's
// convention), (H, W) uint16 scaled as omninav's reader scales 16-bit files.
cv::Mat grey_of(const py::array& image, size_t index) {
  const std::string name = "images[" + std::to_string(index) + "]";
  const py::buffer_info info = image.request();
  const bool u8 = info.format == py::format_descriptor<uint8_t>::format();
  const bool u16 = info.format == py::format_descriptor<uint16_t>::format();
  const bool grey = info.ndim == 2, rgb = info.ndim == 3 && info.shape[2] == 3;
  if (!((u8 && (grey || rgb)) || (u16 && grey))) {
    throw InputError(name + ": expected an (H, W) uint8 or uint16 or an (H, W, 3) uint8 array");
  }
  const py::array contiguous = py::array::ensure(image, py::array::c_style);
  const int rows = static_cast<int>(info.shape[0]), cols = static_cast<int>(info.shape[1]);
  const int type = u16 ? CV_16UC1 : (rgb ? CV_8UC3 : CV_8UC1);
  const cv::Mat view(rows, cols, type, const_cast<void*>(contiguous.data()));
  if (rgb) {
    cv::Mat out;
    cv::cvtColor(view, out, cv::COLOR_RGB2GRAY);
    return out;
  }
  return to_gray8(view.clone());
}

// The images of a leg: a folder (as `omninav process --images`) or a list of arrays.
Leg leg_of(const py::object& images, const Calibration& calib) {
  if (py::isinstance<py::str>(images) || py::hasattr(images, "__fspath__")) {
    return load_leg_images(py::cast<std::filesystem::path>(images), calib.camera);
  }
  Leg leg;
  size_t index = 0;
  for (const py::handle item : images) {
    cv::Mat grey = grey_of(py::cast<py::array>(item), index);
    const std::string name = "images[" + std::to_string(index) + "]";
    check_image_size(grey, calib.camera, name);
    leg.images.push_back(std::move(grey));
    leg.names.push_back(name);
    ++index;
  }
  if (leg.images.size() < 2) throw InputError("images: a leg needs at least two images");
  return leg;
}

// The pipeline's options as `omninav process` starts them, with `settings` ({"pipeline.x.y":
// value}, the names `omninav options` lists) applied and checked.
PipelineOptions options_of(const py::dict& settings, uint64_t seed) {
  PipelineOptions options;
  OptionTable table;
  table.nest("pipeline", &options);
  std::vector<Setting> list;
  for (const auto& [key, value] : settings) {
    std::string text = py::isinstance<py::bool_>(value) ? (value.cast<bool>() ? "true" : "false")
                                                        : py::str(value).cast<std::string>();
    list.push_back({py::str(key).cast<std::string>(), text, "settings"});
  }
  apply_settings(table, list);
  options.motion.ransac.seed = seed;
  options.check();
  return options;
}

py::object json_of(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// (N, 4, 4) cam0_from_camk transforms, NaN where a frame was not estimated.
Array poses_of(const LegMotion& motion) {
  Array poses({static_cast<py::ssize_t>(motion.frames.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto r = poses.mutable_unchecked<3>();
  for (size_t k = 0; k < motion.frames.size(); ++k) {
    const auto& pose = motion.frames[k].cam0_from_camk;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        double v = kNaN;
        if (pose)
          v = i == 3 ? (j == 3 ? 1.0 : 0.0)
                     : (j == 3 ? pose->translation(i) : pose->rotation(i, j));
        r(k, i, j) = v;
      }
    }
  }
  return poses;
}

Array points_of(const std::vector<Eigen::Vector3d>& points) {
  Array out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto r = out.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) r(i, k) = points[i](k);
  return out;
}

py::dict result_of(const Leg& leg, const LegResult& result) {
  py::dict out;
  out["status"] = to_string(result.motion.status);
  out["motion"] = json_of(motion_json(leg, result));
  out["decision"] = json_of(decision_json(result));
  out["cam0_from_camk"] = poses_of(result.motion);
  std::vector<Eigen::Vector3d> edge_points;
  Array sigma({static_cast<py::ssize_t>(result.edges.points.size())});
  auto s = sigma.mutable_unchecked<1>();
  for (size_t i = 0; i < result.edges.points.size(); ++i) {
    edge_points.push_back(result.edges.points[i].position);
    s(i) = result.edges.points[i].depth_sigma;
  }
  out["edge_points"] = points_of(edge_points);
  out["edge_depth_sigma"] = sigma;
  out["plane_points"] = points_of(result.plane_points);
  out["heading_change_deg"] = result.decision.heading_change_rad * 180.0 / M_PI;
  return out;
}

py::dict process(const py::object& images, const Calibration& calib, double distance_m,
                 const py::dict& settings, uint64_t seed, double robot_radius_m) {
  check_leg_distance(distance_m, "distance_m");
  const PipelineOptions options = options_of(settings, seed);
  const RobotGeometry robot{robot_radius_m};
  robot.check();
  Leg leg = leg_of(images, calib);
  leg.odometry_m = equally_spaced_odometry(distance_m, static_cast<int>(leg.images.size()));
  LegResult result;
  {
    py::gil_scoped_release release;
    result = process_leg(leg, calib, robot, options);
  }
  return result_of(leg, result);
}

py::array image_array(const std::filesystem::path& file) {
  const cv::Mat grey = read_grey_image(file);
  py::array_t<uint8_t> out({grey.rows, grey.cols});
  for (int r = 0; r < grey.rows; ++r)
    std::memcpy(out.mutable_data(r, 0), grey.ptr(r), static_cast<size_t>(grey.cols));
  return out;
}

}  // namespace
}  // namespace omninav

PYBIND11_MODULE(_omninav, m) {
  using namespace omninav;
  m.doc() = "omninav: omnidirectional-camera navigation (the C++ library's Python binding)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  py::class_<Camera>(m, "Camera", "A calibrated camera: pixels <-> unit rays (camera frame)")
      .def_property_readonly("model", [](const Camera& c) { return std::string(c.model_name()); })
      .def_property_readonly("width", &Camera::width_px)
      .def_property_readonly("height", &Camera::height_px)
      .def_property_readonly("center",
                             [](const Camera& c) {
                               const Eigen::Vector2d p = c.center_px();
                               return py::make_tuple(p.x(), p.y());
                             })
      .def("unproject", &unproject_rows, py::arg("pixels"),
           "(N, 2) pixels (column, row) -> (N, 3) unit rays; NaN rows outside the valid region")
      .def("project", &project_rows, py::arg("points"),
           "(N, 3) points in the camera frame -> (N, 2) pixels; NaN rows where there is none")
      .def(
          "valid_mask",
          [](const Camera& c) {
            const cv::Mat mask = c.valid_mask();
            py::array_t<bool> out({mask.rows, mask.cols});
            for (int r = 0; r < mask.rows; ++r)
              for (int col = 0; col < mask.cols; ++col)
                *out.mutable_data(r, col) = mask.at<uint8_t>(r, col) != 0;
            return out;
          },
          "(H, W) bool: the pixels the model unprojects");

  py::class_<Calibration>(m, "Calibration", "A camera and how it sits on the robot")
      .def_readonly("camera", &Calibration::camera)
      .def_property_readonly("mount_height_m",
                             [](const Calibration& c) { return c.mount.height_m; })
      .def_property_readonly("mount_yaw_deg",
                             [](const Calibration& c) { return c.mount.yaw_rad * 180.0 / M_PI; })
      .def_readonly("source", &Calibration::source)
      .def("__repr__", [](const Calibration& c) {
        return "<omninav.Calibration " + c.source + ": " + std::string(c.camera.model_name()) +
               " " + std::to_string(c.camera.width_px()) + "x" +
               std::to_string(c.camera.height_px()) + ">";
      });

  m.def("load_calibration", &load_calibration, py::arg("path"),
        "A calibration file (omninav YAML, OpenCV omnidir, OCamCalib) or a built-in name");
  m.def("read_image", &image_array, py::arg("path"),
        "An image file as omninav reads it: (H, W) uint8 grey");
  m.def("_process_leg", &process, py::arg("images"), py::arg("calib"), py::arg("distance_m"),
        py::arg("settings"), py::arg("seed"), py::arg("robot_radius_m"));
  m.attr("_edge_point_rgb") =
      py::make_tuple(report::kEdgePointRgb.r, report::kEdgePointRgb.g, report::kEdgePointRgb.b);
  m.attr("__version__") = OMNINAV_VERSION;
}

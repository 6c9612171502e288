#include "pipeline/leg_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "camera/image.h"
#include "common/error.h"
#include "common/json_text.h"
#include "common/units.h"

namespace omninav {

void check_image_size(const cv::Mat& image, const Camera& camera, const std::string& name) {
  if (image.cols != camera.width_px() || image.rows != camera.height_px()) {
    throw_input_error(name, 0, "",
                      "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                          " but the calibration's image.width x image.height is " +
                          std::to_string(camera.width_px()) + "x" +
                          std::to_string(camera.height_px()));
  }
}

void check_leg_distance(double metres, const std::string& field) {
  if (metres >= kMinLegDistanceM && metres <= kMaxLegDistanceM) return;
  std::ostringstream got;
  got << metres;
  throw InputError(field + ": must be 0.001 to 1000 metres, got " + got.str());
}

Leg load_leg_images(const std::filesystem::path& dir, const Camera& camera) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw_input_error(dir.string(), 0, "images folder", "not a directory");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    // Hidden files (such as another writer's temporary files) are not images of the leg.
    if (entry.path().filename().string().front() == '.') continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".pgm") continue;
    // An image's name on anything but a file would silently change the leg's spacing.
    std::error_code type_ec;
    if (!entry.is_regular_file(type_ec)) {
      throw_input_error(entry.path().string(), 0, "images folder",
                        "not a regular file (a directory, a FIFO, a device, or a dangling or "
                        "looping link)");
    }
    files.push_back(entry.path());
  }
  if (ec)
    throw_input_error(dir.string(), 0, "images folder", "cannot list directory: " + ec.message());
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  if (files.size() < 2) {
    throw_input_error(
        dir.string(), 0, "images folder",
        "needs at least two PNG, JPEG or PGM images (found " + std::to_string(files.size()) + ")");
  }
  Leg leg;
  for (const fs::path& file : files) {
    cv::Mat image = read_grey_image(file);
    check_image_size(image, camera, file.string());
    leg.images.push_back(std::move(image));
    leg.names.push_back(file.filename().string());
  }
  return leg;
}

Leg load_video_leg(const std::filesystem::path& file, const Camera& camera, int every) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw_input_error(file.string(), 0, "video file", "not a file");
  if (every < 1) throw_input_error("", 0, "every", "must be at least 1");
  // FFmpeg only: OpenCV's other backends (GStreamer, image sequences) print their own errors on
  // a file they cannot read.
  cv::VideoCapture video(file.string(), cv::CAP_FFMPEG);
  if (!video.isOpened()) {
    throw_input_error(file.string(), 0, "", "cannot open as a video (OpenCV with FFmpeg)");
  }
  Leg leg;
  cv::Mat frame;
  for (int index = 0; video.read(frame); ++index) {
    if (index % every != 0) continue;
    std::ostringstream name;
    name << "frame_" << std::setw(6) << std::setfill('0') << index;
    check_image_size(frame, camera, file.string() + ": " + name.str());
    leg.images.push_back(to_gray8(frame).clone());
    leg.names.push_back(name.str());
  }
  if (leg.images.size() < 2) {
    throw_input_error(file.string(), 0, "",
                      "needs at least two frames (kept " + std::to_string(leg.images.size()) +
                          " with every " + std::to_string(every) + ")");
  }
  return leg;
}

void add_leg_outputs(const std::filesystem::path& dir, const Leg& leg, const LegResult& result,
                     OutputBatch* outputs) {
  outputs->add_text(dir / "motion.json", motion_json(leg, result));
  if (result.motion.status == MotionStatus::kOk) {
    outputs->add_text(dir / "edges.ply", edges_ply(result.edges));
    outputs->add_text(dir / "planes.ply", planes_ply(result));
  } else {
    outputs->remove_stale(dir / "edges.ply");
    outputs->remove_stale(dir / "planes.ply");
  }
  outputs->add_text(dir / "decision.json", decision_json(result));
}

nlohmann::json leg_summary_json(int index, const Leg& leg, const LegResult& result) {
  using nlohmann::json;
  const auto stamp = [&](bool last) {
    return leg.stamps_s.empty() ? json(nullptr)
                                : json(last ? leg.stamps_s.back() : leg.stamps_s[0]);
  };
  json entry;
  entry["index"] = index;
  entry["images"] = leg.images.size();
  entry["first_stamp_s"] = stamp(false);
  entry["last_stamp_s"] = stamp(true);
  entry["odometry_m"] = leg.odometry_m.empty() ? json(nullptr) : json(leg.odometry_m.back());
  entry["motion_status"] = to_string(result.motion.status);
  entry["decision_status"] = to_string(result.decision.status);
  entry["heading_change_deg"] = result.decision.heading_change_rad * kDegPerRad;
  return entry;
}

namespace {

// motion.json's frames: per image its name, pose (cam0_from_camk) or null, inliers and status.
nlohmann::json frames_json(const Leg& leg, const LegMotion& m) {
  using nlohmann::json;
  json frames = json::array();
  for (size_t k = 0; k < m.frames.size(); ++k) {
    const FrameMotion& f = m.frames[k];
    json frame;
    frame["image"] = k < leg.names.size() ? leg.names[k] : std::to_string(k);
    if (f.cam0_from_camk) {
      const Eigen::Matrix3d& R = f.cam0_from_camk->rotation;
      frame["R"] = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                    R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
      const Eigen::Vector3d& t = f.cam0_from_camk->translation;
      frame["t"] = {t.x(), t.y(), t.z()};
    } else {
      frame["R"] = nullptr;
      frame["t"] = nullptr;
    }
    frame["inliers"] = f.inliers;
    frame["status"] = to_string(f.status);
    frames.push_back(frame);
  }
  return frames;
}

}  // namespace

std::string motion_json(const Leg& leg, const LegResult& result) {
  using nlohmann::json;
  const LegMotion& m = result.motion;
  const json frames = frames_json(leg, m);
  json curve = json::array();
  for (size_t i = 0; i < m.feature_counts.size(); ++i) {
    curve.push_back({{"features", m.feature_counts[i]}, {"outliers", m.outlier_counts[i]}});
  }
  json doc;
  doc["status"] = to_string(m.status);
  doc["frames"] = frames;
  doc["scale"] = m.metric ? "metric" : "unit";
  if (!leg.stamps_s.empty()) {
    doc["first_stamp_s"] = leg.stamps_s.front();
    doc["last_stamp_s"] = leg.stamps_s.back();
  }
  doc["tracks"] = m.tracking.tracks.size();
  doc["points"] = m.points.size();
  doc["anchor_frame"] = m.anchor_frame;
  doc["ransac_inliers"] = m.ransac_inliers;
  doc["solver"] = m.anchor_solver ? json(to_string(*m.anchor_solver)) : json(nullptr);
  doc["feature_count"] = {{"chosen", m.chosen_feature_count}, {"curve", curve}};
  doc["bundle_adjustment"] = {{"initial_rms_rad", m.bundle.initial_rms_rad},
                              {"final_rms_rad", m.bundle.final_rms_rad},
                              {"iterations", m.bundle.iterations},
                              {"converged", m.bundle.converged},
                              {"floor_model", to_string(m.floor_model)}};
  if (m.floor_model != FloorModel::kNone && m.free_rms_rad > 0.0) {
    doc["bundle_adjustment"]["level_rms_rad"] = m.level_rms_rad;
    doc["bundle_adjustment"]["free_rms_rad"] = m.free_rms_rad;
  }
  // The quality gate's measurements (motion/leg_motion.h, MotionQuality): why a leg was refused.
  const MotionQuality& q = m.quality;
  doc["quality"] = {{"expected_noise_rad", q.expected_noise_rad},
                    {"rms_noise_ratio", q.rms_noise_ratio},
                    {"rms_growth", q.rms_growth},
                    {"last_frame_inliers", q.last_frame_inliers},
                    {"ray_spread_deg", q.ray_spread_deg},
                    {"progress_error", q.progress_error},
                    {"lateral_error", q.lateral_error},
                    {"direction_deviation_deg", q.direction_deviation_deg}};
  // The floor check (pipeline/floor_check.h): metric legs' points looking down, and how many of
  // them lie below the floor or in its layer; `mirrored`: passed because the floor mirrors.
  const FloorCheck& fc = result.floor_check;
  doc["floor_check"] = {{"points", fc.points},     {"below_floor", fc.below},
                        {"on_floor", fc.on_floor}, {"deep", fc.deep},
                        {"checked", fc.checked},   {"passed", fc.passed},
                        {"mirrored", fc.mirrored}};
  const EdgeResult& e = result.edges;
  doc["edges"] = {{"detected", e.detected},
                  {"ambiguous", e.ambiguous},
                  {"matched", e.matched},
                  {"triangulated", e.triangulated},
                  {"swept", result.swept_points}};  // removed inside the swept body
  doc["timings_ms"] = {{"tracking", m.tracking_ms},
                       {"ransac", m.ransac_ms},
                       {"bundle_adjustment", m.bundle_adjustment_ms},
                       {"edges", e.ms},
                       {"planes", result.planes_ms},
                       {"decision", result.decision_ms},
                       {"total", result.total_ms}};
  return json_text(doc);
}

std::string edges_ply(const EdgeResult& edges) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment omninav 3-D edge points, first camera frame\n"
      << "element vertex " << edges.points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float depth_sigma\nproperty uchar num_frames\nproperty float score\n"
      << "property float parallax_deg\nproperty float u\nproperty float v\nend_header\n";
  out << std::setprecision(6);
  for (const EdgePoint& p : edges.points) {
    out << p.position.x() << " " << p.position.y() << " " << p.position.z() << " " << p.depth_sigma
        << " " << std::min(p.num_frames, 255) << " " << p.score << " " << p.parallax_deg << " "
        << p.pixel.x() << " " << p.pixel.y() << "\n";
  }
  return out.str();
}

std::string planes_ply(const LegResult& result) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment omninav planes (kept triangles), first camera frame\n"
      << "element vertex " << result.plane_points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "element face " << result.planes.kept.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  out << std::setprecision(6);
  for (const Eigen::Vector3d& p : result.plane_points)
    out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const Triangle& t : result.planes.kept) {
    out << "3 " << t.vertices[0] << " " << t.vertices[1] << " " << t.vertices[2] << "\n";
  }
  return out.str();
}

nlohmann::json heading_decision_json(const HeadingDecision& d) {
  using nlohmann::json;
  json sectors = json::array();
  for (const Sector& s : d.sectors)
    sectors.push_back({{"start_deg", s.start_rad * kDegPerRad}, {"count", s.count}});
  json areas = json::array();
  for (const EmptyArea& a : d.empty_areas) {
    areas.push_back({{"start_deg", a.start_rad * kDegPerRad},
                     {"end_deg", a.end_rad * kDegPerRad},
                     {"centre_deg", a.centre_rad * kDegPerRad}});
  }
  json doc;
  doc["heading_change_deg"] = d.heading_change_rad * kDegPerRad;
  doc["status"] = to_string(d.status);
  doc["strategy"] = to_string(d.strategy);
  doc["range_m"] = d.range_m;
  doc["points_in_range"] = d.points_in_range;
  doc["sectors"] = sectors;
  doc["empty_areas"] = areas;
  return doc;
}

std::string decision_json(const LegResult& result) {
  nlohmann::json doc = heading_decision_json(result.decision);
  doc["planes"] = {{"input_points", result.plane_points.size()},
                   {"candidates", result.planes.candidates.size()},
                   {"kept", result.planes.kept.size()}};
  doc["floor_triangles_refuted"] = result.floor_triangles;
  doc["obstacle_edge_points"] = result.obstacle_edge_points;
  doc["floor_boundary"] = {{"bins", result.floor_boundary.distance_m.size()},
                           {"unseen_bins", result.floor_boundary.unseen_bins()},
                           {"edge_points", result.floor_boundary_edge_points},
                           {"ms", result.floor_boundary.ms}};
  doc["timings_ms"] = {{"planes", result.planes_ms}, {"decision", result.decision_ms}};
  return json_text(doc);
}

}  // namespace omninav

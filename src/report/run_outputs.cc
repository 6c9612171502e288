#include "report/run_outputs.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_write.h"

namespace omninav::sim {
namespace {

constexpr double kDeg = 180.0 / M_PI;

nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.position_m.x()}, {"y", p.position_m.y()}, {"heading_deg", p.heading_rad * kDeg}};
}

}  // namespace

std::string run_json(const RunResult& run, const RunOptions& options) {
  using nlohmann::json;
  json stops = json::array();
  for (const JudgedStop& s : run.stops) {
    const StopRecord& r = s.stop;
    json areas = json::array();
    for (const EmptyArea& a : r.decision.empty_areas) {
      areas.push_back({{"start_deg", a.start_rad * kDeg}, {"end_deg", a.end_rad * kDeg}, {"centre_deg", a.centre_rad * kDeg}});
    }
    stops.push_back({{"index", r.index},
                     {"estimated_start", pose_json(s.estimated_start)},
                     {"estimated_end", pose_json(s.estimated_end)},
                     {"true_start", pose_json(s.true_start)},
                     {"true_end", pose_json(s.true_end)},
                     {"odometry_distance_m", r.odometry_distance_m},
                     {"bumped", r.bumped},
                     {"motion_status", to_string(r.motion_status)},
                     {"decision", {{"status", to_string(r.decision_status)},
                                   {"heading_change_deg", r.decision.heading_change_rad * kDeg},
                                   {"strategy", to_string(r.decision.strategy)},
                                   {"range_m", r.decision.range_m},
                                   {"points_in_range", r.decision.points_in_range},
                                   {"empty_areas", areas}}},
                     {"turn_deg", r.heading_change_rad * kDeg},
                     {"edge_points", r.edge_points},
                     {"kept_triangles", r.kept_triangles},
                     {"clearance_m", s.clearance_m},
                     {"timings_ms", {{"motion", r.motion_ms}, {"edges", r.edges_ms}, {"planes", r.planes_ms},
                                     {"decision", r.decision_ms}, {"total", r.total_ms}}}});
  }
  const NavigatorOptions& n = options.navigator;
  json doc;
  doc["world"] = run.world;
  doc["seed"] = run.seed;
  doc["options"] = {{"strategy", to_string(n.pipeline.decision.strategy)},
                    {"range_m", n.pipeline.decision.range_m},
                    {"leg_length_m", n.leg_length_m},
                    {"images_per_leg", n.images_per_leg},
                    {"turn_step_deg", n.turn_step_deg},
                    {"max_stops", options.max_stops}};
  doc["success"] = run.success;
  doc["collision"] = run.collision;
  doc["stops"] = run.stops.size();
  doc["path_length_m"] = run.path_length_m;
  doc["min_clearance_m"] = run.min_clearance_m;
  doc["map_drift"] = {{"position_m", run.final_position_drift_m}, {"heading_deg", run.final_heading_drift_deg}};
  doc["wall_time_s"] = run.wall_time_s;
  doc["per_stop"] = stops;
  return doc.dump(2) + "\n";
}

std::string map_ply(const RunResult& run) {
  std::ostringstream out;
  const auto& m = run.map_world;
  out << "ply\nformat ascii 1.0\ncomment omninav map: edge points (blue), plane points (orange), world frame\n"
      << "element vertex " << m.edge_points.size() + m.plane_points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int stop\nend_header\n";
  out << std::setprecision(6);
  for (size_t i = 0; i < m.edge_points.size(); ++i) {
    const auto& p = m.edge_points[i];
    out << p.x() << " " << p.y() << " " << p.z() << " 40 90 230 " << m.edge_stop[i] << "\n";
  }
  for (size_t i = 0; i < m.plane_points.size(); ++i) {
    const auto& p = m.plane_points[i];
    out << p.x() << " " << p.y() << " " << p.z() << " 250 150 30 " << m.plane_stop[i] << "\n";
  }
  return out.str();
}

void write_topview_png(const std::filesystem::path& file, const RunResult& run, const World& world) {
  auto [lo, hi] = floor_plan_bounds(world);
  lo -= Eigen::Vector2d(0.5, 0.5);
  hi += Eigen::Vector2d(0.5, 0.5);
  const double scale = std::min(1000.0 / (hi.x() - lo.x()), 1000.0 / (hi.y() - lo.y()));
  const int w = static_cast<int>((hi.x() - lo.x()) * scale), h = static_cast<int>((hi.y() - lo.y()) * scale);
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>((p.x() - lo.x()) * scale), static_cast<int>((hi.y() - p.y()) * scale));
  };
  for (const Segment2& s : obstacle_segments(world)) cv::line(img, px(s.a), px(s.b), cv::Scalar(200, 200, 200), 2, cv::LINE_AA);
  for (const auto& p : run.map_world.edge_points) cv::circle(img, px(p.head<2>()), 1, cv::Scalar(230, 90, 40), -1);
  for (const auto& p : run.map_world.plane_points) cv::circle(img, px(p.head<2>()), 1, cv::Scalar(30, 150, 250), -1);
  const double arrow = 0.6;
  for (const JudgedStop& s : run.stops) {
    const Pose2& e = s.estimated_end;
    const Eigen::Vector2d current = e.position_m + arrow * e.forward();
    const double chosen_heading = e.heading_rad + s.stop.heading_change_rad;
    const Eigen::Vector2d chosen = e.position_m + arrow * Eigen::Vector2d(std::cos(chosen_heading), std::sin(chosen_heading));
    cv::line(img, px(s.estimated_start.position_m), px(e.position_m), cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    cv::line(img, px(e.position_m), px(current), cv::Scalar(0, 170, 0), 2, cv::LINE_AA);
    cv::line(img, px(e.position_m), px(chosen), cv::Scalar(0, 0, 220), 2, cv::LINE_AA);
  }
  if (!run.stops.empty()) {
    const cv::Point s = px(run.stops.front().estimated_start.position_m);
    std::vector<cv::Point> tri = {s + cv::Point(0, -9), s + cv::Point(-8, 6), s + cv::Point(8, 6)};
    cv::fillConvexPoly(img, tri, cv::Scalar(0, 0, 0), cv::LINE_AA);
    const cv::Point e = px(run.stops.back().estimated_end.position_m);
    cv::rectangle(img, e - cv::Point(7, 7), e + cv::Point(7, 7), cv::Scalar(0, 0, 0), cv::FILLED);
  }
  for (const Goal& g : world.goals) cv::circle(img, px(g.position), static_cast<int>(g.radius_m * scale), cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
  write_file_atomically(file, [&](const std::filesystem::path& tmp) { return cv::imwrite(tmp.string(), img); });
}

}  // namespace omninav::sim

#include "report/run_outputs.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "common/atomic_write.h"
#include "common/json_text.h"
#include "common/units.h"
#include "pipeline/leg_io.h"

namespace omninav::report {
namespace {

// The drawing's frame: world bounds padded by 0.5 m, scaled to about 1000 px, y up.
struct Canvas {
  Eigen::Vector2d lo, hi;
  double scale = 1.0;
  int width = 0, height = 0;

  explicit Canvas(const sim::World& world) {
    std::tie(lo, hi) = sim::floor_plan_bounds(world);
    lo -= Eigen::Vector2d(0.5, 0.5);
    hi += Eigen::Vector2d(0.5, 0.5);
    scale = std::min(1000.0 / (hi.x() - lo.x()), 1000.0 / (hi.y() - lo.y()));
    width = static_cast<int>((hi.x() - lo.x()) * scale);
    height = static_cast<int>((hi.y() - lo.y()) * scale);
  }
  Eigen::Vector2d to_px(const Eigen::Vector2d& p) const {
    return {(p.x() - lo.x()) * scale, (hi.y() - p.y()) * scale};
  }
  cv::Point pt(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = to_px(p);
    return cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y()));
  }
};

// One point per cell of `cell_m`, for drawings that would otherwise hold every map point.
template <typename Points>
std::vector<Eigen::Vector2d> thinned(const Points& points, double cell_m) {
  std::set<std::pair<long, long>> seen;
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : points) {
    const Eigen::Vector2d q = p.template head<2>();
    if (seen.insert({std::lround(q.x() / cell_m), std::lround(q.y() / cell_m)}).second)
      out.push_back(q);
  }
  return out;
}

cv::Scalar stop_colour_bgr(int stop) {
  static const cv::Scalar kColours[] = {{180, 119, 31},  {14, 127, 255},  {44, 160, 44},
                                        {40, 39, 214},   {189, 103, 148}, {75, 86, 140},
                                        {194, 119, 227}, {34, 189, 188}};
  return kColours[stop % 8];
}

nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.position_m.x()},
          {"y", p.position_m.y()},
          {"heading_deg", p.heading_rad * kDegPerRad}};
}

}  // namespace

void add_png(OutputBatch& batch, const std::filesystem::path& file, const cv::Mat& image) {
  batch.add(file,
            [&](const std::filesystem::path& tmp) { return cv::imwrite(tmp.string(), image); });
}

std::string run_json(const RunResult& run, const RunOptions& options) {
  using nlohmann::json;
  json stops = json::array();
  for (const JudgedStop& s : run.stops) {
    const StopRecord& r = s.stop;
    json decision = heading_decision_json(r.decision);
    decision["status"] = to_string(r.decision_status);  // the stop's: set when no decision ran
    stops.push_back({{"index", r.index},
                     {"estimated_start", pose_json(s.estimated_start)},
                     {"estimated_end", pose_json(s.estimated_end)},
                     {"true_start", pose_json(s.true_start)},
                     {"true_end", pose_json(s.true_end)},
                     {"odometry_distance_m", r.odometry_distance_m},
                     {"bumped", r.bumped},
                     {"motion_status", to_string(r.motion_status)},
                     {"decision", decision},
                     {"turn_deg", r.executed_turn_rad * kDegPerRad},
                     {"path_check",
                      {{"images", r.path_checks},
                       {"clear", r.path_clear},
                       {"turn_before_leg_deg", r.pre_turn_rad * kDegPerRad}}},
                     {"edge_points", r.edge_points},
                     {"kept_triangles", r.kept_triangles},
                     {"clearance_m", s.clearance_m},
                     {"timings_ms",
                      {{"motion", r.motion_ms},
                       {"edges", r.edges_ms},
                       {"planes", r.planes_ms},
                       {"decision", r.decision_ms},
                       {"total", r.total_ms}}}});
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
  doc["map_drift"] = {{"position_m", run.final_position_drift_m},
                      {"heading_deg", run.final_heading_drift_deg}};
  doc["wall_time_s"] = run.wall_time_s;
  doc["per_stop"] = stops;
  return json_text(doc);
}

std::string map_ply(const RunResult& run) {
  std::ostringstream out;
  const auto& m = run.map_world;
  out << "ply\nformat ascii 1.0\ncomment omninav map: edge points (blue), plane points (orange), "
         "world frame\n"
      << "element vertex " << m.edge_points.size() + m.plane_points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int "
         "stop\nend_header\n";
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

void add_topview_png(OutputBatch& batch, const std::filesystem::path& file, const RunResult& run,
                     const sim::World& world) {
  const Canvas c(world);
  cv::Mat img(c.height, c.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](const Eigen::Vector2d& p) { return c.pt(p); };
  for (const sim::Segment2& s : sim::obstacle_segments(world))
    cv::line(img, px(s.a), px(s.b), cv::Scalar(200, 200, 200), 2, cv::LINE_AA);
  for (const auto& p : run.map_world.edge_points)
    cv::circle(img, px(p.head<2>()), 1, cv::Scalar(230, 90, 40), -1);
  for (const auto& p : run.map_world.plane_points)
    cv::circle(img, px(p.head<2>()), 1, cv::Scalar(30, 150, 250), -1);
  const double arrow = 0.6;
  for (const JudgedStop& s : run.stops) {
    const Pose2& e = s.estimated_end;
    const Eigen::Vector2d current = e.position_m + arrow * e.forward();
    const double chosen_heading = e.heading_rad + s.stop.executed_turn_rad;
    const Eigen::Vector2d chosen =
        e.position_m + arrow * Eigen::Vector2d(std::cos(chosen_heading), std::sin(chosen_heading));
    cv::line(img, px(s.estimated_start.position_m), px(e.position_m), cv::Scalar(120, 120, 120), 1,
             cv::LINE_AA);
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
  for (const sim::Goal& g : world.goals)
    cv::circle(img, px(g.position), static_cast<int>(g.radius_m * c.scale), cv::Scalar(0, 200, 0),
               1, cv::LINE_AA);
  add_png(batch, file, img);
}

}  // namespace omninav::report

namespace omninav::report {
namespace {

// Text for an XML element: & < > escaped (a world's name is free text).
std::string xml_text(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

}  // namespace

std::string topview_svg(const RunResult& run, const sim::World& world) {
  const Canvas c(world);
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << c.width << "\" height=\"" << c.height
    << "\" viewBox=\"0 0 " << c.width << " " << c.height << "\">\n"
    << "<title>omninav run: " << xml_text(world.name) << ", seed " << run.seed << "</title>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<g stroke=\"#c8c8c8\" "
       "stroke-width=\"2\">\n";
  const auto line = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const char* colour,
                        double width) {
    const Eigen::Vector2d p = c.to_px(a), q = c.to_px(b);
    o << "<line x1=\"" << p.x() << "\" y1=\"" << p.y() << "\" x2=\"" << q.x() << "\" y2=\"" << q.y()
      << "\"";
    if (colour) o << " stroke=\"" << colour << "\" stroke-width=\"" << width << "\"";
    o << "/>\n";
  };
  for (const sim::Segment2& s : sim::obstacle_segments(world)) line(s.a, s.b, nullptr, 0);
  o << "</g>\n";
  const auto dots = [&](const std::vector<Eigen::Vector2d>& points, const char* colour,
                        const char* name) {
    o << "<g fill=\"" << colour << "\"><desc>" << name << "</desc>\n";
    for (const Eigen::Vector2d& p : points) {
      const Eigen::Vector2d q = c.to_px(p);
      o << "<circle cx=\"" << q.x() << "\" cy=\"" << q.y() << "\" r=\"1.2\"/>\n";
    }
    o << "</g>\n";
  };
  dots(thinned(run.map_world.plane_points, 0.02), "#fa9620", "plane points");
  dots(thinned(run.map_world.edge_points, 0.02), "#285ae6", "3-D edge points");
  const double arrow = 0.6;
  for (const JudgedStop& s : run.stops) {
    const Pose2& e = s.estimated_end;
    const double chosen = e.heading_rad + s.stop.executed_turn_rad;
    line(s.estimated_start.position_m, e.position_m, "#787878", 1);
    line(e.position_m, e.position_m + arrow * e.forward(), "#00aa00", 2.5);
    line(e.position_m, e.position_m + arrow * Eigen::Vector2d(std::cos(chosen), std::sin(chosen)),
         "#dc0000", 2.5);
  }
  if (!run.stops.empty()) {
    const Eigen::Vector2d s = c.to_px(run.stops.front().estimated_start.position_m);
    const Eigen::Vector2d e = c.to_px(run.stops.back().estimated_end.position_m);
    o << "<polygon points=\"" << s.x() << "," << s.y() - 9 << " " << s.x() - 8 << "," << s.y() + 6
      << " " << s.x() + 8 << "," << s.y() + 6
      << "\" fill=\"black\"><title>start</title></polygon>\n";
    o << "<rect x=\"" << e.x() - 7 << "\" y=\"" << e.y() - 7
      << "\" width=\"14\" height=\"14\" fill=\"black\"><title>end</title></rect>\n";
  }
  for (const sim::Goal& g : world.goals) {
    const Eigen::Vector2d q = c.to_px(g.position);
    o << "<circle cx=\"" << q.x() << "\" cy=\"" << q.y() << "\" r=\"" << g.radius_m * c.scale
      << "\" fill=\"none\" stroke=\"#00c800\"><title>goal</title></circle>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string floor_boundary_csv(const RunResult& run) {
  std::ostringstream o;
  o << "stop,x_m,y_m\n" << std::fixed << std::setprecision(4);
  const auto& m = run.map_world;
  for (size_t i = 0; i < m.floor_boundary.size(); ++i) {
    o << m.floor_boundary_stop[i] << "," << m.floor_boundary[i].x() << ","
      << m.floor_boundary[i].y() << "\n";
  }
  return o.str();
}

void add_floor_boundary_png(OutputBatch& batch, const std::filesystem::path& file,
                            const RunResult& run, const sim::World& world) {
  const Canvas c(world);
  cv::Mat img(c.height, c.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (const sim::Segment2& s : sim::obstacle_segments(world))
    cv::line(img, c.pt(s.a), c.pt(s.b), cv::Scalar(210, 210, 210), 2, cv::LINE_AA);
  const auto& m = run.map_world;
  for (size_t i = 0; i < m.floor_boundary.size(); ++i) {
    cv::circle(img, c.pt(m.floor_boundary[i]), 2, stop_colour_bgr(m.floor_boundary_stop[i]), -1,
               cv::LINE_AA);
  }
  for (const JudgedStop& s : run.stops) {
    cv::circle(img, c.pt(s.estimated_end.position_m), 5, stop_colour_bgr(s.stop.index), 2,
               cv::LINE_AA);
  }
  add_png(batch, file, img);
}

}  // namespace omninav::report

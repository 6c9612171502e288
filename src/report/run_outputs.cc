#include "report/run_outputs.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/atomic_write.h"
#include "common/error.h"
#include "common/json_text.h"
#include "common/units.h"
#include "navigator/stop_record_json.h"
#include "pipeline/leg_io.h"
#include "report/top_view.h"

namespace omninav::report {
namespace {

// The faults injected (ground truth of the simulation) and what the navigator did about each.
nlohmann::json faults_json(const RunResult& run, const sim::FaultSpec& spec) {
  nlohmann::json injected = nlohmann::json::array();
  for (const JudgedFault& f : run.faults) {
    injected.push_back({{"fault", to_string(f.fault.kind)},
                        {"image", f.fault.capture},
                        {"stop", f.stop},
                        {"value", f.fault.value},
                        {"noticed", f.noticed},
                        {"leg_trusted", f.trusted},
                        {"leg_wrong", f.wrong},
                        {"response", f.response}});
  }
  return {{"spec", spec.text()}, {"injected", injected}};
}

}  // namespace

void add_png(OutputBatch& batch, const std::filesystem::path& file, const cv::Mat& image,
             int compression) {
  // Encoded in memory and written as bytes whose every write is checked: cv::imwrite missed a
  // short write on a full disk and left an empty file reported as written.
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, compression}))
    throw_input_error(file.string(), 0, "", "cannot encode the image as PNG");
  batch.add_text(file, std::string(png.begin(), png.end()));
}

void add_occupancy_map(OutputBatch& batch, const std::filesystem::path& dir, const RunResult& run) {
  batch.add_text(dir / "occupancy.pgm", map_server_pgm(run.map_world.occupancy));
  batch.add_text(dir / "occupancy.yaml", map_server_yaml(run.map_world.occupancy, "occupancy.pgm"));
}

void add_occupancy_png(OutputBatch& batch, const std::filesystem::path& file,
                       const RunResult& run) {
  const OccupancyGrid& grid = run.map_world.occupancy;
  const Eigen::Vector2i size = grid.empty() ? Eigen::Vector2i(1, 1) : grid.size();
  // About 1600 px along the longer side, at least 2 px a cell.
  const int scale = std::clamp(1600 / std::max(size.x(), size.y()), 2, 8);
  cv::Mat grey(size.y(), size.x(), CV_8UC3);
  for (int row = 0; row < size.y(); ++row) {
    for (int col = 0; col < size.x(); ++col) {
      const CellState s = grid.state(grid.min_cell() + Eigen::Vector2i(col, size.y() - 1 - row));
      const uchar v = s == CellState::kFree ? 255 : s == CellState::kOccupied ? 0 : 160;
      grey.at<cv::Vec3b>(row, col) = {v, v, v};
    }
  }
  cv::Mat image;
  cv::resize(grey, image, {}, scale, scale, cv::INTER_NEAREST);
  const double px_per_m = scale / grid.cell_m();
  const Eigen::Vector2d origin = grid.min_cell().cast<double>() * grid.cell_m();
  const auto pixel = [&](const Eigen::Vector2d& p_map) {
    return cv::Point(
        static_cast<int>(std::lround((p_map.x() - origin.x()) * px_per_m)),
        static_cast<int>(std::lround(image.rows - (p_map.y() - origin.y()) * px_per_m)));
  };
  const Pose2 map_from_world = run.world_from_map.inverse();
  for (const JudgedStop& s : run.stops) {
    const cv::Point a = pixel(map_from_world * s.estimated_start.position_m);
    const cv::Point b = pixel(map_from_world * s.estimated_end.position_m);
    cv::line(image, a, b, {200, 80, 0}, 2, cv::LINE_AA);
    cv::circle(image, b, 3, {200, 80, 0}, cv::FILLED, cv::LINE_AA);
  }
  if (run.goal) {
    const double r = run.goal->radius_m * px_per_m;
    cv::circle(image, pixel(map_from_world * run.goal->position), static_cast<int>(std::lround(r)),
               {0, 160, 0}, 2, cv::LINE_AA);
  }
  add_png(batch, file, image);
}

std::string run_json(const RunResult& run, const RunOptions& options) {
  using nlohmann::json;
  json stops = json::array();
  for (const JudgedStop& s : run.stops) {
    // The navigator's record, its estimates placed in the world by the true start, and the judge.
    json stop = stop_record_json(s.stop);
    stop["estimated_start"] = pose_json(s.estimated_start);
    stop["estimated_end"] = pose_json(s.estimated_end);
    stop["true_start"] = pose_json(s.true_start);
    stop["true_end"] = pose_json(s.true_end);
    stop["true_last_image"] = pose_json(s.true_last_image);
    stop["clearance_m"] = s.clearance_m;
    stop["judged_leg"] = {{"trusted", s.trusted},
                          {"wrong", s.trusted && s.wrong()},
                          {"position_error_m", s.leg_position_error_m},
                          {"heading_error_deg", s.leg_heading_error_deg}};
    stops.push_back(std::move(stop));
  }
  const NavigatorOptions& n = options.navigator;
  json doc;
  doc["world"] = run.world;
  doc["seed"] = run.seed;
  // Every option as the navigator ran with it (common/options.h: the names `--set` takes), with
  // the method and the stops.
  NavigatorOptions echoed = n;
  json echo = options_json(option_table(&echoed));
  echo["method"] = to_string(options.method);
  echo["max_stops"] = options.max_stops ? json(*options.max_stops) : json(nullptr);
  doc["options"] = std::move(echo);
  // The goal success means (world frame), or null: any of the world's goals (exploring).
  doc["goal"] = run.goal ? json{{"x", run.goal->position.x()},
                                {"y", run.goal->position.y()},
                                {"radius_m", run.goal->radius_m}}
                         : json(nullptr);
  // The true start pose, which anchors the navigator's map frame (occupancy.yaml's frame): a
  // judge lays the grid over the world with it. Perception never sees it.
  doc["map_frame_in_world"] = {{"x", run.world_from_map.position_m.x()},
                               {"y", run.world_from_map.position_m.y()},
                               {"heading_deg", run.world_from_map.heading_rad * kDegPerRad}};
  const OccupancyGrid& grid = run.map_world.occupancy;
  doc["occupancy"] = {{"cell_m", grid.cell_m()},
                      {"free_m2", grid.area_m2(CellState::kFree)},
                      {"occupied_m2", grid.area_m2(CellState::kOccupied)},
                      {"width", grid.size().x()},
                      {"height", grid.size().y()}};
  // A patrol's waypoints after the goal (world frame), and the goals reached in order.
  json patrol = json::array();
  for (const sim::Goal& g : run.patrol)
    patrol.push_back({{"x", g.position.x()}, {"y", g.position.y()}, {"radius_m", g.radius_m}});
  doc["patrol"] = std::move(patrol);
  doc["goals_reached"] = run.goals_reached;
  // Exploring to completion (run --explore), or null: the navigator's last word (explored: no
  // frontier left) and the judge's look at its grid against the world (truth).
  doc["exploration"] =
      run.exploration ? json{{"explored", run.exploration->explored},
                             {"frontiers_left", run.exploration->frontiers_left},
                             {"frontiers_given_up", run.exploration->given_up},
                             {"free_m2", run.exploration->free_m2},
                             {"reachable_floor_m2", run.exploration->judged.reachable_floor_m2},
                             {"reachable_floor_free_share", run.exploration->judged.free_share},
                             {"occupied_near_obstacle_share",
                              run.exploration->judged.occupied_near_obstacle_share}}
                      : json(nullptr);
  // Loop closing: the candidates found (each stop's `loop_candidate`), those judged true (the two
  // stops truly within 1 m), those the verification accepted, and of those the ones whose pose
  // the judge finds wrong, with the largest error of the accepted.
  doc["loop_closures"] = {{"candidates", run.loop_candidates},
                          {"candidates_true", run.loop_candidates_true},
                          {"accepted", run.loop_closures_accepted},
                          {"accepted_wrong", run.loop_closures_wrong},
                          {"accepted_max_error_m", run.loop_closure_max_error_m},
                          {"accepted_max_error_deg", run.loop_closure_max_error_deg},
                          {"corrections", run.loop_corrections},
                          {"drift_without_closures",
                           {{"position_m", run.chained_position_drift_m},
                            {"heading_deg", run.chained_heading_drift_deg}}}};
  doc["success"] = run.success;
  doc["collision"] = run.collision;
  // What the robot touched while driving: "obstacle" (walls, boxes, cylinders, tables), "person",
  // or null without a collision.
  doc["collision_with"] = !run.collision              ? json(nullptr)
                          : run.collision_with_person ? json("person")
                                                      : json("obstacle");
  doc["stops"] = run.stops.size();
  doc["path_length_m"] = run.path_length_m;
  doc["min_clearance_m"] = run.min_clearance_m;
  doc["map_drift"] = {{"position_m", run.final_position_drift_m},
                      {"heading_deg", run.final_heading_drift_deg}};
  doc["wall_time_s"] = run.wall_time_s;
  doc["wrong_trusted_legs"] = run.wrong_trusted_legs;
  int early_stops = 0;
  for (const JudgedStop& s : run.stops) early_stops += s.stop.early_stop;
  doc["early_stops"] = early_stops;
  doc["faults"] = faults_json(run, options.faults);
  doc["per_stop"] = stops;
  return json_text(doc);
}

std::string map_ply(const RunResult& run) {
  std::ostringstream out;
  const auto& m = run.map_world;
  out << "ply\nformat ascii 1.0\ncomment omninav map: edge points (blue), plane points (orange), "
         "world frame\n"
      << "comment one point per voxel (edge points " << m.edges.voxel_m() << " m, plane points "
      << m.planes.voxel_m()
      << " m): the mean of the points fused into it; stop: the last stop that saw it, "
         "count: how many\n"
      << "element vertex " << m.edges.size() + m.planes.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int "
         "stop\nproperty int count\nend_header\n";
  out << std::setprecision(6);
  const auto rgb = [](const Rgb& c) {
    std::ostringstream text;
    text << " " << int(c.r) << " " << int(c.g) << " " << int(c.b) << " ";
    return text.str();
  };
  const std::string edge_rgb = rgb(kEdgePointRgb), plane_rgb = rgb(kPlanePointRgb);
  const auto write = [&](const FusedCloud& cloud, const std::string& colour) {
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d& p = cloud.points()[i];
      out << p.x() << " " << p.y() << " " << p.z() << colour << cloud.stops()[i] << " "
          << cloud.counts()[i] << "\n";
    }
  };
  write(m.edges, edge_rgb);
  write(m.planes, plane_rgb);
  return out.str();
}

void add_topview_png(OutputBatch& batch, const std::filesystem::path& file, const RunResult& run,
                     const sim::World& world) {
  add_png(batch, file, draw_topview_png(topview_scene(run, world)));
}

std::string topview_svg(const RunResult& run, const sim::World& world) {
  return draw_topview_svg(topview_scene(run, world));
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
  add_png(batch, file, draw_topview_png(floor_boundary_scene(run, world)));
}

BarChart floor_boundary_edge_points_chart(const RunResult& run) {
  BarChart chart;
  chart.title = "Edge points on the floor boundary at each stop ([Textureless-Nav] Fig. 16)";
  chart.subtitle = run.world + ", seed " + std::to_string(run.seed) + ", " +
                   std::to_string(run.stops.size()) + " stops";
  chart.x_label = "stop";
  chart.y_label = "edge points on the floor boundary";
  for (const JudgedStop& s : run.stops) {
    chart.categories.push_back(std::to_string(s.stop.index + 1));
    chart.values.push_back(s.stop.floor_boundary_edge_points);
  }
  return chart;
}

void add_floor_boundary_edge_points_png(OutputBatch& batch, const std::filesystem::path& file,
                                        const RunResult& run) {
  add_png(batch, file, draw_bar_chart_png(floor_boundary_edge_points_chart(run)));
}

}  // namespace omninav::report

#include "report/top_view.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

namespace omninav::report {
namespace {

constexpr double kArrowM = 0.6;        // the length of a stop's heading arrows
constexpr double kSvgDotCellM = 0.02;  // topview.svg keeps one dot per cell of this size

// One point per cell of `cell_m`, for drawings that would otherwise hold every map point.
std::vector<Eigen::Vector2d> thinned(const std::vector<Eigen::Vector2d>& points, double cell_m) {
  std::set<std::pair<long, long>> seen;
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& q : points) {
    if (seen.insert({std::lround(q.x() / cell_m), std::lround(q.y() / cell_m)}).second)
      out.push_back(q);
  }
  return out;
}

template <typename Points>
std::vector<Eigen::Vector2d> floor_projection(const Points& points) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(p.template head<2>());
  return out;
}

// OpenCV draws whole pixels: a 2.5 px stroke is 2 px, and nothing is thinner than 1 px.
int whole_px(double size_px) {
  return std::max(1, static_cast<int>(size_px));
}

TopViewLayer layer(std::string name, TopViewLayer::Shape shape, Rgb colour, double size_px) {
  TopViewLayer l;
  l.name = std::move(name);
  l.shape = shape;
  l.colour = colour;
  l.size_px = size_px;
  return l;
}

// The true walls and box sides, faintly, under everything else.
TopViewLayer walls_layer(const sim::World& world, uint8_t grey) {
  TopViewLayer walls = layer("true walls", TopViewLayer::Shape::kSegments, {grey, grey, grey}, 2.0);
  for (const sim::Segment2& s : sim::obstacle_segments(world)) {
    walls.points.push_back(s.a);
    walls.points.push_back(s.b);
  }
  return walls;
}

}  // namespace

TopViewFrame::TopViewFrame(const sim::World& world) {
  std::tie(lo, hi) = sim::floor_plan_bounds(world);
  lo -= Eigen::Vector2d(0.5, 0.5);
  hi += Eigen::Vector2d(0.5, 0.5);
  px_per_m = std::min(1000.0 / (hi.x() - lo.x()), 1000.0 / (hi.y() - lo.y()));
  width_px = static_cast<int>((hi.x() - lo.x()) * px_per_m);
  height_px = static_cast<int>((hi.y() - lo.y()) * px_per_m);
}

Eigen::Vector2d TopViewFrame::to_px(const Eigen::Vector2d& p_world) const {
  return {(p_world.x() - lo.x()) * px_per_m, (hi.y() - p_world.y()) * px_per_m};
}

cv::Point TopViewFrame::pixel(const Eigen::Vector2d& p_world) const {
  const Eigen::Vector2d q = to_px(p_world);
  return cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y()));
}

Rgb stop_colour(int stop) {
  static constexpr Rgb kColours[] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},
                                     {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                     {227, 119, 194}, {188, 189, 34}};
  return kColours[stop % 8];
}

TopViewScene floor_boundary_scene(const RunResult& run, const sim::World& world) {
  using Shape = TopViewLayer::Shape;
  TopViewScene scene(world);
  scene.title = "omninav floor boundary: " + world.name + ", seed " + std::to_string(run.seed);
  scene.layers.push_back(walls_layer(world, 210));
  const EnvironmentMap& m = run.map_world;
  std::vector<TopViewLayer> ends;
  for (const JudgedStop& s : run.stops) {
    const int k = s.stop.index;
    TopViewLayer seen =
        layer("floor boundary, stop " + std::to_string(k), Shape::kDots, stop_colour(k), 2.0);
    for (size_t i = 0; i < m.floor_boundary.size(); ++i) {
      if (m.floor_boundary_stop[i] == k) seen.points.push_back(m.floor_boundary[i]);
    }
    scene.layers.push_back(std::move(seen));
    TopViewLayer end =
        layer("estimated end, stop " + std::to_string(k), Shape::kRings, stop_colour(k), 2.0);
    end.points.push_back(s.estimated_end.position_m);
    end.radii_m.push_back(5.5 / scene.frame.px_per_m);  // 5 px
    ends.push_back(std::move(end));
  }
  for (TopViewLayer& end : ends) scene.layers.push_back(std::move(end));
  return scene;
}

TopViewScene topview_scene(const RunResult& run, const sim::World& world) {
  using Shape = TopViewLayer::Shape;
  TopViewScene scene(world);
  scene.title = "omninav run: " + world.name + ", seed " + std::to_string(run.seed);
  TopViewLayer walls = walls_layer(world, 200);
  TopViewLayer edges = layer("3-D edge points", Shape::kDots, kEdgePointRgb, 1.2);
  edges.points = floor_projection(run.map_world.edges.points());
  TopViewLayer planes = layer("plane points", Shape::kDots, kPlanePointRgb, 1.2);
  planes.points = floor_projection(run.map_world.planes.points());
  TopViewLayer legs = layer("legs (estimated)", Shape::kSegments, {120, 120, 120}, 1.0);
  TopViewLayer current = layer("current headings", Shape::kSegments, {0, 170, 0}, 2.5);
  TopViewLayer chosen = layer("chosen headings", Shape::kSegments, {220, 0, 0}, 2.5);
  for (const JudgedStop& s : run.stops) {
    const Pose2& e = s.estimated_end;
    const double chosen_rad = e.heading_rad + s.stop.executed_turn_rad;
    legs.points.insert(legs.points.end(), {s.estimated_start.position_m, e.position_m});
    current.points.insert(current.points.end(),
                          {e.position_m, e.position_m + kArrowM * e.forward()});
    chosen.points.insert(
        chosen.points.end(),
        {e.position_m,
         e.position_m + kArrowM * Eigen::Vector2d(std::cos(chosen_rad), std::sin(chosen_rad))});
  }
  TopViewLayer start = layer("start", Shape::kMarkers, {0, 0, 0}, 1.0);
  start.marker_px = {{0, -9}, {-8, 6}, {8, 6}};
  TopViewLayer end = layer("end", Shape::kMarkers, {0, 0, 0}, 1.0);
  end.marker_px = {{-7, -7}, {7, -7}, {7, 7}, {-7, 7}};
  if (!run.stops.empty()) {
    start.points.push_back(run.stops.front().estimated_start.position_m);
    end.points.push_back(run.stops.back().estimated_end.position_m);
  }
  TopViewLayer goals = layer("goals", Shape::kRings, {0, 200, 0}, 1.0);
  for (const sim::Goal& g : world.goals) {
    goals.points.push_back(g.position);
    goals.radii_m.push_back(g.radius_m);
  }
  scene.layers = {walls, edges, planes, legs, current, chosen, start, end, goals};
  return scene;
}

cv::Mat draw_topview_png(const TopViewScene& scene) {
  const TopViewFrame& f = scene.frame;
  cv::Mat img(f.height_px, f.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  for (const TopViewLayer& layer : scene.layers) {
    const cv::Scalar colour = bgr(layer.colour);
    const int size = whole_px(layer.size_px);
    const std::vector<Eigen::Vector2d>& p = layer.points;
    switch (layer.shape) {
      case TopViewLayer::Shape::kSegments:
        for (size_t i = 0; i + 1 < p.size(); i += 2)
          cv::line(img, f.pixel(p[i]), f.pixel(p[i + 1]), colour, size, cv::LINE_AA);
        break;
      case TopViewLayer::Shape::kDots:  // many: plain 8-connected disks
        for (const Eigen::Vector2d& q : p) cv::circle(img, f.pixel(q), size, colour, cv::FILLED);
        break;
      case TopViewLayer::Shape::kRings:
        for (size_t i = 0; i < p.size() && i < layer.radii_m.size(); ++i) {
          cv::circle(img, f.pixel(p[i]), static_cast<int>(layer.radii_m[i] * f.px_per_m), colour,
                     size, cv::LINE_AA);
        }
        break;
      case TopViewLayer::Shape::kMarkers:
        for (const Eigen::Vector2d& q : p) {
          const cv::Point at = f.pixel(q);
          std::vector<cv::Point> polygon;
          for (const Eigen::Vector2d& o : layer.marker_px)
            polygon.push_back(at + cv::Point(static_cast<int>(o.x()), static_cast<int>(o.y())));
          cv::fillConvexPoly(img, polygon, colour, cv::LINE_AA);
        }
        break;
    }
  }
  return img;
}

std::string draw_topview_svg(const TopViewScene& scene) {
  const TopViewFrame& f = scene.frame;
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.width_px << "\" height=\""
    << f.height_px << "\" viewBox=\"0 0 " << f.width_px << " " << f.height_px << "\">\n"
    << "<title>" << xml_text(scene.title) << "</title>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const TopViewLayer& layer : scene.layers) {
    if (layer.points.empty()) continue;
    const std::string colour = hex(layer.colour);
    const std::vector<Eigen::Vector2d>& p = layer.points;
    switch (layer.shape) {
      case TopViewLayer::Shape::kSegments:
      case TopViewLayer::Shape::kRings:
        o << "<g fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << layer.size_px
          << "\">";
        break;
      case TopViewLayer::Shape::kDots:
      case TopViewLayer::Shape::kMarkers:
        o << "<g fill=\"" << colour << "\">";
        break;
    }
    o << "<title>" << xml_text(layer.name) << "</title>\n";
    switch (layer.shape) {
      case TopViewLayer::Shape::kSegments:
        for (size_t i = 0; i + 1 < p.size(); i += 2) {
          const Eigen::Vector2d a = f.to_px(p[i]), b = f.to_px(p[i + 1]);
          o << "<line x1=\"" << a.x() << "\" y1=\"" << a.y() << "\" x2=\"" << b.x() << "\" y2=\""
            << b.y() << "\"/>\n";
        }
        break;
      case TopViewLayer::Shape::kDots:
        for (const Eigen::Vector2d& q : thinned(p, kSvgDotCellM)) {
          const Eigen::Vector2d c = f.to_px(q);
          o << "<circle cx=\"" << c.x() << "\" cy=\"" << c.y() << "\" r=\"" << layer.size_px
            << "\"/>\n";
        }
        break;
      case TopViewLayer::Shape::kRings:
        for (size_t i = 0; i < p.size() && i < layer.radii_m.size(); ++i) {
          const Eigen::Vector2d c = f.to_px(p[i]);
          o << "<circle cx=\"" << c.x() << "\" cy=\"" << c.y() << "\" r=\""
            << layer.radii_m[i] * f.px_per_m << "\"/>\n";
        }
        break;
      case TopViewLayer::Shape::kMarkers:
        for (const Eigen::Vector2d& q : p) {
          const Eigen::Vector2d c = f.to_px(q);
          o << "<polygon points=\"";
          for (size_t i = 0; i < layer.marker_px.size(); ++i) {
            const Eigen::Vector2d v = c + layer.marker_px[i];
            o << (i ? " " : "") << v.x() << "," << v.y();
          }
          o << "\"/>\n";
        }
        break;
    }
    o << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace omninav::report

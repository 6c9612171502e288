#include "report/run_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/units.h"
#include "report/drawing.h"
#include "report/run_outputs.h"

namespace omninav::report {
namespace {

constexpr int kSnapshotWidthPx = 480;
constexpr int kJpegQuality = 85;
constexpr Rgb kTrackRgb{250, 210, 40};
constexpr Rgb kEdgeRgb{40, 220, 230};
constexpr Rgb kBoundaryRgb{230, 40, 40};
constexpr Rgb kEmptyRgb{60, 170, 90};
constexpr Rgb kChosenRgb{220, 30, 30};

std::string number(double v, int decimals) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << v;
  return o.str();
}

// The page's look and its one script: the slider shows one stop (or all of them).
constexpr const char* kStyle = R"css(
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; background: #fafafa; }
h1 { font-size: 1.5em; margin: 0 0 .5em; } h2 { font-size: 1.2em; margin: 1.2em 0 .4em; }
table { border-collapse: collapse; } td, th { padding: 2px 10px 2px 0; text-align: left; }
th { font-weight: 600; color: #555; }
.ok { color: #1a7f37; } .bad { color: #c62828; }
.figure svg { max-width: 100%; height: auto; background: white; border: 1px solid #ddd; }
.top { display: flex; flex-wrap: wrap; gap: 2em; align-items: flex-start; }
.top p { max-width: 28em; color: #555; }
#topview { flex: 1 1 0; min-width: 20em; }
#topview svg { width: 100%; height: auto; max-height: 85vh; }
.charts { display: flex; flex-wrap: wrap; gap: 1em; }
.controls { position: sticky; top: 0; background: #fafafa; padding: .5em 0; z-index: 1; }
.controls input[type=range] { width: 40em; max-width: 60vw; vertical-align: middle; }
.stop { border-top: 1px solid #ddd; padding: .5em 0; }
.stop .row { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; }
.stop img { border: 1px solid #ccc; }
table.eval td, table.eval th { border-bottom: 1px solid #e4e4e4; padding: 3px 12px 3px 0; }
.legend span { margin-right: 1em; } .swatch { display: inline-block; width: .8em; height: .8em; }
)css";

constexpr const char* kScript = R"js(
(function () {
  const stops = Array.from(document.querySelectorAll("article.stop"));
  const slider = document.getElementById("stop-slider");
  const all = document.getElementById("stop-all");
  const label = document.getElementById("stop-label");
  if (!slider || stops.length === 0) return;
  function show() {
    const i = Number(slider.value);
    stops.forEach(function (s, k) { s.hidden = !all.checked && k !== i; });
    label.textContent = all.checked ? "all " + stops.length + " stops"
                                    : "stop " + i + " of " + (stops.length - 1);
  }
  function step(d) {
    slider.value = String(Math.min(stops.length - 1, Math.max(0, Number(slider.value) + d)));
    show();
  }
  slider.addEventListener("input", show);
  all.addEventListener("change", show);
  document.getElementById("stop-prev").addEventListener("click", function () { step(-1); });
  document.getElementById("stop-next").addEventListener("click", function () { step(1); });
  document.addEventListener("keydown", function (e) {
    if (e.key === "ArrowLeft") step(-1);
    if (e.key === "ArrowRight") step(1);
  });
  show();
})();
)js";

std::string yes_no(bool good, const std::string& yes, const std::string& no) {
  return std::string("<span class=\"") + (good ? "ok" : "bad") + "\">" + (good ? yes : no) +
         "</span>";
}

std::string row(const std::string& name, const std::string& value) {
  return "<tr><th>" + xml_text(name) + "</th><td>" + value + "</td></tr>\n";
}

std::string summary_table(const RunResult& run, const RunOptions& options) {
  std::string t = "<table class=\"summary\">\n";
  if (run.exploration) {
    const RunResult::Exploration& e = *run.exploration;
    t += row("result", yes_no(run.success, "explored", "not explored"));
    t += row("exploration",
             std::string(e.explored ? "no frontier left" : "frontiers left") + ", " +
                 std::to_string(e.given_up) + " given up; " + number(100 * e.judged.free_share, 1) +
                 " % of the reachable floor (" + number(e.judged.reachable_floor_m2, 0) +
                 " m&sup2;) seen free, " + number(100 * e.judged.occupied_near_obstacle_share, 1) +
                 " % of the occupied cells within 10 cm of a wall (judged)");
  } else {
    t += row("result", yes_no(run.success, "reached the goal", "did not reach the goal"));
  }
  t += row("collision", run.collision ? yes_no(false, "", "yes") : yes_no(true, "none", ""));
  t += row("method", xml_text(to_string(options.method)));
  if (run.goal) {
    t += row("goal",
             number(run.goal->position.x(), 2) + ", " + number(run.goal->position.y(), 2) + " m");
  }
  t += row("stops", std::to_string(run.stops.size()));
  t += row("path", number(run.path_length_m, 2) + " m");
  t += row("least clearance", number(run.min_clearance_m, 2) + " m");
  t += row("map drift at the end", number(run.final_position_drift_m, 3) + " m, " +
                                       number(run.final_heading_drift_deg, 2) + "&deg;");
  t += row("trusted legs found wrong", std::to_string(run.wrong_trusted_legs));
  if (run.loop_candidates > 0)  // a place seen again
    t += row("loop closures", std::to_string(run.loop_candidates) + " candidates (" +
                                  std::to_string(run.loop_candidates_true) + " true, judged), " +
                                  std::to_string(run.loop_closures_accepted) + " accepted (" +
                                  std::to_string(run.loop_closures_wrong) + " wrong, judged), " +
                                  std::to_string(run.loop_corrections) +
                                  " moved the estimate; the chain alone drifted " +
                                  number(run.chained_position_drift_m, 3) + " m");
  t += row("wall time", number(run.wall_time_s, 1) + " s");
  return t + "</table>\n";
}

// A line chart of one value per stop (x: the stop).
std::string line_chart_svg(const std::string& title, const std::string& unit,
                           const std::vector<double>& values) {
  constexpr int kW = 460, kH = 200, kLeft = 50, kBottom = 30, kTop = 24, kRight = 10;
  const double top = std::max(1e-9, *std::max_element(values.begin(), values.end()));
  const auto x = [&](size_t i) {
    const double n = std::max<size_t>(1, values.size() - 1);
    return kLeft + (kW - kLeft - kRight) * static_cast<double>(i) / n;
  };
  const auto y = [&](double v) { return kH - kBottom - (kH - kBottom - kTop) * v / top; };
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" viewBox=\"0 0 " << kW << " " << kH << "\" role=\"img\"><title>" << xml_text(title)
    << "</title>\n<text x=\"" << kLeft << "\" y=\"16\" font-size=\"13\">" << xml_text(title) << " ("
    << xml_text(unit) << ")</text>\n<g stroke=\"#ccc\" font-size=\"11\" fill=\"#555\">";
  for (int k = 0; k <= 4; ++k) {
    const double v = top * k / 4.0;
    o << "<line x1=\"" << kLeft << "\" x2=\"" << kW - kRight << "\" y1=\"" << y(v) << "\" y2=\""
      << y(v) << "\"/><text stroke=\"none\" x=\"4\" y=\"" << y(v) + 4 << "\">"
      << number(v, top < 1 ? 3 : 0) << "</text>";
  }
  o << "<text stroke=\"none\" x=\"" << x(0) << "\" y=\"" << kH - 12
    << "\">0</text><text stroke=\"none\" x=\"" << x(values.size() - 1) - 8 << "\" y=\"" << kH - 12
    << "\">" << values.size() - 1 << "</text><text stroke=\"none\" x=\"" << (kLeft + kW) / 2 - 10
    << "\" y=\"" << kH - 2 << "\">stop</text></g>\n<polyline fill=\"none\" stroke=\""
    << hex(kEdgePointRgb) << "\" stroke-width=\"2\" points=\"";
  for (size_t i = 0; i < values.size(); ++i) o << x(i) << "," << y(values[i]) << " ";
  o << "\"/>\n</svg>\n";
  return o.str();
}

// The decision's sectors as seen from above, forward up, counter-clockwise positive: each sector
// shaded by its point count, the empty areas green, the heading chosen red.
std::string polar_plot_svg(const HeadingDecision& d, double chosen_rad) {
  constexpr double kR = 90.0, kC = 100.0;
  // Robot frame angle a (CCW from forward) to the plot: forward up, left to the left.
  const auto at = [&](double a, double r) {
    return Eigen::Vector2d(kC - r * std::sin(a), kC - r * std::cos(a));
  };
  const auto wedge = [&](double a0, double a1, const std::string& fill, double opacity) {
    const Eigen::Vector2d p0 = at(a0, kR), p1 = at(a1, kR);
    std::ostringstream o;
    o << std::fixed << std::setprecision(2) << "<path d=\"M" << kC << "," << kC << " L" << p0.x()
      << "," << p0.y() << " A" << kR << "," << kR << " 0 " << (a1 - a0 > M_PI ? 1 : 0) << " 0 "
      << p1.x() << "," << p1.y() << " Z\" fill=\"" << fill << "\" fill-opacity=\"" << opacity
      << "\"/>";
    return o.str();
  };
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"200\" height=\"200\" "
       "viewBox=\"0 0 200 200\" role=\"img\"><title>the decision's sectors (forward up, range "
    << number(d.range_m, 1)
    << " m)</title>\n<circle cx=\"100\" cy=\"100\" r=\"90\" "
       "fill=\"white\" stroke=\"#999\"/>\n";
  int most = 1;
  for (const Sector& s : d.sectors) most = std::max(most, s.count);
  const double width = d.sectors.empty() ? 0.0 : 2.0 * M_PI / d.sectors.size();
  for (const Sector& s : d.sectors) {
    if (s.count == 0) continue;
    o << wedge(s.start_rad, s.start_rad + width, "#555", 0.15 + 0.6 * s.count / most);
  }
  for (const EmptyArea& a : d.empty_areas) {
    double end = a.end_rad;
    while (end <= a.start_rad) end += 2.0 * M_PI;
    o << wedge(a.start_rad, end, hex(kEmptyRgb), 0.35);
  }
  const Eigen::Vector2d ahead = at(0.0, kR);
  o << "<line x1=\"100\" y1=\"100\" x2=\"" << ahead.x() << "\" y2=\"" << ahead.y()
    << "\" stroke=\"#333\" stroke-dasharray=\"4 3\"/>\n";
  const Eigen::Vector2d chosen = at(chosen_rad, kR);
  o << "<line x1=\"100\" y1=\"100\" x2=\"" << chosen.x() << "\" y2=\"" << chosen.y()
    << "\" stroke=\"" << hex(kChosenRgb) << "\" stroke-width=\"3\"/>\n"
    << "<circle cx=\"100\" cy=\"100\" r=\"4\" fill=\"#333\"/>\n"
    << "<text x=\"104\" y=\"22\" font-size=\"10\" fill=\"#333\">forward</text>\n</svg>\n";
  return o.str();
}

std::string snapshot_img(const StopSnapshot& snapshot) {
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", draw_stop_snapshot(snapshot, kSnapshotWidthPx), jpeg,
               {cv::IMWRITE_JPEG_QUALITY, kJpegQuality});
  return "<img alt=\"the stop's last image\" width=\"" +
         std::to_string(std::min(kSnapshotWidthPx, snapshot.image.cols)) +
         "\" src=\"data:image/jpeg;base64," + base64(std::string(jpeg.begin(), jpeg.end())) +
         "\">\n";
}

std::string stop_table(const JudgedStop& judged) {
  const StopRecord& s = judged.stop;
  std::string t = "<table>\n";
  t += row("decided by", "<b>" + xml_text(s.decided_by) + "</b>");
  t += row("turn", number(s.executed_turn_rad * kDegPerRad, 1) + "&deg; after the leg" +
                       (s.pre_turn_rad != 0.0
                            ? ", " + number(s.pre_turn_rad * kDegPerRad, 1) + "&deg; before it"
                            : ""));
  t += row("leg", number(s.odometry_distance_m, 2) + " m of " + number(s.leg_length_m, 2) + " m, " +
                      std::to_string(s.leg_images) + " images" +
                      (s.early_stop ? ", stopped early" : "") + (s.bumped ? ", bumped" : ""));
  t +=
      row("motion", yes_no(s.motion_status == MotionStatus::kOk, "ok", to_string(s.motion_status)) +
                        (judged.trusted ? ", trusted" : ", not trusted"));
  t += row("decision", xml_text(to_string(s.decision_status)) +
                           (s.decision_on_floor_boundary ? " (from the floor boundary)" : ""));
  t += row("path checks", std::to_string(s.path_checks) +
                              (s.path_clear ? "" : ", the path was never seen free") +
                              (s.look_cautious ? ", a cautious leg" : ""));
  t += row("edge points, triangles",
           std::to_string(s.edge_points) + ", " + std::to_string(s.kept_triangles));
  t += row("times (ms)", "motion " + number(s.motion_ms, 0) + ", edges " + number(s.edges_ms, 0) +
                             ", planes " + number(s.planes_ms, 0) + ", decision " +
                             number(s.decision_ms, 0) + ", total " + number(s.total_ms, 0));
  t += row("latency", number(s.latency_ms, 0) + " ms");
  t += row("judge (truth)", "position error " + number(judged.leg_position_error_m, 3) +
                                " m, heading error " + number(judged.leg_heading_error_deg, 2) +
                                "&deg;, clearance " + number(judged.clearance_m, 2) + " m" +
                                (judged.wrong() ? ", " + yes_no(false, "", "wrong") : ""));
  return t + "</table>\n";
}

std::string stop_article(const JudgedStop& judged) {
  const StopRecord& s = judged.stop;
  std::string a = "<article class=\"stop\" data-stop=\"" + std::to_string(s.index) +
                  "\">\n<h3>Stop " + std::to_string(s.index) + " &mdash; " +
                  xml_text(s.decided_by) + "</h3>\n" + "<div class=\"row\">\n";
  if (s.snapshot && !s.snapshot->image.empty()) a += snapshot_img(*s.snapshot);
  a +=
      polar_plot_svg(s.decision, s.executed_turn_rad) + stop_table(judged) + "</div>\n</article>\n";
  return a;
}

// The page around `body`: the head with the style, the title as its heading unless the body
// has its own, and the slider's script at the end.
std::string page(const std::string& title, const std::string& body, bool heading = true) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         xml_text(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" +
         (heading ? "<h1>" + xml_text(title) + "</h1>\n" : "") + body + "<script>" + kScript +
         "</script>\n</body>\n</html>\n";
}

bool table_line(const std::string& line) {
  return line.size() >= 2 && line.front() == '|';
}

// The cells of a Markdown table row "| a | b |", trimmed.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] != '|') {
      cell += line[i];
      continue;
    }
    const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    cell.clear();
  }
  return out;
}

std::string table_html(const std::vector<std::string>& rows) {
  std::string t = "<table class=\"eval\">\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    if (r == 1 && rows[r].find_first_not_of("|-: ") == std::string::npos) continue;  // |---|
    const char* tag = r == 0 ? "th" : "td";
    t += "<tr>";
    for (const std::string& c : cells(rows[r]))
      t += std::string("<") + tag + ">" + xml_text(c) + "</" + tag + ">";
    t += "</tr>\n";
  }
  return t + "</table>\n";
}

std::string legend() {
  const auto item = [](const Rgb& c, const std::string& what) {
    return "<span><span class=\"swatch\" style=\"background:" + hex(c) + "\"></span> " + what +
           "</span>";
  };
  return "<p class=\"legend\">" + item(kTrackRgb, "feature tracks") +
         item(kEdgeRgb, "edge points") + item(kBoundaryRgb, "floor boundary") +
         item(kEmptyRgb, "empty areas") + item(kChosenRgb, "the heading chosen") + "</p>\n";
}

}  // namespace

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

cv::Mat draw_stop_snapshot(const StopSnapshot& snapshot, int max_width_px) {
  cv::Mat bgr_image;
  cv::cvtColor(snapshot.image, bgr_image, cv::COLOR_GRAY2BGR);
  const double scale = std::min(1.0, static_cast<double>(max_width_px) / snapshot.image.cols);
  if (scale < 1.0) cv::resize(bgr_image, bgr_image, cv::Size(), scale, scale, cv::INTER_AREA);
  const auto dots = [&](const std::vector<Eigen::Vector2d>& pixels, const Rgb& colour, int r) {
    for (const Eigen::Vector2d& p : pixels) {
      const cv::Point2d q((p.x() + 0.5) * scale - 0.5, (p.y() + 0.5) * scale - 0.5);
      cv::circle(bgr_image, q, r, bgr(colour), cv::FILLED, cv::LINE_AA);
    }
  };
  dots(snapshot.edge_points, kEdgeRgb, 1);
  dots(snapshot.floor_boundary, kBoundaryRgb, 2);
  dots(snapshot.tracks, kTrackRgb, 2);
  return bgr_image;
}

std::string run_report_html(const RunResult& run, const RunOptions& options,
                            const sim::World& world) {
  const std::string title = "omninav run: " + run.world + ", seed " + std::to_string(run.seed);
  std::vector<double> latency, drift;
  for (const JudgedStop& s : run.stops) {
    latency.push_back(s.stop.latency_ms);
    drift.push_back((s.estimated_end.position_m - s.true_end.position_m).norm());
  }
  std::string h =
      "<div class=\"top\">\n<div>" + summary_table(run, options) +
      "<p>The top view: the map's edge points blue and plane points orange, each stop's heading "
      "green and the heading chosen red, the start a triangle, the end a square, the goals "
      "green circles, the true walls grey.</p></div>\n";
  h += "<div class=\"figure\" id=\"topview\">\n" + topview_svg(run, world) + "</div>\n</div>\n";
  if (!run.stops.empty()) {
    h += "<h2>Along the run</h2>\n<div class=\"charts\">\n" +
         line_chart_svg("latency at each stop", "ms", latency) +
         line_chart_svg("map drift at each stop's end (truth)", "m", drift) + "</div>\n";
  }
  h += "<h2>Stops</h2>\n" + legend();
  h += "<div class=\"controls\"><button id=\"stop-prev\" type=\"button\">&#9664;</button> "
       "<input id=\"stop-slider\" type=\"range\" min=\"0\" max=\"" +
       std::to_string(std::max<int>(0, static_cast<int>(run.stops.size()) - 1)) +
       "\" value=\"0\"> <button id=\"stop-next\" type=\"button\">&#9654;</button> "
       "<span id=\"stop-label\"></span> <label><input id=\"stop-all\" type=\"checkbox\"> all "
       "stops</label></div>\n";
  for (const JudgedStop& s : run.stops) h += stop_article(s);
  return page(title, h);
}

std::string markdown_html(const std::string& markdown) {
  std::istringstream in(markdown);
  std::string line, html, paragraph;
  std::vector<std::string> table;
  const auto flush = [&] {
    if (!paragraph.empty()) html += "<p>" + xml_text(paragraph) + "</p>\n";
    if (!table.empty()) html += table_html(table);
    paragraph.clear();
    table.clear();
  };
  while (std::getline(in, line)) {
    if (table_line(line)) {
      if (!paragraph.empty()) flush();
      table.push_back(line);
      continue;
    }
    if (!table.empty() || line.empty()) flush();
    if (line.rfind("## ", 0) == 0) {
      flush();
      html += "<h2>" + xml_text(line.substr(3)) + "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      flush();
      html += "<h1>" + xml_text(line.substr(2)) + "</h1>\n";
    } else if (!line.empty()) {
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  flush();
  return html;
}

std::string eval_report_html(const std::string& eval_markdown) {
  return page("omninav evaluation", markdown_html(eval_markdown), false);
}

std::string leg_report_html(const Leg& leg, const LegResult& result, const Calibration& calib,
                            const std::string& source) {
  const LegMotion& m = result.motion;
  std::string t = "<table class=\"summary\">\n";
  t += row("images", std::to_string(leg.images.size()) +
                         (leg.odometry_m.empty()
                              ? ""
                              : ", " + number(leg.odometry_m.back() - leg.odometry_m.front(), 3) +
                                    " m by odometry"));
  t += row("motion", yes_no(m.status == MotionStatus::kOk, "ok", to_string(m.status)) + ", " +
                         std::to_string(m.frames_estimated()) + " of " +
                         std::to_string(m.frames.size()) + " frames, " +
                         (m.metric ? "metric" : "unit scale"));
  t += row("tracks, points",
           std::to_string(m.tracking.tracks.size()) + ", " + std::to_string(m.points.size()));
  t += row("bundle adjustment", "RMS " + number(m.bundle.final_rms_rad * 1e3, 3) + " mrad");
  if (result.floor_check.checked) {
    t += row("floor check", yes_no(result.floor_check.passed, "passed", "failed") + " (" +
                                std::to_string(result.floor_check.below) + " of " +
                                std::to_string(result.floor_check.points) +
                                " points below the floor)");
  }
  const EdgeResult& e = result.edges;
  t += row("edges", std::to_string(e.detected) + " detected, " + std::to_string(e.matched) +
                        " matched, " + std::to_string(e.triangulated) + " triangulated");
  t += row("planes", std::to_string(result.planes.candidates.size()) + " candidates, " +
                         std::to_string(result.planes.kept.size()) + " kept");
  t += row("decision", xml_text(to_string(result.decision.status)) + ", heading change " +
                           number(result.decision.heading_change_rad * kDegPerRad, 1) + "&deg;");
  t += row("time", number(result.total_ms, 0) + " ms");
  t += "</table>\n";
  std::string h = t + legend() +
                  "<article class=\"stop\" data-stop=\"0\">\n<h3>The leg's last image</h3>\n<div "
                  "class=\"row\">\n";
  if (!leg.images.empty()) {
    StopSnapshot snapshot = stop_snapshot(leg.images.back(), result.floor_boundary, calib);
    add_leg_to_snapshot(result, calib, &snapshot);
    h += snapshot_img(snapshot);
  }
  h += polar_plot_svg(result.decision, result.decision.heading_change_rad) + "</div>\n</article>\n";
  return page("omninav process: " + source, h);
}

}  // namespace omninav::report

#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "report/drawing.h"

namespace omninav::report {

// A bar chart as the papers plot their counts ([Textureless-Nav] Fig. 10, Fig. 16): one bar per
// category, left to right, on a y axis from zero.
struct BarChart {
  std::string title, subtitle;  // each one line, made smaller when too wide for the image
  std::string x_label, y_label;
  std::vector<std::string> categories;  // the x tick under each bar
  std::vector<double> values;           // one per category, >= 0
  Rgb colour = kEdgePointRgb;
};

// Where draw_bar_chart_png puts things (pixels, y down), for the drawing and for tests.
struct BarChartLayout {
  int width_px = 0, height_px = 0;
  cv::Rect plot;  // the axes' box; the x axis is its bottom row, bars stand on it
  double y_max = 1.0, y_step = 1.0;  // the y axis' top value and its tick spacing
  double slot_px = 0.0;              // each category's width along x
  int bar_width_px = 1;
  int bar_centre_x(int i) const;  // the centre column of bar i
  int y_px(double value) const;   // the row of a value on the y axis
};
BarChartLayout bar_chart_layout(const BarChart& chart);

// The chart as a BGR image of bar_chart_layout's size: title, axes with ticks and labels, a light
// grid at each y tick, the bars in `colour` with their values above them when there is room.
cv::Mat draw_bar_chart_png(const BarChart& chart);

}  // namespace omninav::report

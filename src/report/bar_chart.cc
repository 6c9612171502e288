#include "report/bar_chart.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace omninav::report {
namespace {

constexpr int kMinWidthPx = 800, kHeightPx = 480;
constexpr int kLeftPx = 90, kRightPx = 30, kTopPx = 80, kBottomPx = 70;
constexpr double kMinSlotPx = 12.0;  // bars narrower than this would not read as bars
constexpr double kTextScale = 0.5, kTitleScale = 0.65;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);

// A tick spacing of 1, 2 or 5 times a power of ten giving about five ticks up to `top` (whole
// numbers at least: the charts count things).
double nice_step(double top) {
  const double raw = std::max(top / 5.0, 1.0);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

cv::Size text_size(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
}

// Text centred on column x, its baseline at row y.
void put_centred(cv::Mat& img, const std::string& text, int x, int y, double scale) {
  put_text(img, text, {x - text_size(text, scale).width / 2, y}, scale, kInk);
}

// Centred as put_centred, its scale reduced until it fits the image with a margin.
void put_fitted(cv::Mat& img, const std::string& text, int x, int y, double scale) {
  const int room = img.cols - 20;
  const int width = text_size(text, scale).width;
  if (width > room) scale *= static_cast<double>(room) / width;
  put_centred(img, text, x, y, scale);
}

// The y label, written up the left edge: drawn flat, then turned a quarter counter-clockwise.
void put_vertical(cv::Mat& img, const std::string& text, int x, int centre_y) {
  const cv::Size size = text_size(text, kTextScale);
  cv::Mat flat(size.height + 8, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(flat, text, {2, size.height + 2}, kTextScale, kInk);
  cv::Mat turned;
  cv::rotate(flat, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int top = std::clamp(centre_y - turned.rows / 2, 0, img.rows - turned.rows);
  const int left = std::clamp(x, 0, img.cols - turned.cols);
  turned.copyTo(img(cv::Rect(left, top, turned.cols, turned.rows)));
}

void draw_axes(cv::Mat& img, const BarChart& chart, const BarChartLayout& l) {
  for (double v = 0.0; v <= l.y_max + 1e-9; v += l.y_step) {
    const int y = l.y_px(v);
    if (v > 0.0) cv::line(img, {l.plot.x + 1, y}, {l.plot.br().x, y}, kGrid, 1);
    cv::line(img, {l.plot.x - 5, y}, {l.plot.x, y}, kInk, 1);
    const std::string text = number_text(v);
    const cv::Size size = text_size(text, kTextScale);
    put_text(img, text, {l.plot.x - 8 - size.width, y + size.height / 2}, kTextScale, kInk);
  }
  // Category ticks, every k-th labelled so that the labels do not run into each other.
  int widest = 1;
  for (const std::string& c : chart.categories)
    widest = std::max(widest, text_size(c, kTextScale).width);
  const int every = std::max(1, static_cast<int>(std::ceil((widest + 6) / l.slot_px)));
  const int axis_y = l.plot.br().y;
  for (int i = 0; i < static_cast<int>(chart.categories.size()); ++i) {
    const int x = l.bar_centre_x(i);
    cv::line(img, {x, axis_y}, {x, axis_y + 4}, kInk, 1);
    if (i % every == 0) put_centred(img, chart.categories[i], x, axis_y + 20, kTextScale);
  }
  cv::line(img, {l.plot.x, l.plot.y}, {l.plot.x, axis_y}, kInk, 1);
  cv::line(img, {l.plot.x, axis_y}, {l.plot.br().x, axis_y}, kInk, 1);
  put_centred(img, chart.x_label, l.plot.x + l.plot.width / 2, l.height_px - 18, kTextScale);
  put_vertical(img, chart.y_label, 6, l.plot.y + l.plot.height / 2);
  put_fitted(img, chart.title, l.width_px / 2, 30, kTitleScale);
  put_fitted(img, chart.subtitle, l.width_px / 2, 56, kTextScale);
}

void draw_bars(cv::Mat& img, const BarChart& chart, const BarChartLayout& l) {
  const cv::Scalar colour = bgr(chart.colour);
  // Values above the bars when each fits in its slot.
  int widest = 0;
  for (double v : chart.values) widest = std::max(widest, text_size(number_text(v), 0.4).width);
  const bool labels = widest + 2 <= l.slot_px;
  for (int i = 0; i < static_cast<int>(chart.values.size()); ++i) {
    const int top = l.y_px(chart.values[i]);
    const int left = l.bar_centre_x(i) - l.bar_width_px / 2;
    const int bottom = l.plot.br().y - 1;  // standing on the axis, not over it
    if (top <= bottom)
      cv::rectangle(img, {left, top}, {left + l.bar_width_px - 1, bottom}, colour, cv::FILLED);
    if (labels) put_centred(img, number_text(chart.values[i]), l.bar_centre_x(i), top - 5, 0.4);
  }
}

}  // namespace

int BarChartLayout::bar_centre_x(int i) const {
  return plot.x + static_cast<int>((i + 0.5) * slot_px);
}

int BarChartLayout::y_px(double value) const {
  return plot.br().y - static_cast<int>(std::lround(value / y_max * plot.height));
}

BarChartLayout bar_chart_layout(const BarChart& chart) {
  BarChartLayout l;
  const int n = std::max<int>(1, static_cast<int>(chart.values.size()));
  l.width_px = std::max(kMinWidthPx, kLeftPx + kRightPx + static_cast<int>(kMinSlotPx * n));
  l.height_px = kHeightPx;
  l.plot =
      cv::Rect(kLeftPx, kTopPx, l.width_px - kLeftPx - kRightPx, l.height_px - kTopPx - kBottomPx);
  const double top =
      chart.values.empty() ? 0.0 : *std::max_element(chart.values.begin(), chart.values.end());
  l.y_step = nice_step(top);
  l.y_max = std::max(1.0, std::ceil(top / l.y_step)) * l.y_step;
  l.slot_px = static_cast<double>(l.plot.width) / n;
  l.bar_width_px = std::max(1, static_cast<int>(0.7 * l.slot_px));
  return l;
}

cv::Mat draw_bar_chart_png(const BarChart& chart) {
  const BarChartLayout l = bar_chart_layout(chart);
  cv::Mat img(l.height_px, l.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_axes(img, chart, l);
  draw_bars(img, chart, l);
  return img;
}

}  // namespace omninav::report

#include "plot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace slat::tools::keyframe {
namespace {

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);

std::string format_tick(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

/// A round step giving about n ticks over the span.
double tick_step(double span, int n) {
  const double raw = span / n;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * magnitude) return m * magnitude;
  }
  return 10 * magnitude;
}

}  // namespace

Chart::Chart(std::string title, std::string x_label, std::string y_label, double x0, double x1, double y0, double y1,
             cv::Size size)
    : canvas_(size, CV_8UC3, cv::Scalar(255, 255, 255)),
      area_(80, 40, size.width - 280, size.height - 100),
      x0_(x0), x1_(x1 > x0 ? x1 : x0 + 1), y0_(y0), y1_(y1 > y0 ? y1 : y0 + 1),
      x_label_(std::move(x_label)), y_label_(std::move(y_label)), title_(std::move(title)) {}

cv::Point Chart::to_pixel(double x, double y) const {
  const double u = area_.x + (x - x0_) / (x1_ - x0_) * area_.width;
  const double v = area_.y + area_.height - (y - y0_) / (y1_ - y0_) * area_.height;
  return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
}

void Chart::line(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& colour, int thickness) {
  for (std::size_t i = 1; i < std::min(x.size(), y.size()); ++i) {
    cv::line(canvas_, to_pixel(x[i - 1], y[i - 1]), to_pixel(x[i], y[i]), colour, thickness, cv::LINE_AA);
  }
}

void Chart::dots(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& colour, int radius) {
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    cv::circle(canvas_, to_pixel(x[i], y[i]), radius, colour, cv::FILLED, cv::LINE_AA);
  }
}

void Chart::vline(double x, const cv::Scalar& colour, int thickness) {
  cv::line(canvas_, to_pixel(x, y0_), to_pixel(x, y1_), colour, thickness);
}

void Chart::hline(double y, const cv::Scalar& colour, int thickness) {
  cv::line(canvas_, to_pixel(x0_, y), to_pixel(x1_, y), colour, thickness);
}

void Chart::legend(const std::string& label, const cv::Scalar& colour) {
  const int x = area_.x + area_.width + 20, y = area_.y + 10 + 22 * legend_row_++;
  cv::rectangle(canvas_, {x, y - 8, 18, 10}, colour, cv::FILLED);
  cv::putText(canvas_, label, {x + 26, y + 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1, cv::LINE_AA);
}

void Chart::y_tick_labels(const std::vector<std::pair<double, std::string>>& ticks) {
  custom_y_ticks_ = true;
  for (const auto& [y, label] : ticks) {
    const auto p = to_pixel(x0_, y);
    cv::putText(canvas_, label, {4, p.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  }
}

void Chart::draw_axes() {
  const double xs = tick_step(x1_ - x0_, 10), ys = tick_step(y1_ - y0_, 5);
  for (double x = std::ceil(x0_ / xs) * xs; x <= x1_ + 1e-9; x += xs) {
    const auto p = to_pixel(x, y0_);
    cv::line(canvas_, {p.x, area_.y}, {p.x, area_.y + area_.height}, kGrid, 1);
    cv::putText(canvas_, format_tick(x), {p.x - 12, p.y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  }
  if (!custom_y_ticks_) {
    for (double y = std::ceil(y0_ / ys) * ys; y <= y1_ + 1e-9; y += ys) {
      const auto p = to_pixel(x0_, y);
      cv::line(canvas_, {area_.x, p.y}, {area_.x + area_.width, p.y}, kGrid, 1);
      cv::putText(canvas_, format_tick(y), {area_.x - 45, p.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
    }
  }
  cv::rectangle(canvas_, area_, kInk, 1);
  cv::putText(canvas_, title_, {area_.x, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, kInk, 1, cv::LINE_AA);
  cv::putText(canvas_, x_label_, {area_.x + area_.width / 2 - 40, area_.y + area_.height + 40},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1, cv::LINE_AA);
  cv::putText(canvas_, y_label_, {4, area_.y - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1, cv::LINE_AA);
}

void Chart::save(const std::string& file) {
  cv::Mat drawn = canvas_.clone();
  std::swap(drawn, canvas_);
  draw_axes();  // on top, drawn last so the data never hides them
  if (!cv::imwrite(file, canvas_)) throw std::runtime_error("cannot write " + file);
  std::swap(drawn, canvas_);
}

cv::Scalar Chart::palette(std::size_t i) {
  static const std::vector<cv::Scalar> colours{{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                               {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127},
                                               {34, 189, 188},  {207, 190, 23}};  // tab10's last two
  return colours[i % colours.size()];
}

}  // namespace slat::tools::keyframe

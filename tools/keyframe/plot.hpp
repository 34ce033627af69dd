#pragma once
// A small chart on an OpenCV canvas: axes with ticks, lines, dots, bands and
// a legend, written as PNG. Enough for the keyframe experiments' figures.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace slat::tools::keyframe {

class Chart {
 public:
  Chart(std::string title, std::string x_label, std::string y_label, double x0, double x1, double y0, double y1,
        cv::Size size = {1100, 520});
  void line(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& colour, int thickness = 2);
  void dots(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& colour, int radius = 3);
  /// A vertical mark across the whole plot (an event, say).
  void vline(double x, const cv::Scalar& colour, int thickness = 1);
  void hline(double y, const cv::Scalar& colour, int thickness = 1);
  void legend(const std::string& label, const cv::Scalar& colour);
  void y_tick_labels(const std::vector<std::pair<double, std::string>>& ticks);
  void save(const std::string& file);

  /// Distinct colours for series i of n (BGR).
  static cv::Scalar palette(std::size_t i);

 private:
  cv::Point to_pixel(double x, double y) const;
  void draw_axes();
  cv::Mat canvas_;
  cv::Rect area_;
  double x0_, x1_, y0_, y1_;
  int legend_row_ = 0;
  bool custom_y_ticks_ = false;
  std::string x_label_, y_label_, title_;
};

}  // namespace slat::tools::keyframe

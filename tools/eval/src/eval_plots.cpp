#include "eval_plots.hpp"

#include <algorithm>
#include <cmath>

#include "plot.hpp"
#include "slat/core/field.hpp"
#include "slat/eval/run_eval.hpp"

namespace slat::tools::eval {

namespace fs = std::filesystem;
using keyframe::Chart;

namespace {

const cv::Scalar kLineGrey{170, 170, 170};
const cv::Scalar kTruth{60, 160, 60};
const cv::Scalar kOdometry{40, 120, 230};
const cv::Scalar kEstimate{200, 80, 30};

void draw_field(Chart& chart, const core::FieldModel& field) {
  for (const auto& line : field.lines()) {
    chart.line({line.segment.a.x, line.segment.b.x}, {line.segment.a.y, line.segment.b.y}, kLineGrey, 1);
  }
  std::vector<double> x, y;
  const auto& circle = field.centre_circle();
  for (int i = 0; i <= 72; ++i) {
    const double a = 2 * M_PI * i / 72;
    x.push_back(circle.centre.x + circle.radius * std::cos(a));
    y.push_back(circle.centre.y + circle.radius * std::sin(a));
  }
  chart.line(x, y, kLineGrey, 1);
}

void add_trajectory(Chart& chart, const slat::eval::Trajectory& t, const cv::Scalar& colour, const std::string& label) {
  std::vector<double> x, y;
  for (const auto& p : t) {
    x.push_back(p.x_mm);
    y.push_back(p.y_mm);
  }
  chart.line(x, y, colour, 2);
  chart.legend(label, colour);
}

}  // namespace

std::string trajectory_plot(const fs::path& run, const std::string& robot, const core::FieldModel& field,
                            const fs::path& out, const slat::eval::RobotEval& e) {
  const auto carpet = field.carpet_area();
  const double aspect = (carpet.x_max - carpet.x_min) / (carpet.y_max - carpet.y_min);
  Chart chart(run.filename().string() + ", robot " + robot + ": ATE " + std::to_string(int(e.estimate.position_mm.rmse)) +
                  " mm (odometry " + std::to_string(int(e.odometry.position_mm.rmse)) + " mm)",
              "x (mm)", "y (mm)", carpet.x_min, carpet.x_max, carpet.y_min, carpet.y_max,
              // The chart's plot area is the canvas less 280 px across and 100 down: equal scales.
              cv::Size(1100, static_cast<int>((1100 - 280) / aspect) + 100));
  draw_field(chart, field);
  add_trajectory(chart, slat::eval::read_tum(run / "truth" / ("robot_" + robot + ".tum")), kTruth, "truth");
  add_trajectory(chart, slat::eval::read_tum(run / "odometry" / ("robot_" + robot + ".tum")), kOdometry, "odometry");
  add_trajectory(chart, slat::eval::read_tum(run / "estimate" / ("robot_" + robot + ".tum")), kEstimate, "estimate");
  const auto file = (out / (run.filename().string() + "_robot_" + robot + "_trajectory.png")).string();
  chart.save(file);
  return file;
}

std::string entropy_plot(const fs::path& run, const std::string& robot, const fs::path& out) {
  const auto gate = slat::eval::read_gate_timeline(run, robot);
  std::vector<double> t, e, h_mo, h_so, threshold, key_t, key_e;
  for (const auto& g : gate) {
    t.push_back(g.t_s);
    e.push_back(g.e);
    h_mo.push_back(g.h_mo);
    h_so.push_back(g.h_so);
    threshold.push_back(g.threshold);
    if (g.keyframe) {
      key_t.push_back(g.t_s);
      key_e.push_back(g.e);
    }
  }
  const double end = t.empty() ? 1.0 : t.back();
  Chart chart(run.filename().string() + ", robot " + robot + ": the gate's entropy, keyframes marked", "t (s)",
              "entropy", 0, end, 0, 1.05);
  chart.line(t, h_mo, Chart::palette(1), 1);
  chart.legend("H_MO", Chart::palette(1));
  chart.line(t, h_so, Chart::palette(2), 1);
  chart.legend("H_SO", Chart::palette(2));
  chart.line(t, threshold, kLineGrey, 1);
  chart.legend("threshold", kLineGrey);
  chart.line(t, e, Chart::palette(0), 2);
  chart.legend("e_t", Chart::palette(0));
  chart.dots(key_t, key_e, cv::Scalar(0, 0, 220), 3);
  chart.legend("keyframe", cv::Scalar(0, 0, 220));
  const auto file = (out / (run.filename().string() + "_robot_" + robot + "_entropy.png")).string();
  chart.save(file);
  return file;
}

std::string trade_off_plot(const std::vector<TradeOffPoint>& points, const fs::path& file, const TradeOffPoint* best) {
  double max_ate = 1;
  std::vector<std::string> series;
  for (const auto& p : points) {
    max_ate = std::max(max_ate, p.ate_mm);
    if (std::find(series.begin(), series.end(), p.series) == series.end()) series.push_back(p.series);
  }
  Chart chart("ATE against keyframe share", "keyframe share", "ATE RMSE (mm)", 0, 1.0, 0, 1.1 * max_ate);
  for (std::size_t i = 0; i < series.size(); ++i) {
    std::vector<double> x, y;
    for (const auto& p : points) {
      if (p.series != series[i]) continue;
      x.push_back(p.keyframe_share);
      y.push_back(p.ate_mm);
    }
    chart.dots(x, y, Chart::palette(i), 5);
    chart.legend(series[i], Chart::palette(i));
  }
  if (best) {
    chart.dots({best->keyframe_share}, {best->ate_mm}, cv::Scalar(0, 0, 0), 9);
    chart.legend("best trade-off", cv::Scalar(0, 0, 0));
  }
  chart.save(file.string());
  return file.string();
}

std::vector<std::string> plot_runs(const std::vector<std::string>& runs, const fs::path& out,
                                   const fs::path& config_dir) {
  fs::create_directories(out);
  const auto field = core::FieldModel::load(config_dir);
  std::vector<std::string> written;
  std::vector<TradeOffPoint> points;
  for (const auto& run : runs) {
    for (const auto& robot : slat::eval::run_robots(run)) {
      const auto e = slat::eval::evaluate_robot(run, robot);
      written.push_back(trajectory_plot(run, robot, field, out, e));
      written.push_back(entropy_plot(run, robot, out));
      points.push_back({"robot " + robot, e.keyframe_share, e.estimate.position_mm.rmse});
    }
  }
  if (runs.size() >= 2) written.push_back(trade_off_plot(points, out / "ate_vs_keyframe_ratio.png"));
  return written;
}

}  // namespace slat::tools::eval

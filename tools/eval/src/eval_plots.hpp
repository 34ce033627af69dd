#pragma once
// slat-eval plot: PNG figures of sim runs.
//   RUNNAME_robot_T_P_trajectory.png  truth, odometry and estimate on a drawing of the field
//   RUNNAME_robot_T_P_entropy.png     e_t, H_MO and H_SO over time, keyframes marked
//   ate_vs_keyframe_ratio.png         (two runs or more) ATE RMSE against the keyframe share
#include <filesystem>
#include <string>
#include <vector>

#include "slat/core/field.hpp"
#include "slat/eval/run_eval.hpp"

namespace slat::tools::eval {

std::string trajectory_plot(const std::filesystem::path& run, const std::string& robot, const core::FieldModel& field,
                            const std::filesystem::path& out, const slat::eval::RobotEval& e);
std::string entropy_plot(const std::filesystem::path& run, const std::string& robot, const std::filesystem::path& out);

/// One dot of the ATE-against-keyframe-share figure.
struct TradeOffPoint {
  std::string series;  // a robot, say
  double keyframe_share = 0;
  double ate_mm = 0;
};
/// `best` (if any) is circled: the best trade-off.
std::string trade_off_plot(const std::vector<TradeOffPoint>& points, const std::filesystem::path& file,
                           const TradeOffPoint* best = nullptr);

/// Returns the files written.
std::vector<std::string> plot_runs(const std::vector<std::string>& runs, const std::filesystem::path& out,
                                   const std::filesystem::path& config_dir);

}  // namespace slat::tools::eval

#pragma once
// slat-eval plot: PNG figures of sim runs.
//   RUNNAME_robot_T_P_trajectory.png  truth, odometry and estimate on a drawing of the field
//   RUNNAME_robot_T_P_entropy.png     e_t, H_MO and H_SO over time, keyframes marked
//   ate_vs_keyframe_ratio.png         (two runs or more) ATE RMSE against the keyframe share
#include <filesystem>
#include <string>
#include <vector>

namespace slat::tools::eval {

/// Returns the files written.
std::vector<std::string> plot_runs(const std::vector<std::string>& runs, const std::filesystem::path& out,
                                   const std::filesystem::path& config_dir);

}  // namespace slat::tools::eval

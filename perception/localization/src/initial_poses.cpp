#include "slat/perception/localization/initial_poses.hpp"

#include <stdexcept>
#include <string>

namespace slat::perception::localization {
namespace {

/// On a sideline facing into the field: the left one (y > 0) faces -y.
std::vector<PoseGuess> on_sidelines(double x, double half_width, const Eigen::Matrix3d& cov) {
  return {{core::RobotPose(x, half_width, -core::kPi / 2.0), cov},
          {core::RobotPose(x, -half_width, core::kPi / 2.0), cov}};
}

}  // namespace

std::vector<PoseGuess> initial_poses(StartSituation situation, int player, const InitialPoseParams& params,
                                     const core::FieldModel& field) {
  const double half_width = field.dimensions().width / 2.0;
  std::vector<PoseGuess> out;
  switch (situation) {
    case StartSituation::ready_sidelines: {
      // Along x the robot can be anywhere in the own half: one pair of
      // hypotheses per configured x; y and heading are known.
      const Eigen::Matrix3d cov =
          pose_covariance(params.sideline_sigma_x_mm, params.sideline_sigma_y_mm, params.sideline_sigma_rad);
      for (const double x : params.sideline_x_mm) {
        for (const auto& g : on_sidelines(x, half_width, cov)) out.push_back(g);
      }
      break;
    }
    case StartSituation::kickoff_positions: {
      if (player < 1 || static_cast<std::size_t>(player) > params.kickoff.size()) {
        throw std::invalid_argument("initial_poses: no kick-off position for player " + std::to_string(player));
      }
      const auto& k = params.kickoff[static_cast<std::size_t>(player - 1)];
      out.push_back({core::RobotPose(k[0], k[1], k[2]),
                     pose_covariance(params.kickoff_sigma_mm, params.kickoff_sigma_mm, params.kickoff_sigma_rad)});
      break;
    }
    case StartSituation::penalty_return:
      out = on_sidelines(params.penalty_return_x_mm, half_width,
                         pose_covariance(params.penalty_return_sigma_mm, params.penalty_return_sigma_mm,
                                  params.penalty_return_sigma_rad));
      break;
  }
  return out;
}

core::RobotPose mirrored(const core::RobotPose& pose) {
  return {-pose.x(), -pose.y(), pose.theta() + core::kPi};
}

}  // namespace slat::perception::localization

#pragma once
// Where localization starts from: what the game state says about the own
// pose (SPL rules), as pose hypotheses with covariances.
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/perception/localization/params.hpp"

#include <Eigen/Core>

#include <vector>

namespace slat::perception::localization {

struct PoseGuess {
  core::RobotPose pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

/// A pose covariance from independent sigmas of x, y (mm) and theta (rad).
inline Eigen::Matrix3d pose_covariance(double sigma_x, double sigma_y, double sigma_theta) {
  return Eigen::Vector3d(sigma_x * sigma_x, sigma_y * sigma_y, sigma_theta * sigma_theta).asDiagonal();
}

enum class StartSituation {
  ready_sidelines,   ///< READY: robots walk in from the sidelines of their own half
  kickoff_positions, ///< SET after a manual placement: the player's kick-off position
  penalty_return,    ///< back from a penalty: a sideline at penalty_return_x, facing in
};

/// The hypotheses of `player` (1..7) for a situation; throws
/// std::invalid_argument for a player without a kick-off position.
std::vector<PoseGuess> initial_poses(StartSituation situation, int player, const InitialPoseParams& params,
                                     const core::FieldModel& field);

/// The pose the symmetric field cannot tell from `pose`: turned by pi about the centre.
core::RobotPose mirrored(const core::RobotPose& pose);

}  // namespace slat::perception::localization

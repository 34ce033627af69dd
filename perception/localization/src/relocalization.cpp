#include "slat/perception/localization/relocalization.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/chi_square.hpp"
#include "slat/perception/localization/pose_from_one_frame.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <utility>

namespace slat::perception::localization {

std::vector<Hypothesis> start_hypotheses(const std::vector<PoseGuess>& guesses, bool with_mirror,
                                         const std::optional<OdometryCalibration>& calibration, int own_player,
                                         std::size_t max_hypotheses) {
  std::vector<Hypothesis> out;
  for (const auto& g : guesses) {
    for (int m = 0; m < (with_mirror ? 2 : 1); ++m) {
      Hypothesis h;
      h.ekf = AugmentedEkf(m == 0 ? g.pose : mirrored(g.pose), g.covariance);
      if (calibration) h.ekf.add_odometry_calibration(*calibration);
      h.players = {own_player};
      out.push_back(std::move(h));
    }
  }
  if (out.size() > max_hypotheses) out.resize(max_hypotheses);
  return out;
}

bool stands_at_one_of(const AugmentedEkf& ekf, const std::vector<PoseGuess>& guesses) {
  const core::RobotPose own = ekf.robot_pose(0);
  const Eigen::Matrix3d own_covariance = ekf.robot_covariance(0);
  for (const auto& g : guesses) {
    const Eigen::Vector3d error(own.x() - g.pose.x(), own.y() - g.pose.y(),
                                core::normalize_angle(own.theta() - g.pose.theta()));
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(own_covariance + g.covariance);
    if (ldlt.info() == Eigen::Success && error.dot(ldlt.solve(error)) <= core::kChiSquare3Dof99) return true;
  }
  return false;
}

std::vector<Hypothesis> widened(Hypothesis base, bool with_mirror, const AssociationParams& ap) {
  const Eigen::Matrix3d wide = pose_covariance(ap.relocalize_sigma_mm, ap.relocalize_sigma_mm, ap.relocalize_sigma_rad);
  const core::RobotPose pose = base.ekf.robot_pose(0);
  base.ekf.reset_robot(0, pose, wide);
  base.log_weight = 0.0;
  base.lost_streak = 0;
  base.lost_streak_measurements = 0;
  std::vector<Hypothesis> out = {base};
  if (with_mirror) {
    Hypothesis mirror = std::move(base);
    mirror.ekf.reset_robot(0, mirrored(pose), wide);
    out.push_back(std::move(mirror));
  }
  return out;
}

void add_explanations_nearby(std::vector<Hypothesis>& hypotheses, const Detections& d, const ViewCone& view,
                             const LocalizationParams& params, const core::FieldModel& field,
                             const core::FieldRect& carpet) {
  // One widened Gaussian snaps to whichever explanation of the next frame
  // lies nearest its drifted mean (on a goal line, a T corner one metre
  // off). The explanations of this frame near it are hypotheses of their
  // own, and the next keyframes weigh them.
  const auto& ap = params.association;
  const Hypothesis base = hypotheses.front();
  const core::RobotPose believed = base.ekf.robot_pose(0);
  // Searched around the belief moved onto the carpet, at least a grid cell
  // each way, so that the clipped area is never empty.
  OneFrameSearch search;
  const double cell = search.grid_mm;
  const core::RobotPose at(std::clamp(believed.x(), carpet.x_min + cell, carpet.x_max - cell),
                           std::clamp(believed.y(), carpet.y_min + cell, carpet.y_max - cell), believed.theta());
  const double reach = std::max(cell, 2.0 * ap.relocalize_sigma_mm);
  // Nobody stands off the carpet: in the goal, the search would otherwise
  // reach 1.5 m behind it, where the net's clutter found explanations.
  search.area = {std::max(carpet.x_min, at.x() - reach), std::min(carpet.x_max, at.x() + reach),
                 std::max(carpet.y_min, at.y() - reach), std::min(carpet.y_max, at.y() + reach)};
  search.heading_rad = at.theta();
  search.heading_half_range_rad = 2.0 * ap.relocalize_sigma_rad;
  for (const auto& found : poses_from_one_frame(params, field, d, view, search)) {
    if (hypotheses.size() >= ap.max_hypotheses) break;
    Hypothesis h = base;
    h.ekf.reset_robot(0, found.pose, 4.0 * found.covariance);
    hypotheses.push_back(std::move(h));
  }
}

}  // namespace slat::perception::localization

#include "slat/perception/localization/teammates.hpp"

#include "slat/core/angle.hpp"
#include "slat/perception/localization/initial_poses.hpp"
#include "slat/perception/localization/prediction.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>

namespace slat::perception::localization {

namespace {

constexpr std::uint32_t kRestartJump = 64;  // as net::TeamTracker: a sender that restarted

Eigen::Matrix3d matrix3(const std::array<double, 9>& a) {
  Eigen::Matrix3d m;
  m << a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8];
  return m;
}

}  // namespace

std::optional<TeammateBook::News> TeammateBook::news(const net::TeamMeasurement& m) const {
  const bool restart = seen_ && m.sequence + kRestartJump < sequence_;
  if (seen_ && !restart && (m.sequence <= sequence_ || m.stamp_ns <= stamp_)) return std::nullopt;
  std::uint32_t lost = pending_lost_;
  if (seen_ && !restart) lost += m.sequence - sequence_ - 1;
  const double since = seen_ && !restart ? core::to_seconds(m.stamp_ns - stamp_) : 0.0;
  return News{lost, since};
}

void TeammateBook::record(const net::TeamMeasurement& m, std::uint32_t pending_lost) {
  seen_ = true;
  sequence_ = m.sequence;
  stamp_ = m.stamp_ns;
  pending_lost_ = pending_lost;
}

int follow_teammate(std::vector<Hypothesis>& hypotheses, const net::TeamMeasurement& m, double since_previous_s,
                    std::uint32_t lost, const OdometryNoise& odometry, const TeammateParams& tm) {
  const Eigen::Matrix3d reported_cov = matrix3(m.pose_covariance);
  const core::RobotPose reported(m.pose_x_mm, m.pose_y_mm, m.pose_theta_rad);
  const bool confident = std::sqrt(std::max(reported_cov(0, 0), reported_cov(1, 1))) <= tm.max_reported_sigma_mm &&
                         reported_cov.determinant() > 0.0;
  const core::OdometryDelta delta(m.odom_dx_mm, m.odom_dy_mm, m.odom_dtheta_rad);
  int slot = -1;
  for (auto& h : hypotheses) {
    slot = h.slot_of(m.player);
    if (slot < 0) {
      if (!confident) continue;  // its measurements need its pose
      slot = h.ekf.add_robot(reported, reported_cov);
      h.players.push_back(m.player);
      continue;  // its first message anchors it; the measurements follow
    }
    h.ekf.predict_odometry(slot, delta, odometry_noise(odometry, delta, since_previous_s));
    if (lost > 0) {
      const double s = tm.lost_message_sigma_mm;
      h.ekf.add_robot_noise(slot, pose_covariance(s, s, tm.turn_sigma_rad_per_sqrt_s) * static_cast<double>(lost));
    }
    if (confident) {
      // Moved by a referee, or messages lost: our estimate of it no longer
      // holds, its own does.
      Eigen::Vector3d d = Eigen::Vector3d(reported.x(), reported.y(), reported.theta()) -
                          h.ekf.state().segment<3>(h.ekf.robot_index(slot));
      d[2] = core::normalize_angle(d[2]);
      const Eigen::Matrix3d S = h.ekf.robot_covariance(slot) + reported_cov;
      if (d.dot(S.ldlt().solve(d)) > tm.reanchor_mahalanobis) h.ekf.reset_robot(slot, reported, reported_cov);
    }
  }
  return slot;
}

void forget_teammate(std::vector<Hypothesis>& hypotheses, int player) {
  for (auto& h : hypotheses) {
    const int slot = h.slot_of(player);
    if (slot <= 0) continue;
    h.ekf.remove_robot(slot);
    h.players.erase(h.players.begin() + slot);
  }
}

}  // namespace slat::perception::localization

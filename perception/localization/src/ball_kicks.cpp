#include "slat/perception/localization/ball_kicks.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/pose2d.hpp"

#include <cmath>

namespace slat::perception::localization {

std::optional<BallKick> own_kick_of(const AugmentedEkf& ekf, const BallTracker& ball_tracker, core::Nanoseconds stamp,
                                    bool left_foot, const BallParams::OwnKick& kick) {
  const core::RobotPose own = ekf.robot_pose(0);
  const Eigen::Vector2d ball = ball_tracker.state().head<2>();
  const auto in_robot = own.inverse() * core::Point2<core::FieldFrame>(ball.x(), ball.y());
  const double foot_y = left_foot ? kick.foot_offset_mm : -kick.foot_offset_mm;
  if (in_robot.x < kick.ahead_min_mm || in_robot.x > kick.ahead_max_mm ||
      std::abs(in_robot.y - foot_y) > kick.across_mm) {
    return std::nullopt;  // the foot swung at nothing the estimate knows of
  }
  // Along the heading at the kick's speed; across it, the kick's spread
  // and the heading's own uncertainty.
  const Eigen::Vector2d along(std::cos(own.theta()), std::sin(own.theta()));
  const Eigen::Vector2d across(-along.y(), along.x());
  const double direction_var = std::pow(core::deg_to_rad(kick.direction_sigma_deg), 2) + ekf.robot_covariance(0)(2, 2);
  const double across_sigma2 = kick.speed_mm_s * kick.speed_mm_s * direction_var;
  BallKick k;
  k.stamp = stamp;
  k.velocity = kick.speed_mm_s * along;
  k.velocity_covariance = kick.speed_sigma_mm_s * kick.speed_sigma_mm_s * along * along.transpose() +
                          across_sigma2 * across * across.transpose();
  return k;
}

bool kicked_by(const AugmentedEkf& ekf, int slot, const BallTracker& ball_tracker, core::Nanoseconds kick_stamp,
               const BallParams::OwnKick& kick) {
  // Our ball lay where the teammate could reach it when it kicked (its pose
  // and our ball each within about three sigmas): else it kicked a ball we
  // do not know of, and setting ours rolling would only mislead. Where the
  // ball lay then, not now: by the time the message comes, we may have
  // seen it roll away from the teammate's feet already.
  const auto then = ball_tracker.position_at(kick_stamp);
  const Eigen::Vector2d ball = then ? then->first : Eigen::Vector2d(ball_tracker.state().head<2>());
  const Eigen::Matrix2d ball_P =
      then ? then->second : Eigen::Matrix2d(ball_tracker.covariance().topLeftCorner<2, 2>());
  const Eigen::Vector2d mate = ekf.robot_pose(slot).translation();
  const double spread = std::sqrt(ekf.robot_covariance(slot).topLeftCorner<2, 2>().trace() + ball_P.trace());
  return (ball - mate).norm() <= kick.ahead_max_mm + 3.0 * spread;
}

BallKick reported_kick(const net::TeamMeasurement& m) {
  BallKick kick;
  kick.stamp = m.kick_stamp_ns;
  kick.velocity = {m.kick_vx_mm_s, m.kick_vy_mm_s};
  const auto& c = m.kick_velocity_covariance;
  kick.velocity_covariance << c[0], c[1], c[1], c[2];
  return kick;
}

}  // namespace slat::perception::localization

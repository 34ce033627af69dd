#pragma once
// What the localizer's tests run: a walking robot in the synthetic world
// (synthetic.hpp) with its localizer, and the messages a teammate sends.
#include "synthetic.hpp"

#include "slat/perception/localization/localizer.hpp"
#include "slat/perception/team/team_message.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace slat::perception::localization::testing {

constexpr std::uint8_t kOwnJersey = 1;
constexpr std::uint8_t kOpponentJersey = 2;

/// A walking robot: the truth, what it perceives, and its filter.
struct Walk {
  SyntheticWorld world;
  LocalizationParams params;
  Localizer localizer;
  core::RobotPose truth;
  core::Nanoseconds stamp = kFrame;
  std::size_t frame = 0;
  bool head_scans = true;
  // The walk's systematic error: the truth moves by the odometry as this
  // corrects it (none by default).
  OdometryCalibration walk_error{Eigen::Vector4d::Zero(), Eigen::Matrix4d::Zero()};

  Walk(unsigned seed, const core::RobotPose& start, const LocalizationParams& p = {}, int player = 1)
      : world(seed, p), params(p), localizer(p, world.field(), player, kOwnJersey), truth(start) {}

  ViewCone view() const {
    ViewCone v = localizer.default_view();
    // The head turns left and right every 4 s, as a searching NAO's does.
    if (head_scans) v.centre_bearing_rad = 0.9 * std::sin(2.0 * core::kPi * static_cast<double>(frame) / 120.0);
    return v;
  }

  /// One frame: move by `motion` (robot frame) and predict; whether this
  /// is a keyframe (every `keyframe_every`-th frame), for tests that make
  /// its detections themselves.
  bool move(const core::OdometryDelta& motion, std::size_t keyframe_every = 3) {
    truth = truth * walk_error.corrected(motion);
    stamp += kFrame;
    ++frame;
    localizer.predict(stamp, world.odometry(motion, core::to_seconds(kFrame)));
    world.sway(core::to_seconds(kFrame), motion.x() != 0.0 || motion.y() != 0.0 || motion.theta() != 0.0);
    return frame % keyframe_every == 0;
  }

  /// One frame, and on keyframes an update with what the camera sees.
  void step(const core::OdometryDelta& motion, std::size_t keyframe_every = 3,
            const std::vector<SeenRobot>& robots = {}, std::optional<core::Point2<core::FieldFrame>> ball = {}) {
    if (!move(motion, keyframe_every)) return;
    const ViewCone v = view();
    localizer.update_keyframe(stamp, world.see(truth, v, robots, ball), v);
  }

  double position_error() const { return core::distance(truth.position(), localizer.best().ekf.robot_pose(0).position()); }
  double heading_error() const {
    return std::abs(core::angle_difference(truth.theta(), localizer.best().ekf.robot_pose(0).theta()));
  }
};

/// Walks a rounded rectangle through both halves.
inline core::OdometryDelta walk_motion(std::size_t frame) {
  const double speed = 200.0 / 30.0;                              // mm per frame
  const double turn = (frame / 150) % 2 == 1 ? 0.4 / 30.0 : 0.0;  // turns every other 5 s
  return {speed, 0.0, turn};
}

/// A teammate's message as slat-perception and slat-net build it.
inline net::TeamMeasurement teammate_message(SyntheticWorld& world, int player, std::uint32_t sequence,
                                             core::Nanoseconds stamp, const core::RobotPose& pose,
                                             const core::OdometryDelta& odometry,
                                             const std::vector<SeenRobot>& robots, const ViewCone& view) {
  const Detections d = world.see(pose, view, robots);
  net::TeamMeasurement m = team_message(d, stamp, odometry, 0.5);
  add_view(m, view);
  m.team = 1;
  m.player = player;
  m.sequence = sequence;
  m.pose_x_mm = pose.x() + world.gauss(30.0);
  m.pose_y_mm = pose.y() + world.gauss(30.0);
  m.pose_theta_rad = pose.theta() + world.gauss(0.02);
  m.pose_covariance = {900.0, 0, 0, 0, 900.0, 0, 0, 0, 4e-4};
  return m;
}

}  // namespace slat::perception::localization::testing

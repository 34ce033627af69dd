#pragma once
// What the planner and the roles see of the game, in the own team's field
// frame (x towards the opponent goal): the own pose, the teammates, the
// ball and the other robots, from localization's world model (the
// perception board's "world" entry). Plain data, so that tests build it by hand.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "slat/core/point.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/core/time.hpp"
#include "slat/perception/world_model.hpp"

namespace slat::behavior {

using FieldPoint = core::Point2<core::FieldFrame>;

struct TeammateOnField {
  int player = 0;
  core::RobotPose pose;
};

struct BallOnField {
  FieldPoint position;
  Eigen::Vector2d velocity_mm_s = Eigen::Vector2d::Zero();
  double age_s = 0;  // since the latest measurement (own or a teammate's)
};

struct TeamView {
  int own_player = 1;
  core::RobotPose own_pose;
  std::vector<TeammateOnField> teammates;  // those that were heard lately
  std::optional<BallOnField> ball;         // none: not seen lately
  std::vector<FieldPoint> other_robots;    // tracks: opponents and unknown robots

  /// Everyone a walking robot must go around: teammates and other robots.
  std::vector<FieldPoint> obstacles() const;
};

struct TeamViewParams {
  double teammate_silent_s = 10.0;  // a teammate not heard for this long is left out
  double ball_forgotten_s = 4.0;   // a ball not seen for this long is unknown
};

/// The view from a world model at `now` (own pose: the model's, else `fallback_pose`).
TeamView view_from(const perception::WorldModel& world, int own_player, const core::RobotPose& fallback_pose,
                   core::Nanoseconds now, const TeamViewParams& params = {});

}  // namespace slat::behavior

#pragma once
// The lines of a stack robot's run-folder logs, as JSON: what its keyframe
// gate decided with every value it computed (keyframes/robot_T_P.jsonl) and
// localization's world model (estimate/world_T_P.jsonl), in the sim's field
// frame (a team-2 robot localizes in its own team's frame, turned by pi).
#include <nlohmann/json.hpp>

#include "slat/perception/board.hpp"

namespace slat::sim {

/// A keyframe's detections, robot-relative mm: lines [ax, ay, bx, by],
/// landmarks [kind, x, y], robots [x, y, team], the ball [x, y].
nlohmann::json detections_record(const perception::Detections& d);

/// The own pose's covariance (x, y, theta; row major) in the sim's field
/// frame: turning by pi (flip -1) flips the signs of x and y, so of their
/// correlations with theta.
nlohmann::json own_covariance(const std::array<double, 9>& c, double flip);

/// One line of estimate/world_T_P.jsonl at time t_s (the frame's own time).
nlohmann::json world_record(const perception::WorldModel& w, double t_s, bool keyframe, double flip);

/// A pose of the robot's own team frame in the sim's field frame.
core::RobotPose to_sim_field(const core::RobotPose& p, double flip);

}  // namespace slat::sim

#pragma once
// The scripted role's view of a scenario file: this robot's start pose and
// script. (The simulator reads and checks the whole file; behavior only
// needs its own robot's part of it.)
#include <filesystem>
#include <optional>

#include "slat/behavior/script.hpp"
#include "slat/core/pose2d.hpp"

namespace slat::behavior {

struct ScriptedRobot {
  core::RobotPose start;
  Script script;
  bool plays_game = false;  // `control: game`: the game behavior, no script
};

/// The robot (team, player) of a scenario file; nullopt if it has none.
/// Bad files throw core::ConfigError naming file, line and key.
std::optional<ScriptedRobot> load_scripted_robot(const std::filesystem::path& scenario, int team,
                                                 int player);

/// A robot entry's `pose: [x_mm, y_mm, heading_deg]`.
core::RobotPose parse_pose(const core::ConfigNode& robot, std::string_view key = "pose");

}  // namespace slat::behavior

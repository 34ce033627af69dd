#include "slat/behavior/scenario_role.hpp"

#include "slat/core/angle.hpp"

namespace slat::behavior {

core::RobotPose parse_pose(const core::ConfigNode& robot, std::string_view key) {
  const auto p = robot.require<std::vector<double>>(key);
  if (p.size() != 3) robot.fail(key, "expected [x_mm, y_mm, heading_deg]");
  return {p[0], p[1], core::deg_to_rad(p[2])};
}

std::optional<ScriptedRobot> load_scripted_robot(const std::filesystem::path& scenario, int team,
                                                 int player) {
  const auto root = core::ConfigNode::load(scenario);
  for (const auto& robot : root.sequence("robots")) {
    if (robot.require<int>("team") != team || robot.require<int>("player") != player) continue;
    const bool plays_game = robot.get<std::string>("control", "scripted") == "game";
    return ScriptedRobot{parse_pose(robot), parse_script(robot), plays_game};
  }
  return std::nullopt;
}

}  // namespace slat::behavior

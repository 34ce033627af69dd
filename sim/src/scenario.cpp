#include "slat/sim/scenario.hpp"

#include <set>
#include <utility>

#include "slat/behavior/scenario_role.hpp"
#include "slat/core/config.hpp"

namespace slat::sim {

namespace {

using core::ConfigNode;

ErrorModel parse_error_model(const ConfigNode& n, ErrorModel e) {
  const auto fraction = core::in_closed(-0.5, 0.5);
  e.scale_forward = n.get<double>("scale_forward", e.scale_forward, fraction);
  e.scale_lateral = n.get<double>("scale_lateral", e.scale_lateral, fraction);
  e.scale_turn = n.get<double>("scale_turn", e.scale_turn, fraction);
  e.drift_rad_per_m = n.get<double>("drift_rad_per_m", e.drift_rad_per_m, core::in_closed(-1.0, 1.0));
  e.noise_translation = n.get<double>("noise_translation", e.noise_translation, core::in_closed(0.0, 1.0));
  e.noise_rotation = n.get<double>("noise_rotation", e.noise_rotation, core::in_closed(0.0, 1.0));
  e.slip_on_turn = n.get<double>("slip_on_turn", e.slip_on_turn, core::in_closed(0.0, 1.0));
  const auto angle = core::in_closed(0.0, 0.2);
  e.camera_tilt_sigma_rad = n.get<double>("camera_tilt_sigma_rad", e.camera_tilt_sigma_rad, angle);
  e.camera_yaw_sigma_rad = n.get<double>("camera_yaw_sigma_rad", e.camera_yaw_sigma_rad, angle);
  e.camera_error_correlation_s =
      n.get<double>("camera_error_correlation_s", e.camera_error_correlation_s, core::in_closed(0.01, 60.0));
  return e;
}

Eigen::Vector2d parse_vector2(const ConfigNode& n, std::string_view key) {
  const auto v = n.require<std::vector<double>>(key);
  if (v.size() != 2) n.fail(key, "expected [x, y]");
  return {v[0], v[1]};
}

BallScript parse_ball(const ConfigNode& n) {
  BallScript b;
  if (n.has("position")) {
    const auto p = parse_vector2(n, "position");
    b.start = {p.x(), p.y()};
  }
  if (n.has("velocity")) b.velocity_mm_s = parse_vector2(n, "velocity");
  b.friction_mm_s2 = n.get<double>("friction_mm_s2", b.friction_mm_s2, core::at_least(0.0));
  if (n.has("kicks")) {
    for (const auto& k : n.sequence("kicks")) {
      b.kicks.push_back({k.require<double>("at_s", core::at_least(0.0)), parse_vector2(k, "velocity")});
    }
  }
  b.kick_speed_mm_s = n.get<double>("kick_speed_mm_s", b.kick_speed_mm_s, core::in_closed(0.0, 10000.0));
  b.body_radius_mm = n.get<double>("body_radius_mm", b.body_radius_mm, core::in_closed(0.0, 300.0));
  return b;
}

bool inside(const core::FieldModel& field, const core::Point2<core::FieldFrame>& p) {
  const auto carpet = field.carpet_area();
  return carpet.contains(p);
}

ScenarioRobot parse_robot(const ConfigNode& n, const core::FieldModel& field,
                          const ErrorModel& scenario_error) {
  ScenarioRobot r;
  r.error = scenario_error;
  if (auto e = n.optional_child("error_model")) r.error = parse_error_model(*e, scenario_error);
  r.team = n.require<int>("team", core::in_closed(1, 2));
  r.player = n.require<int>("player", core::in_closed(1, kMaxRobotsPerTeam));
  r.start = behavior::parse_pose(n);
  if (!inside(field, r.start.position())) n.fail("pose", "start position lies outside the carpet");
  const auto control = n.get<std::string>("control", "scripted", core::one_of({"stack", "game", "scripted"}));
  r.stack = control != "scripted";
  r.plays_game = control == "game";
  r.script = behavior::parse_script(n);
  if (r.plays_game && !r.script.waypoints.empty()) n.fail("script", "a robot with control: game has no script");
  for (const auto& w : r.script.waypoints) {
    if (w.kind == behavior::Waypoint::Kind::go_to && !inside(field, w.position)) {
      n.fail("script", "a go_to target lies outside the carpet");
    }
  }
  if (n.has("teleports")) {
    for (const auto& t : n.sequence("teleports")) {
      Teleport teleport{t.require<double>("at_s", core::at_least(0.0)), behavior::parse_pose(t)};
      if (!inside(field, teleport.pose.position())) t.fail("pose", "lies outside the carpet");
      if (!r.teleports.empty() && teleport.at_s < r.teleports.back().at_s) t.fail("at_s", "teleports must be in time order");
      r.teleports.push_back(teleport);
    }
  }
  return r;
}

}  // namespace

std::vector<const ScenarioRobot*> Scenario::stack_robots() const {
  std::vector<const ScenarioRobot*> out;
  for (const auto& r : robots) {
    if (r.stack) out.push_back(&r);
  }
  return out;
}

Scenario load_scenario(const std::filesystem::path& file, const core::FieldModel& field) {
  const auto root = ConfigNode::load(file);
  Scenario s;
  s.file = file;
  s.name = root.get<std::string>("name", file.stem().string());
  s.duration_s = root.get<double>("duration_s", s.duration_s, core::in_closed(0.1, 3600.0));
  s.seed = root.get<std::uint64_t>("seed", s.seed);
  s.camera_rate_hz = root.get<double>("camera_rate_hz", s.camera_rate_hz, core::in_closed(1.0, 60.0));
  s.lower_camera = root.get<bool>("lower_camera", s.lower_camera);
  if (auto e = root.optional_child("error_model")) s.error = parse_error_model(*e, ErrorModel{});
  if (auto b = root.optional_child("ball")) s.ball = parse_ball(*b);
  if (auto g = root.optional_child("game")) s.game = parse_game_script(*g);
  std::set<std::pair<int, int>> ids;
  for (const auto& n : root.sequence("robots")) {
    auto robot = parse_robot(n, field, s.error);
    if (!ids.emplace(robot.team, robot.player).second) {
      n.fail("player", "robot " + std::to_string(robot.team) + "." + std::to_string(robot.player) +
                           " appears twice");
    }
    s.robots.push_back(std::move(robot));
  }
  if (s.robots.empty()) root.fail("robots", "a scenario needs at least one robot");
  root.check_no_unknown_keys();
  return s;
}

}  // namespace slat::sim

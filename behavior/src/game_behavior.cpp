#include "slat/behavior/game_behavior.hpp"

#include "slat/behavior/scenario_role.hpp"
#include "slat/core/angle.hpp"
#include "slat/core/config.hpp"

namespace slat::behavior {

namespace {

BehaviorOutput stand(const TeamView& view, std::string_view state) {
  BehaviorOutput out;
  out.role = "none";
  out.state = std::string(state);
  out.target = view.own_pose;
  return out;
}

std::vector<core::RobotPose> read_positions(const core::ConfigNode& n, std::string_view key,
                                            const core::FieldDimensions& field) {
  std::vector<core::RobotPose> poses;
  for (const auto& entry : n.sequence(key)) {
    const auto p = entry.as<std::vector<double>>();
    if (p.size() != 3) entry.fail("expected [x_mm, y_mm, heading_deg]");
    if (p[0] > 0 || std::abs(p[0]) > field.length / 2 || std::abs(p[1]) > field.width / 2) {
      entry.fail("a ready position must lie in the own half (x <= 0), on the field");
    }
    poses.emplace_back(p[0], p[1], core::deg_to_rad(p[2]));
  }
  if (poses.empty()) n.fail(key, "needs a position per player");
  return poses;
}

}  // namespace

GameParams load_game_params(const std::filesystem::path& config_dir, const core::FieldDimensions& field) {
  const auto root = core::ConfigNode::load(config_dir / "behavior.yaml");
  GameParams p;
  const auto positive = core::positive<double>();
  root.read_section("roles", p.roles, [&](const core::ConfigNode& n, RoleParams& r) {
    r.walk_speed_mm_s = n.get<double>("walk_speed_mm_s", r.walk_speed_mm_s, positive);
    r.turn_speed_rad_s = n.get<double>("turn_speed_rad_s", r.turn_speed_rad_s, positive);
    r.striker_bonus_s = n.get<double>("striker_bonus_s", r.striker_bonus_s, core::at_least(0.0));
  });
  root.read_section("striker", p.striker, [&](const core::ConfigNode& n, StrikerParams& s) {
    s.behind_ball_mm = n.get<double>("behind_ball_mm", s.behind_ball_mm, positive);
    s.foot_offset_mm = n.get<double>("foot_offset_mm", s.foot_offset_mm, core::at_least(0.0));
    s.align_within_mm = n.get<double>("align_within_mm", s.align_within_mm, positive);
    s.align_speed_mm_s = n.get<double>("align_speed_mm_s", s.align_speed_mm_s, positive);
    s.kick_along_mm = n.get<double>("kick_along_mm", s.kick_along_mm, positive);
    s.kick_across_mm = n.get<double>("kick_across_mm", s.kick_across_mm, positive);
    s.kick_rad = core::deg_to_rad(n.get<double>("kick_deg", core::rad_to_deg(s.kick_rad), positive));
    s.go_around_mm = n.get<double>("go_around_mm", s.go_around_mm, positive);
    s.kick_timeout_s = n.get<double>("kick_timeout_s", s.kick_timeout_s, positive);
    s.wait_inside_mm = n.get<double>("wait_inside_mm", s.wait_inside_mm,
                                     core::in_closed(0.0, std::min(field.length, field.width) / 2 - 100));
  });
  root.read_section("walk", p.walk, [&](const core::ConfigNode& n, WalkToParams& w) {
    w.max_speed_mm_s = n.get<double>("max_speed_mm_s", w.max_speed_mm_s, positive);
    w.max_omega_rad_s = n.get<double>("max_omega_rad_s", w.max_omega_rad_s, positive);
    w.arrive_mm = n.get<double>("arrive_mm", w.arrive_mm, positive);
    w.arrive_rad = core::deg_to_rad(n.get<double>("arrive_deg", core::rad_to_deg(w.arrive_rad), positive));
    w.avoid_radius_mm = n.get<double>("avoid_radius_mm", w.avoid_radius_mm, core::at_least(0.0));
    w.avoid_gain = n.get<double>("avoid_gain", w.avoid_gain, core::at_least(0.0));
  });
  root.read_section("team_view", p.view, [&](const core::ConfigNode& n, TeamViewParams& v) {
    v.teammate_silent_s = n.get<double>("teammate_silent_s", v.teammate_silent_s, positive);
    v.ball_forgotten_s = n.get<double>("ball_forgotten_s", v.ball_forgotten_s, positive);
  });
  const auto ready = root.child("ready_positions");
  p.ready_own_kickoff = read_positions(ready, "own_kickoff", field);
  p.ready_their_kickoff = read_positions(ready, "their_kickoff", field);
  root.check_no_unknown_keys();
  return p;
}

GameBehavior::GameBehavior(core::FieldDimensions field, GameParams params)
    : field_(field), params_(std::move(params)), striker_(field, params_.striker, params_.walk) {}

core::RobotPose GameBehavior::ready_pose(int player, bool own_kickoff) const {
  const auto& poses = own_kickoff ? params_.ready_own_kickoff : params_.ready_their_kickoff;
  const auto i = static_cast<std::size_t>(std::max(player, 1) - 1);
  return poses[std::min(i, poses.size() - 1)];
}

BehaviorOutput GameBehavior::step(const GameSituation& game, const TeamView& view, motion::Action action,
                                  double time_s) {
  if (game.penalised) {
    striker_.reset();
    return stand(view, "penalised");
  }
  switch (game.phase) {
    case net::GameState::initial:
    case net::GameState::finished:
    case net::GameState::standby:
      striker_.reset();
      return stand(view, net::to_string(game.phase));
    case net::GameState::set: {
      striker_.reset();
      auto out = stand(view, "set");
      out.request = with_head_on_ball(out.request, view);
      return out;
    }
    case net::GameState::ready: {
      const auto target = ready_pose(view.own_player, game.own_kickoff);
      BehaviorOutput out;
      out.role = "none";
      out.target = target;
      const auto obstacles = view.obstacles();
      out.request = with_head_on_ball(walk_to(view.own_pose, target, obstacles, params_.walk), view);
      out.state = out.request.mode == motion::MotionMode::stand ? "ready_position" : "walk_to_ready";
      return out;
    }
    case net::GameState::playing: return play(game, view, action, time_s);
  }
  return stand(view, "?");
}

BehaviorOutput GameBehavior::play(const GameSituation& game, const TeamView& view, motion::Action action,
                                  double time_s) {
  const auto roles = assign_roles(view, game, current_striker_, params_.roles);
  current_striker_.reset();
  for (const auto& [player, role] : roles) {
    if (role == Role::striker) current_striker_ = player;
  }
  const Role role = roles.at(view.own_player);
  if (role != Role::striker) striker_.reset();
  Intent intent;
  switch (role) {
    case Role::striker:
      if (game.set_play != 0 && !game.set_play_ours) {
        striker_.reset();
        intent = wait_for_set_play(view, field_, params_.walk);
      } else {
        intent = striker_.step(view, action, time_s);
      }
      break;
    case Role::keeper: intent = keep_goal(view, field_, params_.walk); break;
    case Role::defender: intent = defend(view, field_, params_.walk); break;
    case Role::supporter: intent = support(view, field_, params_.walk); break;
  }
  return {intent.request, to_string(role), intent.state, intent.target};
}

}  // namespace slat::behavior

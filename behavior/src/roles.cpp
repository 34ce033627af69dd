#include "slat/behavior/roles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "slat/core/angle.hpp"

namespace slat::behavior {

const char* to_string(Role role) {
  switch (role) {
    case Role::keeper: return "keeper";
    case Role::defender: return "defender";
    case Role::supporter: return "supporter";
    case Role::striker: return "striker";
  }
  return "?";
}

double time_to_ball(const core::RobotPose& pose, const FieldPoint& ball, const RoleParams& p) {
  const Eigen::Vector2d to_ball = ball - pose.position();
  const double turn = std::abs(core::angle_difference(std::atan2(to_ball.y(), to_ball.x()), pose.theta()));
  return to_ball.norm() / p.walk_speed_mm_s + turn / p.turn_speed_rad_s;
}

std::map<int, Role> assign_roles(const TeamView& view, const GameSituation& game, std::optional<int> current_striker,
                                 const RoleParams& p) {
  std::vector<TeammateOnField> players{{view.own_player, view.own_pose}};
  for (const auto& t : view.teammates) players.push_back(t);
  std::erase_if(players, [&](const TeammateOnField& t) {
    return t.player != view.own_player && t.player >= 0 &&
           static_cast<std::size_t>(t.player) < game.penalised_players.size() &&
           game.penalised_players[static_cast<std::size_t>(t.player)];
  });
  std::sort(players.begin(), players.end(), [](const auto& a, const auto& b) { return a.player < b.player; });

  std::map<int, Role> roles;
  std::vector<TeammateOnField> field_players;
  for (const auto& t : players) {
    if (t.player == game.goalkeeper) {
      roles[t.player] = Role::keeper;
    } else {
      field_players.push_back(t);
    }
  }
  if (field_players.empty()) return roles;

  // The striker: fastest to the ball; without a ball, the current one stays,
  // else the field player nearest the centre spot.
  const TeammateOnField* striker = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : field_players) {
    double cost = 0;
    if (view.ball) {
      cost = time_to_ball(t.pose, view.ball->position, p);
      if (current_striker == t.player) cost -= p.striker_bonus_s;
    } else {
      cost = current_striker == t.player ? -1.0 : t.pose.position().norm();
    }
    if (cost < best) {  // ties go to the lower player number (sorted)
      best = cost;
      striker = &t;
    }
  }
  roles[striker->player] = Role::striker;

  const TeammateOnField* defender = nullptr;
  for (const auto& t : field_players) {
    if (&t == striker) continue;
    if (!defender || t.pose.x() < defender->pose.x()) defender = &t;
  }
  for (const auto& t : field_players) {
    if (&t == striker) continue;
    roles[t.player] = &t == defender ? Role::defender : Role::supporter;
  }
  return roles;
}

}  // namespace slat::behavior

#include "slat/behavior/team_view.hpp"

namespace slat::behavior {

std::vector<FieldPoint> TeamView::obstacles() const {
  std::vector<FieldPoint> out = other_robots;
  for (const auto& t : teammates) out.push_back(t.pose.position());
  return out;
}

TeamView view_from(const perception::WorldModel& world, int own_player, const core::RobotPose& fallback_pose,
                   core::Nanoseconds now, const TeamViewParams& params) {
  TeamView v;
  v.own_player = own_player;
  v.own_pose = world.own.valid ? world.own.pose : fallback_pose;
  for (const auto& t : world.teammates) {
    if (!t.valid || t.player == own_player) continue;
    if (core::to_seconds(now - t.last_message_ns) > params.teammate_silent_s) continue;
    v.teammates.push_back({t.player, t.pose});
  }
  if (world.ball.valid) {
    const double age = core::to_seconds(now - world.ball.last_seen_ns);
    if (age <= params.ball_forgotten_s) {
      v.ball = BallOnField{world.ball.position, {world.ball.vx, world.ball.vy}, age};
    }
  }
  const auto tracks = std::min<std::size_t>(world.track_count, world.tracks.size());
  for (std::size_t i = 0; i < tracks; ++i) v.other_robots.push_back(world.tracks[i].position);
  return v;
}

}  // namespace slat::behavior

#include "slat/sim/world.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"

namespace slat::sim {

namespace {

std::uint64_t robot_seed(std::uint64_t seed, const ScenarioRobot& r) {
  // Distinct, reproducible streams per robot.
  return seed * 1000003u + static_cast<std::uint64_t>(r.team * 100 + r.player);
}

}  // namespace

World::World(const Scenario& scenario, const core::FieldModel& field)
    : scenario_(scenario), field_(field) {
  for (const auto& config : scenario.robots) {
    SimRobot r;
    r.config = config;
    r.pose = config.start;
    r.rng.seed(robot_seed(scenario.seed, config));
    r.camera_rng.seed(robot_seed(scenario.seed, config) ^ 0x9e3779b97f4a7c15ull);
    if (!config.stack) {
      r.follower.emplace(config.script);
      r.body.head_yaw = config.script.head.yaw;
      r.body.head_pitch = config.script.head.pitch;
    }
    robots_.push_back(std::move(r));
  }
  ball_.position = scenario.ball.start;
  ball_.velocity_mm_s = scenario.ball.velocity_mm_s;
}

core::OdometryDelta World::true_motion(const motion::WalkVelocity& v, double dt_s,
                                       const ErrorModel& e, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  double dx = v.vx_mm_s * dt_s * (1 + e.scale_forward);
  double dy = v.vy_mm_s * dt_s * (1 + e.scale_lateral);
  const double turn = v.omega_rad_s * dt_s;
  const double step_length = std::hypot(dx, dy);
  dx += e.noise_translation * step_length * normal(rng);
  dy += e.noise_translation * step_length * normal(rng);
  double dtheta = turn * (1 + e.scale_turn) + e.drift_rad_per_m * step_length * 1e-3;
  dtheta += (e.noise_rotation + e.slip_on_turn) * std::abs(turn) * normal(rng);
  return {dx, dy, dtheta};
}

void World::drift_camera_error(CameraError& camera, double dt_s, bool walking, const ErrorModel& e,
                               std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const double keep = std::exp(-dt_s / e.camera_error_correlation_s);
  // Standing, the sway settles: the error decays without new draws.
  const double fresh = walking ? std::sqrt(1.0 - keep * keep) : 0.0;
  camera.torso_roll = keep * camera.torso_roll + fresh * e.camera_tilt_sigma_rad * normal(rng);
  camera.torso_pitch = keep * camera.torso_pitch + fresh * e.camera_tilt_sigma_rad * normal(rng);
  camera.head_yaw = keep * camera.head_yaw + fresh * e.camera_yaw_sigma_rad * normal(rng);
}

void World::keep_on_carpet(core::RobotPose& pose) const {
  const auto carpet = field_.carpet_area();
  const double margin = 150;  // a robot's half width
  const double x = std::clamp(pose.x(), carpet.x_min + margin, carpet.x_max - margin);
  const double y = std::clamp(pose.y(), carpet.y_min + margin, carpet.y_max - margin);
  pose = core::RobotPose(x, y, pose.theta());
}

void World::step_stack_robot(SimRobot& r, const std::optional<motion::MotionState>& state,
                             double dt_s) {
  if (!state) return;
  r.velocity = {state->vx_mm_s, state->vy_mm_s, state->omega_rad_s};
  r.action = static_cast<motion::Action>(state->action);
  r.previous_action_elapsed_s = r.action_elapsed_s;
  r.action_elapsed_s = state->action_elapsed_s;
  r.action_contact_s = state->action_contact_s;
  const auto& s = state->sample;
  r.body = {s.head_yaw, s.head_pitch, s.torso_height_mm, s.torso_roll, s.torso_pitch, s.stamp_ns};
  drift_camera_error(r.camera_error, dt_s, !r.velocity.is_zero(), r.config.error, r.camera_rng);
  if (r.velocity.is_zero()) return;
  r.pose = r.pose * true_motion(r.velocity, dt_s, r.config.error, r.rng);
  keep_on_carpet(r.pose);
}

void World::step_scripted_robot(SimRobot& r, double dt_s) {
  r.last_request = r.follower->step(r.pose, time_s_);
  r.velocity = r.walk.step(r.last_request, dt_s);
  const double dtheta = r.velocity.omega_rad_s * dt_s;
  r.pose = r.pose * core::OdometryDelta(r.velocity.vx_mm_s * dt_s, r.velocity.vy_mm_s * dt_s, dtheta);
  keep_on_carpet(r.pose);
  motion::MotionSample sample;
  r.walk.fill_body(r.last_request, time_s_, sample);
  r.body = {sample.head_yaw, sample.head_pitch, sample.torso_height_mm, sample.torso_roll,
            sample.torso_pitch, 0};
}

void World::kick_if_swinging(SimRobot& r) {
  const bool left = r.action == motion::Action::kick_left;
  if (!left && r.action != motion::Action::kick_right) return;
  const double contact = r.action_contact_s;
  if (contact <= 0 || !(r.previous_action_elapsed_s < contact && r.action_elapsed_s >= contact)) return;
  // The swinging foot reaches a ball in front of it: 100-280 mm ahead of
  // the robot's centre, within 90 mm of the foot's line (feet 50 mm off
  // the middle).
  const auto in_robot = r.pose.inverse() * core::Point2<core::FieldFrame>(ball_.position);
  const double foot_y = left ? 50.0 : -50.0;
  if (in_robot.x < 100 || in_robot.x > 280 || std::abs(in_robot.y - foot_y) > 90) return;
  std::normal_distribution<double> normal(0.0, 1.0);
  const double direction = r.pose.theta() + core::deg_to_rad(4.0) * normal(r.rng);
  const double speed = scenario_.ball.kick_speed_mm_s * (1 + 0.08 * normal(r.rng));
  ball_.velocity_mm_s = speed * Eigen::Vector2d(std::cos(direction), std::sin(direction));
}

void World::push_ball(const SimRobot& r) {
  // A walking body shoves the ball out of its way along the line from its
  // centre, at its own speed.
  const double reach = scenario_.ball.body_radius_mm + field_.dimensions().ball_diameter / 2;
  const Eigen::Vector2d centre(r.pose.x(), r.pose.y());
  const Eigen::Vector2d ball(ball_.position.x, ball_.position.y);
  const Eigen::Vector2d away = ball - centre;
  const double distance = away.norm();
  if (distance >= reach || distance < 1e-6) return;
  const Eigen::Vector2d out = away / distance;
  const auto v = r.velocity;
  const double c = std::cos(r.pose.theta()), s = std::sin(r.pose.theta());
  const Eigen::Vector2d body_velocity(c * v.vx_mm_s - s * v.vy_mm_s, s * v.vx_mm_s + c * v.vy_mm_s);
  const double pushing = std::max(0.0, body_velocity.dot(out));
  const Eigen::Vector2d placed = centre + out * reach;
  ball_.position = {placed.x(), placed.y()};
  if (ball_.velocity_mm_s.dot(out) < pushing) ball_.velocity_mm_s += (pushing - ball_.velocity_mm_s.dot(out)) * out;
}

void World::carry_if_due(SimRobot& r) const {
  const auto& teleports = r.config.teleports;
  while (r.next_teleport < teleports.size() && teleports[r.next_teleport].at_s <= time_s_ + 1e-9) {
    r.pose = teleports[r.next_teleport++].pose;
  }
}

void World::step_ball(double dt_s) {
  const auto& script = scenario_.ball;
  while (next_kick_ < script.kicks.size() && script.kicks[next_kick_].at_s <= time_s_) {
    ball_.velocity_mm_s = script.kicks[next_kick_++].velocity_mm_s;
  }
  for (auto& r : robots_) {
    if (!r.config.stack) continue;
    kick_if_swinging(r);
    push_ball(r);
  }
  const double speed = ball_.velocity_mm_s.norm();
  if (speed > 0) {
    const double slowed = std::max(0.0, speed - script.friction_mm_s2 * dt_s);
    ball_.velocity_mm_s *= slowed / speed;
  }
  ball_.position = ball_.position + ball_.velocity_mm_s * dt_s;
  // The carpet's edge (boards around an SPL field) stops it with a bounce.
  const auto carpet = field_.carpet_area();
  const double r = field_.dimensions().ball_diameter / 2;
  auto bounce = [](double& p, double& v, double lo, double hi) {
    if (p < lo) { p = lo; v = -0.5 * v; }
    if (p > hi) { p = hi; v = -0.5 * v; }
  };
  double x = ball_.position.x, y = ball_.position.y;
  bounce(x, ball_.velocity_mm_s.x(), carpet.x_min + r, carpet.x_max - r);
  bounce(y, ball_.velocity_mm_s.y(), carpet.y_min + r, carpet.y_max - r);
  ball_.position = {x, y};
  replace_ball_if_out_long(dt_s);
}

void World::replace_ball_if_out_long(double dt_s) {
  const auto& game = scenario_.game;
  if (!game.enabled()) return;
  // The referee puts the ball back in PLAYING only: outside it the robots
  // do not play it.
  const bool playing = game_at(game, time_s_, 0).state == net::GameState::playing;
  const bool out = field_.dimensions().ball_place(ball_.position) != core::BallPlace::in_play;
  if (!playing || !out) {
    ball_out_for_s_ = 0;
    return;
  }
  ball_out_for_s_ += dt_s;
  if (ball_out_for_s_ + 1e-9 < game.ball_out_replaced_after_s) return;
  const auto to = replaced_ball(ball_.position, field_.dimensions());
  ball_placements_.push_back({time_s_, ball_.position, to});
  ball_ = {to, Eigen::Vector2d::Zero()};
  ball_out_for_s_ = 0;
}

core::Point2<core::FieldFrame> World::replaced_ball(const core::Point2<core::FieldFrame>& ball,
                                                    const core::FieldDimensions& field) {
  constexpr double kPlacedInsideMm = 500;
  const auto place = field.ball_place(ball);
  if (place == core::BallPlace::in_play) return ball;
  if (place == core::BallPlace::goal) return {0.0, 0.0};
  return field.inside_lines(ball, kPlacedInsideMm);
}

}  // namespace slat::sim

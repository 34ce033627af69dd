#include "slat/sim/world.hpp"

#include <algorithm>
#include <cmath>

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
  const auto& s = state->sample;
  r.body = {s.head_yaw, s.head_pitch, s.torso_height_mm, s.torso_roll, s.torso_pitch, s.stamp_ns};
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
}

}  // namespace slat::sim

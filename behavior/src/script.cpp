#include "slat/behavior/script.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"

namespace slat::behavior {

namespace {

using core::deg_to_rad;

Waypoint parse_go_to(const core::ConfigNode& step) {
  Waypoint w;
  w.kind = Waypoint::Kind::go_to;
  const auto target = step.require<std::vector<double>>("go_to");
  if (target.size() != 2 && target.size() != 3) {
    step.fail("go_to", "expected [x, y] or [x, y, heading_deg] in mm and degrees");
  }
  w.position = {target[0], target[1]};
  if (target.size() == 3) w.heading = core::normalize_angle(deg_to_rad(target[2]));
  w.speed_mm_s = step.get<double>("speed", 200.0, core::in_closed(1.0, 400.0));
  w.omni = step.get<bool>("omni", false);
  return w;
}

Waypoint parse_step(const core::ConfigNode& step) {
  if (step.has("go_to")) return parse_go_to(step);
  Waypoint w;
  if (step.has("pause")) {
    w.kind = Waypoint::Kind::pause;
    w.duration_s = step.require<double>("pause", core::at_least(0.0));
  } else if (step.has("turn_to")) {
    w.kind = Waypoint::Kind::turn_to;
    w.heading = core::normalize_angle(deg_to_rad(step.require<double>("turn_to")));
  } else {
    step.fail("expected one of go_to, pause, turn_to");
  }
  return w;
}

HeadScript parse_head(const core::ConfigNode& head) {
  HeadScript h;
  const auto mode = head.get<std::string>("mode", "fixed", core::one_of({"fixed", "scan"}));
  h.mode = mode == "scan" ? motion::HeadMode::scan : motion::HeadMode::fixed;
  h.yaw = deg_to_rad(head.get<double>("yaw_deg", 0.0, core::in_closed(-119.5, 119.5)));
  h.pitch = deg_to_rad(head.get<double>("pitch_deg", 0.0, core::in_closed(-38.5, 29.5)));
  h.scan_amplitude = deg_to_rad(head.get<double>("amplitude_deg", 0.0, core::in_closed(0.0, 119.5)));
  h.scan_period_s = head.get<double>("period_s", 4.0, core::greater_than(0.5));
  return h;
}

}  // namespace

Script parse_script(const core::ConfigNode& robot) {
  Script script;
  if (robot.has("script")) {
    for (const auto& step : robot.sequence("script")) script.waypoints.push_back(parse_step(step));
  }
  script.loop = robot.get<bool>("loop", false);
  if (auto head = robot.optional_child("head")) script.head = parse_head(*head);
  return script;
}

ScriptFollower::ScriptFollower(Script script, FollowerParams params)
    : script_(std::move(script)), params_(params) {}

const char* ScriptFollower::state_name() const {
  if (finished()) return "finished";
  switch (script_.waypoints[index_].kind) {
    case Waypoint::Kind::go_to: return "go_to";
    case Waypoint::Kind::pause: return "pause";
    case Waypoint::Kind::turn_to: return "turn_to";
  }
  return "?";
}

core::RobotPose ScriptFollower::target(const core::RobotPose& pose) const {
  if (finished()) return pose;
  const auto& w = script_.waypoints[index_];
  switch (w.kind) {
    case Waypoint::Kind::go_to: return {w.position, w.heading.value_or(pose.theta())};
    case Waypoint::Kind::turn_to: return {pose.position(), *w.heading};
    case Waypoint::Kind::pause: break;
  }
  return pose;
}

void ScriptFollower::advance(double time_s) {
  pause_started_s_.reset();
  ++index_;
  if (finished() && script_.loop && !script_.waypoints.empty()) index_ = 0;
  (void)time_s;
}

motion::MotionRequest ScriptFollower::with_head(motion::MotionRequest r) const {
  r.head_mode = script_.head.mode;
  r.head_yaw = script_.head.yaw;
  r.head_pitch = script_.head.pitch;
  r.scan_amplitude = script_.head.scan_amplitude;
  r.scan_period_s = script_.head.scan_period_s;
  return r;
}

motion::MotionRequest ScriptFollower::turn_towards(double heading,
                                                   const core::RobotPose& pose) const {
  motion::MotionRequest r;
  r.mode = motion::MotionMode::walk;
  r.omega_rad_s = params_.turn_gain * core::angle_difference(heading, pose.theta());
  return r;
}

motion::MotionRequest ScriptFollower::walk_towards(const Waypoint& w, const core::RobotPose& pose) {
  const auto to_target = pose.inverse() * w.position;  // robot-relative
  const double distance = to_target.norm();
  const double speed = w.speed_mm_s * std::min(1.0, distance / params_.slow_down_mm + 0.2);
  motion::MotionRequest r;
  r.mode = motion::MotionMode::walk;
  if (w.omni) {
    // Keep the heading (or turn to the final one) and walk in any direction.
    const double scale = speed / std::max(distance, 1.0);
    r.vx_mm_s = to_target.x * scale;
    r.vy_mm_s = to_target.y * scale;
    r.omega_rad_s = params_.turn_gain *
                    core::angle_difference(w.heading.value_or(pose.theta()), pose.theta());
    return r;
  }
  const double bearing = to_target.angle();
  r.omega_rad_s = params_.turn_gain * bearing;
  if (std::abs(bearing) < params_.walk_while_turning_rad) {
    r.vx_mm_s = speed * std::cos(bearing);
    r.vy_mm_s = speed * std::sin(bearing) * 0.5;
  }
  return r;
}

motion::MotionRequest ScriptFollower::step(const core::RobotPose& pose, double time_s) {
  // Finish as many waypoints as are already reached in this one step.
  for (std::size_t guard = 0; guard <= script_.waypoints.size() && !finished(); ++guard) {
    const auto& w = script_.waypoints[index_];
    switch (w.kind) {
      case Waypoint::Kind::pause:
        if (!pause_started_s_) pause_started_s_ = time_s;
        if (time_s - *pause_started_s_ < w.duration_s) return with_head({});
        advance(time_s);
        continue;
      case Waypoint::Kind::turn_to:
        if (std::abs(core::angle_difference(*w.heading, pose.theta())) > params_.arrive_rad) {
          return with_head(turn_towards(*w.heading, pose));
        }
        advance(time_s);
        continue;
      case Waypoint::Kind::go_to: {
        if (core::distance(pose.position(), w.position) > params_.arrive_mm) {
          return with_head(walk_towards(w, pose));
        }
        if (w.heading &&
            std::abs(core::angle_difference(*w.heading, pose.theta())) > params_.arrive_rad) {
          return with_head(turn_towards(*w.heading, pose));
        }
        advance(time_s);
        continue;
      }
    }
  }
  return with_head({});
}

}  // namespace slat::behavior

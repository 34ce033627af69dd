#include "slat/behavior/role_behaviors.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"

namespace slat::behavior {

namespace {

Eigen::Vector2d vec(const FieldPoint& p) { return {p.x, p.y}; }
FieldPoint point(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
double heading_of(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

/// A pose at `at` that faces `look`.
core::RobotPose facing(const Eigen::Vector2d& at, const Eigen::Vector2d& look) {
  return {point(at), heading_of(look - at)};
}

Intent walk_intent(const TeamView& view, const core::RobotPose& target, const WalkToParams& walk, const char* state,
                   std::vector<FieldPoint> obstacles) {
  Intent i;
  i.target = target;
  i.state = state;
  i.request = with_head_on_ball(walk_to(view.own_pose, target, obstacles, walk), view);
  return i;
}

/// A positioning role's state: "return" while far from its place.
const char* positioning(const TeamView& view, const core::RobotPose& target, const char* near_state) {
  return (target.position() - view.own_pose.position()).norm() > kReturnBeyondMm ? "return" : near_state;
}

/// Inside the field lines by margin_mm.
Eigen::Vector2d on_field(const Eigen::Vector2d& p, const core::FieldDimensions& f, double margin_mm) {
  return vec(f.inside_lines(point(p), margin_mm));
}

}  // namespace

const char* to_string(Striker::State state) {
  switch (state) {
    case Striker::State::search: return "search_ball";
    case Striker::State::go_to_ball: return "go_to_ball";
    case Striker::State::align: return "align";
    case Striker::State::kick: return "kick";
    case Striker::State::wait_ball_out: return "wait_ball_out";
  }
  return "?";
}

motion::MotionRequest with_head_on_ball(motion::MotionRequest request, const TeamView& view) {
  if (view.ball) {
    const auto ball = view.own_pose.inverse() * view.ball->position;
    request.head_mode = motion::HeadMode::look_at;
    request.look_at_x_mm = std::max(ball.x, 200.0);  // a ball at the feet: look down in front of them
    request.look_at_y_mm = ball.y;
    request.look_at_z_mm = 0;
  } else {
    request.head_mode = motion::HeadMode::scan;
    request.head_pitch = core::deg_to_rad(15);
    request.scan_amplitude = core::deg_to_rad(60);
    request.scan_period_s = 4;
  }
  return request;
}

Intent Striker::step(const TeamView& view, motion::Action action, double time_s) {
  if (state_ == State::kick) {
    const bool kicking = action == motion::Action::kick_left || action == motion::Action::kick_right;
    if (kicking) kick_started_ = true;
    const bool done = kick_started_ && !kicking;
    const bool gave_up = !kick_started_ && time_s - kick_asked_s_ > params_.kick_timeout_s;
    if (!done && !gave_up) {
      Intent i;
      i.target = view.own_pose;
      i.state = "kick";
      // Ask until it plays, then stand (a kick still asked for plays again).
      if (!kick_started_) i.request.mode = left_foot_ ? motion::MotionMode::kick_left : motion::MotionMode::kick_right;
      i.request = with_head_on_ball(i.request, view);
      return i;
    }
    state_ = State::go_to_ball;
    kick_started_ = false;
  }
  if (!view.ball) {
    state_ = State::search;
    return search(view);
  }
  // Back in play only once it is inside by a margin: a ball resting at the
  // line, estimated a little in and out, does not toggle the approach.
  constexpr double kBackInPlayMm = 50;
  const double margin = state_ == State::wait_ball_out ? -kBackInPlayMm : 0.0;
  if (field_.ball_place(view.ball->position, margin) != core::BallPlace::in_play) return wait_ball_out(view);
  return approach(view, *view.ball, time_s);
}

Intent Striker::wait_ball_out(const TeamView& view) {
  // Behind the goal line or the sideline the robot would only stand in the
  // way of the referee (and of its own localization, beside a goal's posts).
  state_ = State::wait_ball_out;
  const Eigen::Vector2d b = vec(view.ball->position);
  return walk_intent(view, facing(on_field(b, field_, params_.wait_inside_mm), b), walk_, to_string(state_),
                     view.obstacles());
}

Intent Striker::search(const TeamView& view) {
  Intent i;
  i.target = view.own_pose;
  i.state = to_string(State::search);
  i.request.mode = motion::MotionMode::walk;
  i.request.omega_rad_s = params_.search_omega_rad_s;
  i.request = with_head_on_ball(i.request, view);
  return i;
}

Intent Striker::approach(const TeamView& view, const BallOnField& ball, double time_s) {
  const Eigen::Vector2d b = vec(ball.position);
  const Eigen::Vector2d me(view.own_pose.x(), view.own_pose.y());
  const Eigen::Vector2d kick = (Eigen::Vector2d(field_.length / 2, 0) - b).normalized();
  const Eigen::Vector2d left_of_kick(-kick.y(), kick.x());
  // The foot: the ball ends up on the side of the robot it comes from (no
  // switching while aligning, where the robot stands right behind it).
  if (state_ != State::align) left_foot_ = (me - b).dot(left_of_kick) < 0;
  const double foot = left_foot_ ? params_.foot_offset_mm : -params_.foot_offset_mm;
  const Eigen::Vector2d spot = b - kick * params_.behind_ball_mm - left_of_kick * foot;
  const core::RobotPose kick_pose(point(spot), heading_of(kick));

  auto obstacles = view.obstacles();
  // In front of the ball: first to its side and behind it, around the ball.
  if ((me - b).dot(kick) > -0.5 * params_.behind_ball_mm) {
    state_ = State::go_to_ball;
    const double side = (me - b).dot(left_of_kick) >= 0 ? 1.0 : -1.0;
    const Eigen::Vector2d around = b + (left_of_kick * side - kick) * params_.go_around_mm;
    obstacles.push_back(ball.position);
    return walk_intent(view, core::RobotPose(point(around), heading_of(kick)), walk_, to_string(state_),
                       std::move(obstacles));
  }
  const auto in_robot = view.own_pose.inverse() * ball.position;
  const bool ball_at_foot = std::abs(in_robot.x - params_.behind_ball_mm) < params_.kick_along_mm &&
                            std::abs(in_robot.y - foot) < params_.kick_across_mm;
  const bool facing_goal = std::abs(core::angle_difference(heading_of(kick), view.own_pose.theta())) < params_.kick_rad;
  if (ball_at_foot && facing_goal) {
    state_ = State::kick;
    kick_asked_s_ = time_s;
    kick_started_ = false;
    return step(view, motion::Action::stand, time_s);
  }
  if ((spot - me).norm() < params_.align_within_mm) {
    state_ = State::align;
    WalkToParams slow = walk_;
    slow.max_speed_mm_s = params_.align_speed_mm_s;
    slow.arrive_mm = 10;
    slow.arrive_rad = 0.03;
    slow.slow_down_mm = 150;
    slow.omni_within_mm = params_.align_within_mm + 100;
    return walk_intent(view, kick_pose, slow, to_string(state_), {});  // nothing is nearer than the ball
  }
  state_ = State::go_to_ball;
  return walk_intent(view, kick_pose, walk_, to_string(state_), std::move(obstacles));
}

Intent keep_goal(const TeamView& view, const core::FieldDimensions& f, const WalkToParams& walk) {
  const Eigen::Vector2d goal(-f.length / 2, 0);
  Eigen::Vector2d at = goal + Eigen::Vector2d(250, 0);
  core::RobotPose target(point(at), 0.0);
  if (view.ball) {
    const double half_mouth = f.goal_inner_width / 2 - 150;
    at.y() = std::clamp(0.5 * view.ball->position.y, -half_mouth, half_mouth);
    target = facing(at, vec(view.ball->position));
  }
  return walk_intent(view, target, walk, positioning(view, target, "keep_goal"), view.obstacles());
}

Intent wait_for_set_play(const TeamView& view, const core::FieldDimensions& f, const WalkToParams& walk) {
  if (!view.ball) return walk_intent(view, view.own_pose, walk, "wait_set_play", view.obstacles());
  const Eigen::Vector2d b = vec(view.ball->position);
  const Eigen::Vector2d goal(-f.length / 2, 0);
  const Eigen::Vector2d at = on_field(b + (goal - b).normalized() * kSetPlayDistanceMm, f, 200);
  auto obstacles = view.obstacles();
  obstacles.push_back(view.ball->position);  // not through the ball on the way
  return walk_intent(view, facing(at, b), walk, "wait_set_play", std::move(obstacles));
}

Intent defend(const TeamView& view, const core::FieldDimensions& f, const WalkToParams& walk) {
  const Eigen::Vector2d goal(-f.length / 2, 0);
  if (!view.ball) {
    const core::RobotPose target(-f.length / 4, 0, 0);
    return walk_intent(view, target, walk, positioning(view, target, "position"), view.obstacles());
  }
  const Eigen::Vector2d b = vec(view.ball->position);
  Eigen::Vector2d at = goal + 0.45 * (b - goal);
  // In the own half, in front of the penalty area, and not on the striker's way to the ball.
  at.x() = std::clamp(at.x(), -f.length / 2 + f.penalty_area_length + 200, -600.0);
  if ((b - at).norm() < 800) at = b + (goal - b).normalized() * 800;
  const auto target = facing(on_field(at, f, 300), b);
  return walk_intent(view, target, walk, positioning(view, target, "position"), view.obstacles());
}

Intent support(const TeamView& view, const core::FieldDimensions& f, const WalkToParams& walk) {
  if (!view.ball) {
    const double side = view.own_player % 2 == 0 ? 1.0 : -1.0;
    const core::RobotPose target(-1000, side * 1500, 0);
    return walk_intent(view, target, walk, positioning(view, target, "position"), view.obstacles());
  }
  const Eigen::Vector2d b = vec(view.ball->position);
  const double side = b.y() > 0 ? -1.0 : 1.0;  // where there is more room
  const Eigen::Vector2d at = on_field(b + Eigen::Vector2d(-1200, side * 1200), f, 300);
  const auto target = facing(at, b);
  return walk_intent(view, target, walk, positioning(view, target, "position"), view.obstacles());
}

}  // namespace slat::behavior

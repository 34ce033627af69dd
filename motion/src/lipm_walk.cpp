#include "slat/motion/lipm_walk.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"
#include "slat/core/pose3d.hpp"

namespace slat::motion {

namespace {

constexpr double kGravityMmS2 = 9810.0;

Eigen::Vector2d rotated(double angle, double x, double y) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * x - s * y, s * x + c * y};
}

/// The pendulum over p, t seconds after (c0, v0).
void pendulum(const Eigen::Vector2d& c0, const Eigen::Vector2d& v0, const Eigen::Vector2d& p,
              double t, double tc, Eigen::Vector2d& c, Eigen::Vector2d& v) {
  const double ch = std::cosh(t / tc), sh = std::sinh(t / tc);
  c = p + (c0 - p) * ch + tc * sh * v0;
  v = (c0 - p) * (sh / tc) + ch * v0;
}

double smooth(double s) { return 0.5 * (1 - std::cos(core::kPi * std::clamp(s, 0.0, 1.0))); }

double mean_angle(double a, double b) { return a + 0.5 * core::angle_difference(b, a); }

Side other(Side s) { return s == Side::left ? Side::right : Side::left; }

/// Along one axis, the CoM (offset from the support foot, velocity) at the
/// end of a step of the periodic gait whose next foot lands `next` from this
/// support foot and the one after it `after` from that, and so on
/// alternately. Periodic over two steps: u = M (M (u - next) - after), with M
/// the pendulum over one step of duration T. For next == after it is
/// Kajita's symmetric walk primitive (x = s/2, v = (C+1)/(tc S) s/2); for a
/// side walk the widths alternate (wide step, narrow step) and the symmetric
/// primitive's velocity would be wrong by half, so the landing correction
/// would hold every side step back.
Eigen::Vector2d periodic_step_end(double next, double after, double T, double tc) {
  const double C = std::cosh(T / tc), S = std::sinh(T / tc);
  Eigen::Matrix2d M;
  M << C, tc * S, S / tc, C;
  const Eigen::Vector2d e(1, 0);
  const Eigen::Matrix2d M2 = M * M;
  return (M2 - Eigen::Matrix2d::Identity()).partialPivLu().solve(M2 * e * next + M * e * after);
}

/// The arms hang beside the body while walking.
void set_arms(JointArray& j) {
  j[index(Joint::LShoulderPitch)] = 1.5;
  j[index(Joint::LShoulderRoll)] = 0.15;
  j[index(Joint::LElbowYaw)] = -1.2;
  j[index(Joint::LElbowRoll)] = -0.4;
  j[index(Joint::RShoulderPitch)] = 1.5;
  j[index(Joint::RShoulderRoll)] = -0.15;
  j[index(Joint::RElbowYaw)] = 1.2;
  j[index(Joint::RElbowRoll)] = 0.4;
}

}  // namespace

LipmWalk::LipmWalk(WalkParams params, WalkLimits limits, LegDimensions dims)
    : params_(params), dims_(dims), velocity_(limits) {
  tc_ = std::sqrt(params_.com_height_mm / kGravityMmS2);
  const double half = params_.foot_separation_mm / 2;
  left_.position = {0, half};
  right_.position = {0, -half};
  set_arms(joints_);
  update_instant();
  solve_joints();
}

core::Pose2D<core::OdometryFrame, core::RobotFrame> LipmWalk::torso_pose() const {
  return {now_.com.x(), now_.com.y(), mean_angle(now_.left.yaw, now_.right.yaw)};
}

core::Pose2D<core::OdometryFrame, core::RobotFrame> LipmWalk::odometry() const {
  return odometry_offset_ * torso_pose();
}

void LipmWalk::reset_odometry(const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry) {
  odometry_offset_ = odometry * torso_pose().inverse();
}

double LipmWalk::torso_roll() const {
  if (!walking()) return 0.0;
  const double heading = mean_angle(now_.left.yaw, now_.right.yaw);
  const Eigen::Vector2d mid = 0.5 * (now_.left.position + now_.right.position);
  const Eigen::Vector2d off = now_.com - mid;
  const double lateral = -std::sin(heading) * off.x() + std::cos(heading) * off.y();
  return -params_.sway_roll_rad * lateral / (params_.foot_separation_mm / 2);
}

void LipmWalk::step(const WalkVelocity& requested, double dt_s) {
  const auto before = torso_pose();
  MotionRequest request;
  request.mode = requested.is_zero() ? MotionMode::stand : MotionMode::walk;
  request.vx_mm_s = requested.vx_mm_s;
  request.vy_mm_s = requested.vy_mm_s;
  request.omega_rad_s = requested.omega_rad_s;
  velocity_.step(request, dt_s);
  const bool wants_to_walk = !requested.is_zero() || !velocity_.velocity().is_zero();
  wants_to_walk_ = wants_to_walk;

  t_ += dt_s;
  switch (mode_) {
    case Mode::standing:
      t_ = 0;
      if (wants_to_walk) {
        mode_ = Mode::walking;
        // The foot on the side it walks to leads.
        const double side = requested.vy_mm_s != 0 ? requested.vy_mm_s : requested.omega_rad_s;
        support_ = side > 0 ? Side::right : Side::left;
        com0_ = now_.com;
        vel0_.setZero();
        mode_ = Mode::starting;
        // The ZMP under the swing foot pushes the CoM towards the support
        // foot until it is on the gait's sideways orbit: the orbital energy
        // v^2 - (y - p)^2 / tc^2 about the support foot is the gait's.
        const double C = std::cosh(params_.step_duration_s / tc_);
        const double S = std::sinh(params_.step_duration_s / tc_);
        const double k = (C - 1) / S;  // gait speed at a step's start * tc / half stance
        start_duration_s_ = tc_ * std::acosh((k * k + 4) / 4);
      }
      break;
    case Mode::starting:
      if (t_ >= start_duration_s_) {
        const Footprint& swing = support_ == Side::left ? right_ : left_;
        Eigen::Vector2d c, v;
        pendulum(com0_, vel0_, swing.position, start_duration_s_, tc_, c, v);
        com0_ = c;
        vel0_ = v;
        mode_ = Mode::walking;
        // Where on the gait's orbit the CoM now is: the step continues from
        // there (its swing takes the rest of the step).
        const double half = params_.foot_separation_mm / 2;
        const double closest = half / std::cosh(params_.step_duration_s / (2 * tc_));
        const double distance = half - half * (std::cosh(start_duration_s_ / tc_) - 1);
        const double into_step = std::max(
            0.0, params_.step_duration_s / 2 - tc_ * std::acosh(std::max(1.0, distance / closest)));
        swing_begin_s_ = into_step;
        t_ = into_step + (t_ - start_duration_s_);
        // The pendulum's clock starts at the step's start: move the state back.
        const Footprint& support = support_ == Side::left ? left_ : right_;
        pendulum(com0_, vel0_, support.position, -into_step, tc_, c, v);
        com0_ = c;
        vel0_ = v;
        start_step();
      }
      break;
    case Mode::walking:
      if (t_ >= params_.step_duration_s) {
        t_ -= params_.step_duration_s;
        swing_begin_s_ = 0;
        // The swing foot lands; the pendulum goes on over it.
        const Footprint support = support_ == Side::left ? left_ : right_;
        Eigen::Vector2d c, v;
        pendulum(com0_, vel0_, support.position, params_.step_duration_s, tc_, c, v);
        (support_ == Side::left ? right_ : left_) = swing_target_;
        ++steps_;
        com0_ = c;
        vel0_ = v;
        support_ = other(support_);
        const Footprint& landed = support_ == Side::left ? left_ : right_;
        const Eigen::Vector2d beside =
            landed.position + rotated(landed.yaw, 0,
                                      (support_ == Side::left ? -1 : 1) * params_.foot_separation_mm);
        const Footprint& other_foot = support_ == Side::left ? right_ : left_;
        // Stop steps are corrected like any other, so they land near beside
        // the support foot, not on it.
        constexpr double kTogetherMm = 15, kTogetherRad = 0.05;
        const bool feet_together = (other_foot.position - beside).norm() < kTogetherMm &&
                                   std::abs(core::angle_difference(other_foot.yaw, landed.yaw)) < kTogetherRad;
        if (!wants_to_walk && feet_together) {
          mode_ = Mode::stopping;
          stop_from_ = c;
          t_ = 0;
        } else {
          start_step();
        }
      }
      break;
    case Mode::stopping:
      if (t_ >= params_.stop_duration_s) {
        mode_ = Mode::standing;
        t_ = 0;
      }
      break;
  }
  update_instant();
  solve_joints();
  const auto delta = core::relative_pose(before, torso_pose());
  executed_ = dt_s > 0 ? WalkVelocity{delta.x() / dt_s, delta.y() / dt_s, delta.theta() / dt_s}
                       : WalkVelocity{};
}

void LipmWalk::start_step() {
  const Footprint support = support_ == Side::left ? left_ : right_;
  const Side swing = other(support_);
  swing_start_ = swing == Side::left ? left_ : right_;
  // The end of this step, over the support foot.
  Eigen::Vector2d c_end, v_end;
  pendulum(com0_, vel0_, support.position, params_.step_duration_s, tc_, c_end, v_end);
  swing_target_ = plan_landing(support, swing, c_end, v_end, !wants_to_walk_);
}

Footprint LipmWalk::plan_landing(const Footprint& support, Side swing,
                                 const Eigen::Vector2d& com_end, const Eigen::Vector2d& vel_end,
                                 bool stop) const {
  const WalkParams& p = params_;
  const WalkVelocity& v = velocity_.velocity();
  const double T = p.step_duration_s;
  // The step of the commanded velocity, within the ellipsoid of the largest
  // steps: each alone may reach its limit, combined they share the legs'
  // reach (a wide side step with a long forward step and a turn is beyond
  // it). Every step moves sideways by `side` (the leading foot lands that
  // much wider than the stance, the trailing one that much narrower), so
  // the trailing foot bounds it.
  double forward = stop ? 0.0 : v.vx_mm_s * T, side = stop ? 0.0 : v.vy_mm_s * T,
         turn = stop ? 0.0 : v.omega_rad_s * T;
  const double max_side =
      std::max(1.0, std::min(p.max_step_side_mm, p.foot_separation_mm - p.min_foot_separation_mm));
  const double extent =
      std::hypot(forward / (forward >= 0 ? p.max_step_forward_mm : p.max_step_backward_mm),
                 side / max_side, turn / p.max_step_turn_rad);
  if (extent > 1) {
    forward /= extent;
    side /= extent;
    turn /= extent;
  }
  // A stop is a step of zero velocity: beside the support foot, corrected
  // like any other step, so that the sway the walk still has is caught (a
  // stop step placed blindly beside the support foot left the CoM where a
  // walk resumed right after it could not catch it).
  auto lateral = [&](Side foot) {
    return (foot == Side::left ? 1 : -1) * p.foot_separation_mm + side;
  };
  Footprint nominal;
  nominal.yaw = core::normalize_angle(support.yaw + turn);
  const double heading = support.yaw + turn / 2;
  // Sideways one stance from the support foot; forwards where the CoM will be
  // half a step behind the new foot, as in the gait.
  const Eigen::Vector2d com_rel = rotated(-heading, (com_end - support.position).x(),
                                          (com_end - support.position).y());
  const double ahead = std::clamp(com_rel.x() + forward / 2, -p.max_step_backward_mm - 20,
                                  p.max_step_forward_mm + 20);
  nominal.position = support.position + rotated(heading, ahead, lateral(swing));

  // The CoM at the end of the step after, on the periodic gait of the
  // commanded steps: forwards every step the same, sideways wide and narrow
  // in turn.
  const double next_heading = nominal.yaw + turn / 2;
  const Eigen::Vector2d gait_x = periodic_step_end(forward, forward, T, tc_);
  const Eigen::Vector2d gait_y = periodic_step_end(lateral(other(swing)), lateral(swing), T, tc_);
  const double C = std::cosh(T / tc_), S = std::sinh(T / tc_);
  const Eigen::Vector2d x_d = nominal.position + rotated(next_heading, gait_x(0), gait_y(0));
  const Eigen::Vector2d v_d = rotated(next_heading, gait_x(1), gait_y(1));
  // Kajita's modified foot placement, per axis.
  const double a = p.position_weight, b = p.velocity_weight;
  const double D = a * (C - 1) * (C - 1) + b * (S / tc_) * (S / tc_);
  const Eigen::Vector2d ex = x_d - C * com_end - tc_ * S * vel_end;
  const Eigen::Vector2d ev = v_d - (S / tc_) * com_end - C * vel_end;
  const Eigen::Vector2d best = -(a * (C - 1) / D) * ex - (b * S / (tc_ * D)) * ev;

  Eigen::Vector2d correction = best - nominal.position;
  const double n = correction.norm();
  if (n > p.max_placement_correction_mm) correction *= p.max_placement_correction_mm / n;
  Footprint landing = nominal;
  landing.position = nominal.position + correction;
  // Within the legs' reach, and never closer to the support foot sideways
  // than the narrowest stance.
  const Eigen::Vector2d rel = rotated(-heading, (landing.position - support.position).x(),
                                      (landing.position - support.position).y());
  const double sign = swing == Side::left ? 1.0 : -1.0;
  const double reach_x = std::clamp(rel.x(), -p.max_step_backward_mm - 20, p.max_step_forward_mm + 20);
  const double reach_y = sign * std::clamp(sign * rel.y(), p.min_foot_separation_mm,
                                           p.foot_separation_mm + p.max_step_side_mm + 20);
  landing.position = support.position + rotated(heading, reach_x, reach_y);
  return landing;
}

void LipmWalk::update_instant() {
  const double T = params_.step_duration_s;
  now_.left = left_;
  now_.right = right_;
  now_.left_lift_mm = now_.right_lift_mm = 0;
  now_.com_velocity.setZero();
  const Eigen::Vector2d mid = 0.5 * (left_.position + right_.position);
  switch (mode_) {
    case Mode::standing:
      now_.com = mid;
      now_.zmp = mid;
      now_.double_support = true;
      break;
    case Mode::starting: {
      const Footprint& swing = support_ == Side::left ? right_ : left_;
      pendulum(com0_, vel0_, swing.position, t_, tc_, now_.com, now_.com_velocity);
      now_.zmp = swing.position;
      now_.double_support = true;
      break;
    }
    case Mode::stopping: {
      const double s = t_ / params_.stop_duration_s;
      now_.com = stop_from_ + smooth(s) * (mid - stop_from_);
      now_.zmp = now_.com;
      now_.double_support = true;
      break;
    }
    case Mode::walking: {
      const Footprint& support = support_ == Side::left ? left_ : right_;
      pendulum(com0_, vel0_, support.position, t_, tc_, now_.com, now_.com_velocity);
      now_.zmp = support.position;
      now_.double_support = false;
      now_.support = support_;
      const double s = std::clamp((t_ - swing_begin_s_) / (T - swing_begin_s_), 0.0, 1.0);
      Footprint swing;
      swing.position = swing_start_.position + smooth(s) * (swing_target_.position - swing_start_.position);
      swing.yaw = swing_start_.yaw + smooth(s) * core::angle_difference(swing_target_.yaw, swing_start_.yaw);
      const double lift = params_.step_height_mm * std::sin(core::kPi * s);
      if (support_ == Side::left) {
        now_.right = swing;
        now_.right_lift_mm = lift;
      } else {
        now_.left = swing;
        now_.left_lift_mm = lift;
      }
      break;
    }
  }
}

void LipmWalk::solve_joints() {
  torso_pitch_ = params_.lean_pitch_rad_per_m_s * velocity_.velocity().vx_mm_s * 1e-3;
  const auto torso2d = torso_pose();
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.translation() = Eigen::Vector3d(torso2d.x(), torso2d.y(), params_.torso_height_mm);
  torso.linear() = core::rotation_z(torso2d.theta()) * core::rotation_y(torso_pitch_);
  auto sole = [&](const Footprint& f, double lift) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(f.position.x(), f.position.y(), lift);
    t.linear() = core::rotation_z(f.yaw);
    return torso.inverse() * t;
  };
  legs_ = solve_legs(sole(now_.left, now_.left_lift_mm), sole(now_.right, now_.right_lift_mm), dims_);
  set_leg(joints_, Side::left, legs_.left);
  set_leg(joints_, Side::right, legs_.right);
}

}  // namespace slat::motion

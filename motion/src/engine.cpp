#include "slat/motion/engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slat/core/angle.hpp"
#include "approach.hpp"

namespace slat::motion {

namespace {

using internal::approach;

constexpr const char* kMotionNames[] = {"stand", "sit", "kick_left", "kick_right", "get_up_front",
                                        "get_up_back"};

/// The torso's height above the ground from the legs' pose (the lower sole).
double torso_height(const JointArray& joints, const LegDimensions& legs) {
  const double left = -sole_in_torso(Side::left, leg_of(joints, Side::left), legs).translation().z();
  const double right = -sole_in_torso(Side::right, leg_of(joints, Side::right), legs).translation().z();
  return std::max(left, right);
}

}  // namespace

MotionLibrary MotionLibrary::load(const std::filesystem::path& config_dir) {
  MotionLibrary lib;
  for (const char* name : kMotionNames) lib.motions.emplace(name, load_keyframe_motion(config_dir, name));
  return lib;
}

const KeyframeMotion& MotionLibrary::get(const std::string& name) const {
  const auto it = motions.find(name);
  if (it == motions.end()) throw std::runtime_error("no keyframe motion '" + name + "'");
  return it->second;
}

std::pair<double, double> look_at(double x_mm, double y_mm, double z_mm, double neck_height_mm) {
  const double yaw = std::atan2(y_mm, x_mm);
  const double pitch = std::atan2(neck_height_mm - z_mm, std::hypot(x_mm, y_mm));
  return {kNaoV6Limits[index(Joint::HeadYaw)].clamp(yaw),
          kNaoV6Limits[index(Joint::HeadPitch)].clamp(pitch)};
}

MotionEngine::MotionEngine(MotionLibrary library, WalkParams walk, WalkLimits limits,
                           LegDimensions legs, HeadParams head)
    : library_(std::move(library)), walk_(walk, limits, legs), legs_(legs), head_params_(head) {
  joints_ = walk_.joints();
}

void MotionEngine::start_from(const JointArray& measured) {
  joints_ = clamp_to_limits(measured);  // sensors may read a hair beyond a limit
  stiffness_ = 0.0;
  sitting_ = false;
  play(Action::getting_ready, "stand");
}

void MotionEngine::play(Action action, const std::string& motion) {
  action_ = action;
  player_.start(library_.get(motion), joints_, stiffness_);
}

void MotionEngine::step(const MotionRequest& request, double time_s, double dt_s,
                        const std::optional<Imu>& imu) {
  if (imu) {
    const FallState before = fall_.state();
    const FallState now = fall_.update(imu->roll, imu->pitch, imu->gyro_x, imu->gyro_y, dt_s);
    if (before == FallState::upright && now == FallState::falling) {
      action_ = Action::falling;  // go limp: a stiff robot breaks its joints on the ground
      sitting_ = false;
    } else if (before == FallState::falling && now != FallState::falling) {
      play(now == FallState::lying_front ? Action::get_up_front : Action::get_up_back,
           now == FallState::lying_front ? "get_up_front" : "get_up_back");
    }
  }

  if (action_ == Action::falling) {
    stiffness_ = 0.1;
  } else if (player_.playing()) {
    if (!player_.step(dt_s)) {
      // Done: sitting holds, everything else ends in the walk's standing
      // pose (the walk stood still meanwhile, its feet and odometry kept).
      if (action_ == Action::get_up_front || action_ == Action::get_up_back) fall_.reset();
      sitting_ = action_ == Action::sit;
      action_ = sitting_ ? Action::sit : Action::stand;
    }
    joints_ = player_.joints();
    stiffness_ = player_.stiffness();
  } else {
    const bool wants_action = request.mode == MotionMode::sit || request.mode == MotionMode::kick_left ||
                              request.mode == MotionMode::kick_right;
    if (sitting_ && request.mode != MotionMode::sit) {
      sitting_ = false;
      play(Action::getting_ready, "stand");
    } else if (wants_action && !sitting_) {
      // Stop walking first, then play.
      walk_.step({}, dt_s);
      joints_ = walk_.joints();
      if (!walk_.walking()) {
        if (request.mode == MotionMode::sit) play(Action::sit, "sit");
        if (request.mode == MotionMode::kick_left) play(Action::kick_left, "kick_left");
        if (request.mode == MotionMode::kick_right) play(Action::kick_right, "kick_right");
      }
    } else if (!sitting_) {
      WalkVelocity v;
      if (request.mode == MotionMode::walk) v = {request.vx_mm_s, request.vy_mm_s, request.omega_rad_s};
      walk_.step(v, dt_s);
      joints_ = walk_.joints();
      stiffness_ = 0.8;
      action_ = walk_.walking() ? Action::walk : Action::stand;
    }
  }
  head(request, time_s, dt_s);
}

void MotionEngine::head(const MotionRequest& request, double time_s, double dt_s) {
  double yaw = request.head_yaw, pitch = request.head_pitch;
  if (request.head_mode == HeadMode::scan && request.scan_period_s > 0) {
    yaw += request.scan_amplitude * std::sin(2 * core::kPi * time_s / request.scan_period_s);
  } else if (request.head_mode == HeadMode::look_at) {
    std::tie(yaw, pitch) = look_at(request.look_at_x_mm, request.look_at_y_mm, request.look_at_z_mm,
                                   head_params_.neck_height_mm);
  }
  yaw = kNaoV6Limits[index(Joint::HeadYaw)].clamp(yaw);
  pitch = kNaoV6Limits[index(Joint::HeadPitch)].clamp(pitch);
  const double max_change = head_params_.speed_rad_s * dt_s;
  head_yaw_ = approach(head_yaw_, yaw, max_change);
  head_pitch_ = approach(head_pitch_, pitch, max_change);
  if (action_ == Action::stand || action_ == Action::walk || action_ == Action::sit) {
    joints_[index(Joint::HeadYaw)] = head_yaw_;
    joints_[index(Joint::HeadPitch)] = head_pitch_;
  } else {
    head_yaw_ = joints_[index(Joint::HeadYaw)];  // the keyframes move the head
    head_pitch_ = joints_[index(Joint::HeadPitch)];
  }
}

void MotionEngine::fill_sample(MotionSample& sample, const std::optional<Imu>& imu) const {
  sample.odometry = walk_.odometry();
  sample.head_yaw = joints_[index(Joint::HeadYaw)];
  sample.head_pitch = joints_[index(Joint::HeadPitch)];
  const bool walking = action_ == Action::walk || action_ == Action::stand;
  sample.torso_height_mm = walking ? walk_.torso_height_mm() : torso_height(joints_, legs_);
  if (imu) {
    sample.torso_roll = imu->roll;
    sample.torso_pitch = imu->pitch;
  } else {
    sample.torso_roll = walking ? walk_.torso_roll() : 0.0;
    sample.torso_pitch = walking ? walk_.torso_pitch() : 0.0;
  }
}

}  // namespace slat::motion

#pragma once
// What slat-motion does each cycle, apart from its boards and its robot
// connection: it follows the request with the walk or a keyframe motion,
// points the head, watches for falls, and says where the body is.
//
//   stand/walk: the pendulum walk (a keyframe "stand" first if the robot was
//               sitting, kicking or getting up)
//   sit, kick:  the walk stops, then the keyframe motion plays; a kick
//               ends standing (and plays again while it is still
//               requested), sitting stays until another request
//   falling:    (IMU only) stiffness goes down to a limp 0.1 at once, and
//               once the robot lies still, get_up_front or get_up_back plays
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "slat/motion/board.hpp"
#include "slat/motion/fall_detector.hpp"
#include "slat/motion/keyframes.hpp"
#include "slat/motion/lipm_walk.hpp"
#include "slat/motion/request.hpp"

namespace slat::motion {

/// The IMU as LoLA reports it: body angles (roll, pitch) and rates, rad, rad/s.
struct Imu {
  double roll = 0, pitch = 0;
  double gyro_x = 0, gyro_y = 0;
};

struct HeadParams {
  double speed_rad_s = 3.0;
  double neck_height_mm = 315 + 126.5;  // above the ground, standing
};

/// The keyframe motions the engine needs, by name.
struct MotionLibrary {
  std::map<std::string, KeyframeMotion> motions;
  static MotionLibrary load(const std::filesystem::path& config_dir);
  const KeyframeMotion& get(const std::string& name) const;
};

class MotionEngine {
 public:
  MotionEngine(MotionLibrary library, WalkParams walk = {}, WalkLimits limits = {},
               LegDimensions legs = {}, HeadParams head = {});

  /// One cycle of dt seconds at time_s; imu when the robot has one.
  void step(const MotionRequest& request, double time_s, double dt_s,
            const std::optional<Imu>& imu = std::nullopt);

  /// On a robot: start from where the joints are (stiffness from zero up),
  /// standing up with the "stand" keyframes instead of jumping to the pose.
  void start_from(const JointArray& measured);

  const JointArray& joints() const { return joints_; }
  double stiffness() const { return stiffness_; }
  Action action() const { return action_; }
  /// Seconds into the keyframe motion being played (0 while walking or standing).
  double action_elapsed_s() const { return player_.playing() ? player_.elapsed_s() : 0.0; }
  /// When the keyframe motion being played meets the ball (a kick's contact_s; 0: never).
  double action_contact_s() const { return player_.playing() ? player_.contact_s() : 0.0; }
  FallState fall_state() const { return fall_.state(); }
  const LipmWalk& walk() const { return walk_; }
  LipmWalk& walk() { return walk_; }
  /// Head angles, odometry and torso of this instant (the board's sample).
  void fill_sample(MotionSample& sample, const std::optional<Imu>& imu) const;

 private:
  void play(Action action, const std::string& motion);
  void head(const MotionRequest& request, double time_s, double dt_s);

  MotionLibrary library_;
  LipmWalk walk_;
  LegDimensions legs_;
  HeadParams head_params_;
  FallDetector fall_;
  KeyframePlayer player_;
  Action action_ = Action::stand;
  bool sitting_ = false;  // a finished sit holds its pose
  JointArray joints_{};
  double stiffness_ = 0.8;
  double head_yaw_ = 0, head_pitch_ = 0;
};

/// The head angles that point the neck at a point in the robot frame,
/// within the NAO's head limits.
std::pair<double, double> look_at(double x_mm, double y_mm, double z_mm, double neck_height_mm);

}  // namespace slat::motion

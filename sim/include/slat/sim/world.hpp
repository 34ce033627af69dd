#pragma once
// The simulated world: the true poses of all robots and the ball. Stack-run
// robots move by what their motion process executed, through the error
// model; scripted robots walk their script exactly.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "slat/behavior/script.hpp"
#include "slat/core/field.hpp"
#include "slat/motion/board.hpp"
#include "slat/motion/engine.hpp"
#include "slat/motion/walk.hpp"
#include "slat/sim/scenario.hpp"

namespace slat::sim {

struct BodyState {
  double head_yaw = 0;
  double head_pitch = 0;
  double torso_height_mm = 335;
  double torso_roll = 0;
  double torso_pitch = 0;
  /// Stack robots: the time of the motion sample the body is from (0: none
  /// yet). A camera frame rendered with this body is stamped with it, so
  /// that perception, reading the motion board at the frame's stamp, sees
  /// the body the frame was taken with (motion writes one tick before the
  /// sim reads it; at the stand-up the body changes fast).
  std::int64_t stamp_ns = 0;
};

/// How far the camera's true orientation is off what the body reports
/// (rad; ErrorModel's camera terms).
struct CameraError {
  double torso_roll = 0;
  double torso_pitch = 0;
  double head_yaw = 0;
};

struct SimRobot {
  ScenarioRobot config;
  core::RobotPose pose;          // the truth
  motion::WalkVelocity velocity; // true velocity in its own frame
  BodyState body;                // as the joints and the IMU report it
  CameraError camera_error;      // stack robots: the true camera is the body's plus this
  std::size_t next_teleport = 0;  // into config.teleports
  // Stack robots: the keyframe motion motion plays, and how far into it
  // (the previous tick's too, to see a kick's swing pass its contact time).
  motion::Action action = motion::Action::stand;
  double action_elapsed_s = 0;
  double previous_action_elapsed_s = 0;
  double action_contact_s = 0;  // the motion's contact time (0: it kicks nothing)
  // Scripted robots only:
  std::optional<behavior::ScriptFollower> follower;
  motion::WalkController walk;
  motion::MotionRequest last_request;
  std::mt19937_64 rng;
  // The camera's error has a stream of its own, so that the walk's and the
  // kicks' draws are the same with the camera terms or without them.
  std::mt19937_64 camera_rng;
};

struct Ball {
  core::Point2<core::FieldFrame> position;
  Eigen::Vector2d velocity_mm_s = Eigen::Vector2d::Zero();
};

/// The referee put the ball back at t_s (a robot cannot know it before it
/// sees the ball again; slat-eval leaves those frames out of the ball's error).
struct BallPlacement {
  double t_s = 0;
  core::Point2<core::FieldFrame> from, to;
};

class World {
 public:
  World(const Scenario& scenario, const core::FieldModel& field);

  /// Advances by dt. motion_of(robot) gives a stack robot's latest motion
  /// state (nullopt: its motion has not written yet, it stands).
  template <class MotionOf>
  void step(double dt_s, MotionOf&& motion_of) {
    time_s_ += dt_s;
    for (auto& r : robots_) {
      carry_if_due(r);
      if (r.config.stack) {
        step_stack_robot(r, motion_of(r), dt_s);
      } else {
        step_scripted_robot(r, dt_s);
      }
    }
    step_ball(dt_s);
  }

  double time_s() const { return time_s_; }
  const std::vector<SimRobot>& robots() const { return robots_; }
  const Ball& ball() const { return ball_; }
  const std::vector<BallPlacement>& ball_placements() const { return ball_placements_; }

  /// One tick of the error model: the true displacement (robot frame) for a
  /// commanded one. Public so tests can check the drift it causes.
  static core::OdometryDelta true_motion(const motion::WalkVelocity& executed, double dt_s,
                                         const ErrorModel& error, std::mt19937_64& rng);

  /// One tick of the camera's orientation error: while walking, each angle
  /// is a first-order Gauss-Markov process with the error model's sigma and
  /// correlation time; standing, it decays with that time to none.
  static void drift_camera_error(CameraError& camera, double dt_s, bool walking, const ErrorModel& error,
                                 std::mt19937_64& rng);

  /// Where the sim's referee puts a ball that is out (FieldDimensions::
  /// ball_place: where it lies, not where it crossed): from a goal, on the
  /// centre mark; else at the nearest point 500 mm inside all the lines. (A
  /// simplification of the rules' kick-ins and goal kicks: the sim does not
  /// track who played it last, and its GameController stays in PLAYING
  /// after a goal.) It does so in PLAYING, after the ball has been out for
  /// the game's ball_out_replaced_after_s.
  static core::Point2<core::FieldFrame> replaced_ball(const core::Point2<core::FieldFrame>& ball,
                                                      const core::FieldDimensions& field);

 private:
  void step_stack_robot(SimRobot& r, const std::optional<motion::MotionState>& state, double dt_s);
  void step_scripted_robot(SimRobot& r, double dt_s);
  void step_ball(double dt_s);
  void kick_if_swinging(SimRobot& r);
  void push_ball(const SimRobot& r);
  void carry_if_due(SimRobot& r) const;
  void keep_on_carpet(core::RobotPose& pose) const;
  void replace_ball_if_out_long(double dt_s);

  const Scenario& scenario_;
  const core::FieldModel& field_;
  std::vector<SimRobot> robots_;
  Ball ball_;
  std::size_t next_kick_ = 0;
  double ball_out_for_s_ = 0;
  std::vector<BallPlacement> ball_placements_;
  double time_s_ = 0;
};

}  // namespace slat::sim

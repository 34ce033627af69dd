#pragma once
// What each role does (thesis §3.1: role state machines), from the team view:
//   striker:   search the ball -> go to the ball -> align -> kick (towards
//              the opponent goal's centre); a ball out of the field (or in
//              a goal) is waited for on the field, at the nearest point,
//              until the referee puts it back
//   keeper:    keep goal: on the goal's mouth, between the ball and the goal
//   defender:  position between the ball and the own goal, in the own half
//   supporter: position behind the ball, to one side, for the rebound
// The positioning roles say "return" while they are far from where they
// belong. In an opponent's set play the striker waits outside the distance
// the rules ask for. Each gives an Intent: the motion request, the pose it
// heads for and its state's name.
#include <string>

#include "slat/behavior/team_view.hpp"
#include "slat/behavior/walk_to.hpp"
#include "slat/core/field.hpp"
#include "slat/motion/action.hpp"
#include "slat/motion/request.hpp"
#include "slat/motion/request.hpp"

namespace slat::behavior {

struct Intent {
  motion::MotionRequest request;
  core::RobotPose target;
  const char* state = "stand";
};

struct StrikerParams {
  double behind_ball_mm = 170;     // the robot's centre this far behind the ball along the kick
  double foot_offset_mm = 50;      // the kicking foot's line beside the centre
  double align_within_mm = 350;    // nearer than this to the kick pose: align slowly
  double align_speed_mm_s = 120;
  double kick_along_mm = 45;       // kick when the ball lies this close to the kick spot (along the kick)
  double kick_across_mm = 35;      // and across it
  double kick_rad = 0.2;           // and the heading is this close to the kick direction
  double go_around_mm = 400;       // a robot in front of the ball first walks to its side, this far
  double search_omega_rad_s = 0.6; // turning on the spot while the ball is unknown
  double kick_timeout_s = 3.0;     // a kick that motion has not started by then is given up
  double wait_inside_mm = 300;     // an out ball is waited for this far inside the lines
};

/// The striker's state machine; one per robot, stepped every cycle.
class Striker {
 public:
  enum class State { search, go_to_ball, align, kick, wait_ball_out };

  Striker(core::FieldDimensions field, StrikerParams params, WalkToParams walk)
      : field_(field), params_(params), walk_(walk) {}

  /// action: what motion does now (a kick is asked for until it plays, then
  /// the striker waits for it to end).
  Intent step(const TeamView& view, motion::Action action, double time_s);
  State state() const { return state_; }
  /// Back to searching (another role took over).
  void reset() { state_ = State::search; }

 private:
  Intent search(const TeamView& view);
  Intent approach(const TeamView& view, const BallOnField& ball, double time_s);
  Intent wait_ball_out(const TeamView& view);

  core::FieldDimensions field_;
  StrikerParams params_;
  WalkToParams walk_;
  State state_ = State::search;
  bool left_foot_ = true;
  bool kick_started_ = false;
  double kick_asked_s_ = 0;
};

const char* to_string(Striker::State state);

/// Farther than this from its position, a positioning role is returning.
inline constexpr double kReturnBeyondMm = 1500;
/// SPL rules: the opponents of a set play keep 0.75 m from the ball; with a margin.
inline constexpr double kSetPlayDistanceMm = 1000;

Intent keep_goal(const TeamView& view, const core::FieldDimensions& field, const WalkToParams& walk);
/// An opponent's set play: wait kSetPlayDistanceMm from the ball on the way to the own goal, facing it.
Intent wait_for_set_play(const TeamView& view, const core::FieldDimensions& field, const WalkToParams& walk);
Intent defend(const TeamView& view, const core::FieldDimensions& field, const WalkToParams& walk);
Intent support(const TeamView& view, const core::FieldDimensions& field, const WalkToParams& walk);

/// Looks at the ball when it is known, else scans.
motion::MotionRequest with_head_on_ball(motion::MotionRequest request, const TeamView& view);

}  // namespace slat::behavior

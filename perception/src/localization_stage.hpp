#pragma once
// The MR-SLAT stage of slat-perception: wires perception/localization's
// Localizer (a library that knows no board) to the boards.
//
// reads:  team board - the teammates' latest messages, the GameController state
// inputs: every frame's stamp and odometry, and the motion's action (the
//         own kick); a keyframe's detections and view
// writes: perception board entry "world" (WorldModel), every frame
//
// Where it starts: from --start-pose when given (a scenario's known start, as
// in the thesis's experiments), else from the game state (SPL rules): the
// sidelines in INITIAL and READY, the kick-off position after a manual
// placement in SET, a sideline after a penalty.
//
// While the robot is penalised a referee carries it off the field, at a time
// no one tells it: its own pose is published as unknown (own.valid = 0), and
// keyframes do not update the filter (they would be taken from wherever it
// stands); at the end of the penalty it restarts at a sideline unless its
// estimate is already there. A penalised teammate is published as unknown
// for the same reason.
#include <array>
#include <optional>

#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/motion/board.hpp"
#include "slat/net/board.hpp"
#include "slat/perception/localization/localizer.hpp"
#include "slat/perception/world_model.hpp"
#include "slat/runtime/process.hpp"
#include "slat/shm/board.hpp"

namespace slat::perception {

class LocalizationStage {
 public:
  /// start: the known start pose (field frame), or none: from the game state.
  LocalizationStage(runtime::Context& ctx, shm::BoardWriter& board, std::optional<core::RobotPose> start);
  // The localizer points at field_: the stage stays where it was made.
  LocalizationStage(const LocalizationStage&) = delete;
  LocalizationStage& operator=(const LocalizationStage&) = delete;

  /// Every frame: odometry prediction, then the teammates' new messages.
  /// True when the game state says the robot was placed (READY, SET after a
  /// manual placement, back from a penalty; the estimate restarts unless it
  /// already agrees): what it sees now is new to the filter.
  bool frame(core::Nanoseconds stamp, const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry);
  /// Every frame: what the body does (motion board "state"). When a kick's
  /// swing passes its contact time (the motion's), the ball tracker takes
  /// the own kick.
  void own_motion(const motion::MotionState& state);
  /// The own kick not yet told to the teammates, if it happened by `stamp`
  /// (the team message's); a kick older than the teammates would take is
  /// dropped.
  std::optional<localization::BallKick> take_kick_for_message(core::Nanoseconds stamp);
  /// A keyframe's measurement update (after frame() of the same stamp).
  void keyframe(core::Nanoseconds stamp, const Detections& detections, const localization::ViewCone& view);
  /// Writes the world model of the latest frame to the board.
  void publish(core::Nanoseconds stamp);

  const WorldModel& world() const { return world_; }
  /// The GameController's latest word: this robot is penalised (it stays
  /// so if the GameController falls silent, as behavior's view does).
  bool penalised() const { return penalised_; }
  /// Odometry corrected by what the filter learnt of this robot's walk.
  core::OdometryDelta corrected_odometry(const core::OdometryDelta& delta) const {
    return localizer_.corrected_odometry(delta);
  }
  /// The localizer's default view, for the caller to aim by its camera.
  localization::ViewCone default_view() const { return localizer_.default_view(); }

 private:
  /// True when the robot was placed (see frame()).
  bool follow_game_state(core::Nanoseconds stamp);
  void read_teammates();
  bool open_team_board();

  runtime::Context& ctx_;
  localization::InitialPoseParams start_params_;  // before localizer_: make_localizer fills it
  core::FieldModel field_;
  localization::Localizer localizer_;
  std::optional<core::RobotPose> start_;
  bool started_ = false;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> last_odometry_;
  std::optional<localization::BallKick> unsent_kick_;
  std::uint8_t last_action_ = 0;
  double last_action_elapsed_s_ = 0.0;
  std::optional<shm::BoardReader> team_board_;
  shm::EntryReader<net::TeamStatus> teammates_in_;
  shm::EntryReader<net::GameControllerState> game_in_;
  net::TeamStatus teammates_{};
  std::uint64_t teammates_seen_ = 0;
  std::uint8_t last_game_state_ = 255;
  std::uint8_t last_penalty_ = 0;
  bool penalised_ = false;
  std::array<bool, WorldModel::kMaxTeammates> penalised_mates_{};  // index: player - 1
  WorldModel world_{};
  shm::EntryWriter<WorldModel> world_out_;
};

}  // namespace slat::perception

#pragma once
// The MR-SLAT stage of slat-perception: perception/localization's Localizer
// (a library that knows no board) fed with what the pipeline hands it.
//
// inputs: every frame - its stamp and odometry, the body's state (the own
//         kick), the team board (teammates' messages, the GameController);
//         a keyframe  - its detections and view
// output: the world model (every frame) and, on keyframes, the team message
//
// Where it starts: a restarted perception continues from the estimate it
// last published (its board outlives it); else from the known start pose when
// given (a scenario's, as in the thesis's experiments); else from the game
// state (SPL rules): the sidelines in INITIAL and READY, the kick-off
// position after a manual placement in SET, a sideline after a penalty.
//
// While the robot is penalised a referee carries it off the field, at a time
// no one tells it: its own pose is published as unknown (own.valid = 0), and
// keyframes do not update the filter (they would be taken from wherever it
// stands); at the end of the penalty it restarts at a sideline unless its
// estimate is already there. A penalised teammate is published as unknown
// for the same reason.
#include <array>
#include <optional>

#include "inputs.hpp"
#include "slat/core/field.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/motion/board.hpp"
#include "slat/net/board.hpp"
#include "slat/perception/localization/localizer.hpp"
#include "slat/perception/representations.hpp"
#include "slat/perception/world_model.hpp"

namespace slat::perception {

/// What localization is told at its start.
struct LocalizationSetup {
  std::filesystem::path config_dir;
  int team = 1;
  int player = 1;
  std::optional<core::RobotPose> start;  // a known start pose (field frame)
  std::optional<PoseEstimate> resume;    // what a predecessor last published
};

class LocalizationStage {
 public:
  explicit LocalizationStage(const LocalizationSetup& setup);
  // The localizer points at field_: the stage stays where it was made.
  LocalizationStage(const LocalizationStage&) = delete;
  LocalizationStage& operator=(const LocalizationStage&) = delete;

  /// Every frame: the odometry prediction, the game state, the teammates'
  /// new messages and the own kick. True when the game state says the robot
  /// was placed (READY, SET after a manual placement, back from a penalty;
  /// the estimate restarts unless it already agrees): what it sees now is
  /// new to the filter.
  bool frame(core::Nanoseconds stamp, const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry,
             const TeamInput& team, const std::optional<motion::MotionState>& body_state);
  /// A keyframe's measurement update (after frame() of the same stamp).
  void keyframe(core::Nanoseconds stamp, const Detections& detections, const localization::ViewCone& view);
  /// The world model of the latest frame.
  const WorldModel& world(core::Nanoseconds stamp);
  /// A keyframe's message for the teammates: its detections with the
  /// odometry since the last message, the keyframe's utility e_t, the own
  /// kick since the last one and what the camera covered. None while the
  /// robot is penalised (it does not know where it stands).
  std::optional<net::TeamMeasurement> team_message(core::Nanoseconds stamp, const Detections& detections,
                                                   const core::Pose2D<core::OdometryFrame, core::RobotFrame>& odometry,
                                                   double utility, const localization::ViewCone& view);
  /// The localizer's default view, for the caller to aim by its camera.
  localization::ViewCone default_view() const { return localizer_.default_view(); }

 private:
  void start(core::Nanoseconds stamp);
  /// True when the robot was placed (see frame()).
  bool follow_game_state(core::Nanoseconds stamp, const std::optional<net::GameControllerState>& game);
  void read_teammates(const std::optional<shm::Sample<net::TeamStatus>>& teammates);
  void own_motion(const motion::MotionState& state);
  std::optional<localization::BallKick> take_kick_for_message(core::Nanoseconds stamp);

  int player_;
  localization::InitialPoseParams start_params_;  // before localizer_: make_localizer fills it
  core::FieldModel field_;
  localization::Localizer localizer_;
  std::optional<core::RobotPose> start_;
  std::optional<PoseEstimate> resume_;
  bool started_ = false;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> last_odometry_;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> last_message_odometry_;
  std::optional<localization::BallKick> unsent_kick_;
  motion::Action last_action_ = motion::Action::stand;
  double last_action_elapsed_s_ = 0.0;
  net::TeamStatus teammates_{};
  std::uint64_t teammates_seen_ = 0;
  std::optional<net::GameState> last_game_state_;
  std::uint8_t last_penalty_ = 0;
  bool penalised_ = false;
  std::array<bool, WorldModel::kMaxTeammates> penalised_mates_{};  // index: player - 1
  WorldModel world_{};
};

}  // namespace slat::perception

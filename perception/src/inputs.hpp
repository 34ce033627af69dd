#pragma once
// What slat-perception reads besides its camera frames:
//   motion board - the body at a frame's time (head angles, torso, odometry)
//                  and what it does now (its action: the own kick);
//   team board   - the teammates' latest messages and the GameController's state.
// Image folders come with a fixed body and no boards at all.
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "slat/motion/board.hpp"
#include "slat/net/board.hpp"
#include "slat/perception/frames/frame_source.hpp"
#include "slat/runtime/process.hpp"
#include "slat/shm/board_spec.hpp"

namespace slat::perception {

/// Where frames come from and, for folders, the body they were taken with.
struct SourceOptions {
  std::string source = "board";  // board, v4l2, folder
  std::string camera = "upper";
  std::string device = "/dev/video0";
  std::filesystem::path folder;
  core::BodyAngles folder_body;  // the body folder frames were taken with
};

core::CameraId camera_of(const SourceOptions& o);
std::unique_ptr<FrameSource> open_frame_source(runtime::Context& ctx, const SourceOptions& o);

/// The body a frame was taken with: from the motion board's history at the
/// frame's stamp, or fixed (image folders).
class BodyInput {
 public:
  BodyInput(runtime::Context& ctx, const SourceOptions& o);

  /// What the body does now (its action: the own kick); none for folders.
  std::optional<motion::MotionState> state();
  /// The body at the stamp; none while the history does not cover it.
  std::optional<motion::MotionSample> at(core::Nanoseconds stamp);
  /// The robot's own velocity at the stamp of the last at() (robot frame, mm/s).
  Eigen::Vector2d velocity_at(core::Nanoseconds stamp) const;

 private:
  motion::MotionSample fixed_;
  std::optional<shm::Reader<motion::Board>> motion_;
  motion::MotionHistory history_;
  motion::MotionState state_;
};

/// The team board as localization takes it: the teammates' status (with the
/// version it had) and the GameController's state; none while slat-net is
/// not (yet) running.
struct TeamInput {
  std::optional<shm::Sample<net::TeamStatus>> teammates;
  std::optional<net::GameControllerState> game;
};

class TeamBoardInput {
 public:
  explicit TeamBoardInput(shm::BoardName team_board) : board_(std::move(team_board)) {}
  TeamInput read();

 private:
  shm::Reader<net::TeamBoard> board_;
};

}  // namespace slat::perception

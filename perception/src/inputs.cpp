#include "inputs.hpp"

#include "slat/perception/camera/camera_at_frame.hpp"

namespace slat::perception {

core::CameraId camera_of(const SourceOptions& o) {
  return o.camera == "lower" ? core::CameraId::lower : core::CameraId::upper;
}

std::unique_ptr<FrameSource> open_frame_source(runtime::Context& ctx, const SourceOptions& o) {
  const auto camera = camera_of(o);
  if (o.source == "v4l2") {
    V4l2Settings settings;
    settings.device = o.device;
    return v4l2_source(settings, camera);
  }
  if (o.source == "folder") return image_folder_source(o.folder, camera);
  return camera_board_source(ctx.board<shm::CameraBoard>(), camera, 30 * core::kNanosPerSecond);
}

BodyInput::BodyInput(runtime::Context& ctx, const SourceOptions& o) {
  fixed_.head_yaw = o.folder_body.head_yaw;
  fixed_.head_pitch = o.folder_body.head_pitch;
  fixed_.torso_roll = o.folder_body.torso_roll;
  fixed_.torso_pitch = o.folder_body.torso_pitch;
  if (o.source == "folder") return;
  motion_.emplace(ctx.board<motion::Board>());
  if (!motion_->wait_open(30 * core::kNanosPerSecond)) throw std::runtime_error("no motion board appeared within 30 s");
}

std::optional<motion::MotionState> BodyInput::state() {
  if (!motion_ || !motion_->read<"state">(state_)) return std::nullopt;
  return state_;
}

std::optional<motion::MotionSample> BodyInput::at(core::Nanoseconds stamp) {
  if (!motion_) return fixed_;
  if (!motion_->read<"history">(history_)) return std::nullopt;
  return body_at(history_, stamp);
}

Eigen::Vector2d BodyInput::velocity_at(core::Nanoseconds stamp) const {
  if (!motion_) return Eigen::Vector2d::Zero();
  return self_velocity_at(history_, stamp);
}

TeamInput TeamBoardInput::read() {
  TeamInput in;
  in.teammates = board_.read<"teammates">();
  if (const auto game = board_.read<"game">()) in.game = game->value;
  return in;
}

}  // namespace slat::perception

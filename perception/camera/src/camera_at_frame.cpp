#include "slat/perception/camera/camera_at_frame.hpp"

#include <algorithm>

namespace slat::perception {

namespace {

motion::MotionSample blend(const motion::MotionSample& a, const motion::MotionSample& b, double s) {
  auto mix = [s](double x, double y) { return x + s * (y - x); };
  motion::MotionSample out = a;
  out.stamp_ns = a.stamp_ns + static_cast<core::Nanoseconds>(s * static_cast<double>(b.stamp_ns - a.stamp_ns));
  out.odometry = core::interpolate(a.odometry, b.odometry, s);
  out.head_yaw = mix(a.head_yaw, b.head_yaw);
  out.head_pitch = mix(a.head_pitch, b.head_pitch);
  out.torso_height_mm = mix(a.torso_height_mm, b.torso_height_mm);
  out.torso_roll = mix(a.torso_roll, b.torso_roll);
  out.torso_pitch = mix(a.torso_pitch, b.torso_pitch);
  return out;
}

}  // namespace

std::optional<motion::MotionSample> body_at(const motion::MotionHistory& history,
                                            core::Nanoseconds stamp_ns, core::Nanoseconds max_gap_ns) {
  if (history.count == 0) return std::nullopt;
  const auto& newest = history.back(0);
  if (stamp_ns >= newest.stamp_ns) {
    if (stamp_ns - newest.stamp_ns > max_gap_ns) return std::nullopt;
    return newest;
  }
  for (std::uint32_t i = 1; i < history.count; ++i) {
    const auto& older = history.back(i);
    const auto& newer = history.back(i - 1);
    if (older.stamp_ns <= stamp_ns) {
      const auto span = newer.stamp_ns - older.stamp_ns;
      const double s = span > 0 ? static_cast<double>(stamp_ns - older.stamp_ns) / static_cast<double>(span) : 0.0;
      return blend(older, newer, s);
    }
  }
  // Older than the whole history: too late to know the body at that time.
  return std::nullopt;
}

core::CameraModel camera_at(const core::CameraConfig& cameras, core::CameraId camera,
                            const motion::MotionSample& body, const core::CameraIntrinsics& intrinsics) {
  const core::TorsoState torso{body.torso_height_mm, body.torso_roll, body.torso_pitch};
  return {intrinsics, core::camera_extrinsics(cameras, camera, torso, body.head_yaw, body.head_pitch)};
}

Eigen::Vector2d self_velocity_at(const motion::MotionHistory& history, core::Nanoseconds stamp_ns,
                                 core::Nanoseconds window_ns) {
  const auto now = body_at(history, stamp_ns);
  const auto before = body_at(history, stamp_ns - window_ns);
  if (!now || !before || now->stamp_ns <= before->stamp_ns) return Eigen::Vector2d::Zero();
  const core::OdometryDelta moved = before->odometry.inverse() * now->odometry;  // in the robot frame then
  const double seconds = static_cast<double>(now->stamp_ns - before->stamp_ns) / static_cast<double>(core::kNanosPerSecond);
  return moved.rotation().inverse() * moved.translation() / seconds;  // in the robot frame now
}

}  // namespace slat::perception

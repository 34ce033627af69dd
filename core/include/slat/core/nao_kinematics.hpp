#pragma once
// The NAO v6 camera chain: where the upper and lower cameras sit relative to
// the robot's ground frame, given the torso's height and sway and the two
// head joints. The offsets are the NAO v6 documentation's, and
// config/cameras.yaml holds them (with the image sizes and fields of view).
//
//   RobotFrame --(0, 0, torso height), Ry(torso pitch) * Rx(torso roll)--> TorsoFrame
//   TorsoFrame --(0, 0, 126.5) neck, Rz(HeadYaw) * Ry(HeadPitch)-------> HeadFrame
//   HeadFrame  --camera offset, Ry(camera pitch)-----------------------> CameraFrame
//
// Positive pitches tilt x downwards (the NAO's sign for HeadPitch: positive
// looks down); a positive torso pitch leans the torso forward, a positive roll
// leans it to the right (towards -y).
#include "slat/core/camera.hpp"
#include "slat/core/frames.hpp"
#include "slat/core/pose3d.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string_view>

namespace slat::core {

enum class CameraId { upper, lower };

/// "upper" or "lower".
std::string_view to_string(CameraId id);

/// The torso relative to the ground frame: the height of the torso frame's
/// origin above the ground and the torso's sway (from the IMU's body angles).
struct TorsoState {
  double height_mm = 335.0;
  double roll = 0.0;
  double pitch = 0.0;
};

/// The angles a camera's pose depends on besides the torso's height: the
/// head's joints and the torso's tilt (rad; head pitch positive looks down).
struct BodyAngles {
  double head_yaw = 0.0;
  double head_pitch = 0.0;
  double torso_roll = 0.0;
  double torso_pitch = 0.0;
};

/// One camera of the head: its image and where it sits on the head.
struct CameraMount {
  CameraIntrinsics intrinsics;
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();  ///< optical centre in HeadFrame
  double pitch = 0.0;                                   ///< rad, positive looks down
};

/// config/cameras.yaml.
struct CameraConfig {
  CameraMount upper;
  CameraMount lower;
  Eigen::Vector3d neck_offset_mm{0.0, 0.0, 126.5};  ///< HeadYaw/HeadPitch axes in TorsoFrame
  double torso_height_mm = 335.0;                   ///< default standing height

  /// The NAO v6 values (what config/cameras.yaml ships with).
  static CameraConfig nao_v6();

  const CameraMount& mount(CameraId id) const { return id == CameraId::upper ? upper : lower; }
  /// A TorsoState at the configured height, upright.
  TorsoState upright() const { return {torso_height_mm, 0.0, 0.0}; }
};

/// Loads config_dir/cameras.yaml, rejecting unknown keys; resolutions must be
/// 640x480 or 320x240, fields of view in (0, 180) degrees.
CameraConfig load_camera_config(const std::filesystem::path& config_dir);

Pose3D<RobotFrame, TorsoFrame> torso_in_robot(const TorsoState& torso);
Pose3D<TorsoFrame, HeadFrame> head_in_torso(double head_yaw, double head_pitch,
                                            const Eigen::Vector3d& neck_offset_mm = {0.0, 0.0, 126.5});
Pose3D<HeadFrame, CameraFrame> camera_in_head(const CameraMount& mount);

/// The camera's pose in the robot's ground frame with the configured mounts.
Pose3D<RobotFrame, CameraFrame> camera_extrinsics(const CameraConfig& config, CameraId camera,
                                                  const TorsoState& torso, double head_yaw,
                                                  double head_pitch);
/// The same with the NAO v6 defaults (CameraConfig::nao_v6()).
Pose3D<RobotFrame, CameraFrame> camera_extrinsics(CameraId camera, const TorsoState& torso,
                                                  double head_yaw, double head_pitch);

/// Intrinsics and extrinsics together.
CameraModel camera_model(const CameraConfig& config, CameraId camera, const TorsoState& torso,
                         double head_yaw, double head_pitch);

}  // namespace slat::core

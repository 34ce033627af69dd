#pragma once
// Coordinate frames as tag types. A point or pose carries its frame in its
// type, so a robot-relative point can never be used as a field point without
// going through a pose that says how the two frames relate.
//
// All frames are right-handed, in millimetres, z up where they are 3D.

namespace slat::core {

/// SPL field: origin at the centre mark, x towards the opponent goal, y to
/// the left when looking along x, z up; the carpet is z = 0.
struct FieldFrame {
  static constexpr const char* name = "field";
};

/// Robot on the ground: origin on the ground between the feet, x forward, y
/// left, z up. Its 2D use is the ground plane (what localization estimates).
struct RobotFrame {
  static constexpr const char* name = "robot";
};

/// Where the robot's odometry integrates: the robot frame at the moment its
/// motion process started. It drifts against the field, so an odometry pose
/// is Pose2D<OdometryFrame, RobotFrame>, never a RobotPose.
struct OdometryFrame {
  static constexpr const char* name = "odometry";
};

/// NAO torso: origin at the torso joint frame, x forward, y left, z up.
struct TorsoFrame {
  static constexpr const char* name = "torso";
};

/// NAO head after the neck yaw and pitch joints: x forward, y left, z up.
struct HeadFrame {
  static constexpr const char* name = "head";
};

/// A camera: origin at the optical centre, x along the optical axis, y left,
/// z up (the robotics convention; the camera model maps it to pixels, where
/// u grows along -y and v along -z).
struct CameraFrame {
  static constexpr const char* name = "camera";
};

}  // namespace slat::core

#pragma once
// Data preprocessing: the camera model at a frame's own time. Head angles and
// torso come from the motion board's history, interpolated to the frame's
// stamp (the frame was exposed between two motion cycles), and go through
// the NAO's kinematic chain.
#include <cstdint>
#include <optional>

#include "slat/core/camera.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/motion/board.hpp"
#include "slat/perception/representations.hpp"

namespace slat::perception {

/// The body at stamp_ns: interpolated between the two history samples around
/// it; the newest sample if the stamp is newer (at most max_extrapolation_ns),
/// nullopt if the history is empty or does not reach back that far.
std::optional<motion::MotionSample> body_at(const motion::MotionHistory& history,
                                            core::Nanoseconds stamp_ns,
                                            core::Nanoseconds max_gap_ns = 100 * core::kNanosPerMilli);

/// The robot's own velocity at stamp_ns (robot frame at that time, mm/s),
/// from the odometry over the window before it; zero where the history does
/// not reach back that far (the gate's v_s, thesis eq. 4.4).
Eigen::Vector2d self_velocity_at(const motion::MotionHistory& history, core::Nanoseconds stamp_ns,
                                 core::Nanoseconds window_ns = 200 * core::kNanosPerMilli);

/// The camera model of one camera for a body state.
core::CameraModel camera_at(const core::CameraConfig& cameras, core::CameraId camera,
                            const motion::MotionSample& body, const core::CameraIntrinsics& intrinsics);

}  // namespace slat::perception

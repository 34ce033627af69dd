#pragma once
// The shared real NAO v6 images (nao-v6-field-poses, outside the repository:
// it has no licence): where the folder is and the head and torso angles of
// each pose from its record.csv. For tests, tools and benchmarks.
#include "slat/core/nao_kinematics.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace slat::perception::preprocessing {

/// One pose's angles (rad) as record.csv gives them: HeadYaw/HeadPitch
/// sensors, and the IMU's body angles X (roll) and Y (pitch).
struct RealRecord {
  double head_yaw = 0;
  double head_pitch = 0;
  double torso_roll = 0;
  double torso_pitch = 0;
};

/// Reads poseN/record.csv (header line + one data line); throws
/// std::runtime_error naming the file and the missing column.
RealRecord read_real_record(const std::filesystem::path& csv);

/// Where the robot stood (field frame, mm): poseN/optitrack.csv's position,
/// averaged over the take's last 2 s (the dataset's README: the start has
/// the operator's hands on the robot), with the field's y the export's -Z.
/// Throws std::runtime_error naming the file when it has no data rows.
core::Point2<core::FieldFrame> read_real_position(const std::filesystem::path& optitrack_csv);

/// $SLAT_REAL_DATA, else fallback; nullopt if that folder has no pose1/.
std::optional<std::filesystem::path> real_data_dir(const std::filesystem::path& fallback);

/// The cameras of the dataset's robot: config_dir/cameras.yaml with the
/// calibration of config_dir/real_data.yaml applied (a pitch correction
/// per camera, which the dataset does not give; `slat-perception-debug
/// --calibrate-pitch` estimates it from the poses' known positions). Throws
/// ConfigError naming file, line and key on bad values.
core::CameraConfig real_camera_config(const std::filesystem::path& config_dir);

/// The camera model of pose n's camera (1-based) with the record's angles.
core::CameraModel real_camera(const core::CameraConfig& config, core::CameraId camera,
                              const RealRecord& record, int width, int height);

}  // namespace slat::perception::preprocessing

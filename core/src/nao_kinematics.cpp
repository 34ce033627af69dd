#include "slat/core/nao_kinematics.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/config.hpp"

#include <string>
#include <vector>

namespace slat::core {

std::string_view to_string(CameraId id) { return id == CameraId::upper ? "upper" : "lower"; }

namespace {

constexpr double kHfovDeg = 56.3;
constexpr double kVfovDeg = 43.7;

CameraMount read_mount(const ConfigNode& root, std::string_view name, const CameraMount& fallback) {
  const auto node = root.optional_child(name);
  if (!node) return fallback;
  CameraMount m = fallback;
  const int width = node->get<int>("width", fallback.intrinsics.width, positive<int>());
  const int height = node->get<int>("height", fallback.intrinsics.height, positive<int>());
  if (!((width == 640 && height == 480) || (width == 320 && height == 240))) {
    node->fail(node->has("width") ? "width" : "height",
               "expected a resolution of 640x480 or 320x240, got " + std::to_string(width) +
                   "x" + std::to_string(height));
  }
  const double hfov = node->get<double>("hfov_deg", rad_to_deg(fallback.intrinsics.hfov()),
                                        in_open(0.0, 180.0));
  const double vfov = node->get<double>("vfov_deg", rad_to_deg(fallback.intrinsics.vfov()),
                                        in_open(0.0, 180.0));
  m.intrinsics = CameraIntrinsics::from_fov(width, height, deg_to_rad(hfov), deg_to_rad(vfov));
  m.offset_mm = node->get<Eigen::Vector3d>("offset_mm", fallback.offset_mm);
  m.pitch = deg_to_rad(
      node->get<double>("pitch_deg", rad_to_deg(fallback.pitch), in_closed(-90.0, 90.0)));
  return m;
}

}  // namespace

CameraConfig CameraConfig::nao_v6() {
  CameraConfig c;
  c.upper.intrinsics =
      CameraIntrinsics::from_fov(640, 480, deg_to_rad(kHfovDeg), deg_to_rad(kVfovDeg));
  c.upper.offset_mm = {58.71, 0.0, 63.64};
  c.upper.pitch = deg_to_rad(1.2);
  c.lower.intrinsics =
      CameraIntrinsics::from_fov(320, 240, deg_to_rad(kHfovDeg), deg_to_rad(kVfovDeg));
  c.lower.offset_mm = {50.71, 0.0, 17.74};
  c.lower.pitch = deg_to_rad(39.7);
  return c;
}

CameraConfig load_camera_config(const std::filesystem::path& config_dir) {
  const ConfigNode root = load_config(config_dir, "cameras.yaml");
  const CameraConfig defaults = CameraConfig::nao_v6();
  CameraConfig c = defaults;
  if (const auto torso = root.optional_child("torso")) {
    c.torso_height_mm = torso->get<double>("height_mm", defaults.torso_height_mm, positive<double>());
  }
  if (const auto neck = root.optional_child("neck")) {
    c.neck_offset_mm = neck->get<Eigen::Vector3d>("offset_mm", defaults.neck_offset_mm);
  }
  c.upper = read_mount(root, "upper", defaults.upper);
  c.lower = read_mount(root, "lower", defaults.lower);
  root.check_no_unknown_keys();
  return c;
}

Pose3D<RobotFrame, TorsoFrame> torso_in_robot(const TorsoState& torso) {
  return {rotation_y(torso.pitch) * rotation_x(torso.roll),
          Eigen::Vector3d(0.0, 0.0, torso.height_mm)};
}

Pose3D<TorsoFrame, HeadFrame> head_in_torso(double head_yaw, double head_pitch,
                                            const Eigen::Vector3d& neck_offset_mm) {
  return {rotation_z(head_yaw) * rotation_y(head_pitch), neck_offset_mm};
}

Pose3D<HeadFrame, CameraFrame> camera_in_head(const CameraMount& mount) {
  return {rotation_y(mount.pitch), mount.offset_mm};
}

Pose3D<RobotFrame, CameraFrame> camera_extrinsics(const CameraConfig& config, CameraId camera,
                                                  const TorsoState& torso, double head_yaw,
                                                  double head_pitch) {
  return torso_in_robot(torso) * head_in_torso(head_yaw, head_pitch, config.neck_offset_mm) *
         camera_in_head(config.mount(camera));
}

Pose3D<RobotFrame, CameraFrame> camera_extrinsics(CameraId camera, const TorsoState& torso,
                                                  double head_yaw, double head_pitch) {
  static const CameraConfig defaults = CameraConfig::nao_v6();
  return camera_extrinsics(defaults, camera, torso, head_yaw, head_pitch);
}

CameraModel camera_model(const CameraConfig& config, CameraId camera, const TorsoState& torso,
                         double head_yaw, double head_pitch) {
  return {config.mount(camera).intrinsics,
          camera_extrinsics(config, camera, torso, head_yaw, head_pitch)};
}

}  // namespace slat::core

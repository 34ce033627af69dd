#pragma once
// What the preprocessing tests share: the shipped field and colour table,
// the renderer, and a rendered view run through the preprocessing.
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/sim/render/renderer.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace preprocessing_test {

namespace pre = slat::perception::preprocessing;
namespace core = slat::core;
namespace render = slat::sim::render;
using slat::perception::ColorClass;
using P2 = core::Point2<core::FieldFrame>;

inline const core::FieldModel& field() {
  static const core::FieldModel f = core::FieldModel::load(SLAT_SOURCE_DIR "/config");
  return f;
}
inline const pre::ColorTable& table() {
  static const pre::ColorTable t = pre::ColorTable::load(SLAT_SOURCE_DIR "/config");
  return t;
}
inline render::Renderer& renderer() {
  static render::Renderer r(field());
  return r;
}

/// A rendered view and what the preprocessing made of it.
struct Shot {
  core::RobotPose pose;
  core::CameraModel camera;
  std::vector<std::uint8_t> yuyv;
  render::Visibility truth;
  pre::PreprocessingOutput out;
};

inline Shot shoot(const core::RobotPose& pose, core::CameraId id, double yaw, double pitch,
                  std::span<const render::RenderRobot> robots = {}, std::uint64_t frame = 1) {
  const core::CameraConfig config = core::CameraConfig::nao_v6();
  Shot s{pose, core::camera_model(config, id, config.upright(), yaw, pitch), {}, {}, {}};
  s.yuyv.resize(render::yuyv_size(s.camera.width(), s.camera.height()));
  render::RenderScene scene;
  scene.robots = robots;
  scene.ball = std::nullopt;
  scene.frame_number = frame;
  renderer().render(scene, render::CameraView::of_robot(pose, s.camera), s.yuyv, &s.truth);
  pre::Preprocessor p(table());
  p.run({s.yuyv, s.camera.width(), s.camera.height()}, s.camera, s.out);
  return s;
}

/// Views across the field (upper camera unless said), as the sim's robots see it.
struct View {
  core::RobotPose pose;
  core::CameraId camera;
  double yaw, pitch;
};
inline std::vector<View> views() {
  using core::deg_to_rad;
  return {{core::RobotPose(1300, 1220, deg_to_rad(-135)), core::CameraId::upper, 0.05, 0.13},
          {core::RobotPose(2790, 0, deg_to_rad(180)), core::CameraId::upper, 0.05, 0.03},
          {core::RobotPose(-1510, -1300, deg_to_rad(45)), core::CameraId::upper, 0.02, 0.17},
          {core::RobotPose(-3000, 0, 0), core::CameraId::upper, 0.4, 0.1},
          {core::RobotPose(0, -2000, deg_to_rad(90)), core::CameraId::upper, -0.3, 0.25},
          {core::RobotPose(-1000, 1500, deg_to_rad(-30)), core::CameraId::lower, 0.0, 0.1},
          {core::RobotPose(3500, 2000, deg_to_rad(-150)), core::CameraId::upper, 0.0, 0.2}};
}

}  // namespace preprocessing_test

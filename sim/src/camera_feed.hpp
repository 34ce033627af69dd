#pragma once
// The sim's hand-off to perception: renders each stack robot's cameras when
// their frame is due and puts the images on the robot's camera board, as a
// NAO's camera driver would. Robots' frames are staggered over the ticks,
// so that no tick renders more than one robot's.
#include <filesystem>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/core/nao_kinematics.hpp"
#include "slat/shm/board_spec.hpp"
#include "slat/shm/camera_image.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/run_output.hpp"
#include "slat/sim/world.hpp"

namespace slat::sim {

/// What one rendered camera frame showed (for the run folder's visibility
/// log and the view events).
struct RenderedView {
  CameraObservation observation;
  nlohmann::json visibility;
};

class CameraFeed {
 public:
  /// frames_dir: where --record-frames puts the upper cameras' grey images (empty: nowhere).
  CameraFeed(const core::FieldModel& field, core::CameraConfig cameras, const Scenario& scenario,
             std::filesystem::path frames_dir);

  /// A stack robot's cameras, written to its camera board (`index` into World::robots()).
  void add_robot(std::size_t index, const shm::BoardName& camera_board);
  /// Renders the cameras whose frame is due at the world's time.
  std::vector<RenderedView> render_due(const World& world);

  std::uint64_t rendered() const { return rendered_; }
  double render_ms_mean() const;

 private:
  struct Robot {
    std::size_t index = 0;
    std::unique_ptr<shm::Writer<shm::CameraBoard>> board;
    double next_frame_s = 0;  // staggered per robot
    double last_head_yaw = 0;
  };
  RenderedView render(const World& world, Robot& r, core::CameraId id, shm::RingWriter<shm::CameraImage>& ring,
                      std::vector<render::RenderRobot>& robots);
  void record_frame(const ScenarioRobot& robot, const shm::CameraImage& image) const;

  core::CameraConfig cameras_;
  const Scenario& scenario_;
  render::Renderer renderer_;
  std::filesystem::path frames_dir_;
  std::vector<Robot> robots_;
  std::uint64_t frame_ = 0;
  std::uint64_t rendered_ = 0;
  core::Nanoseconds render_ns_ = 0;
};

}  // namespace slat::sim

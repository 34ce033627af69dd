#include "camera_feed.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "robot_recorder.hpp"
#include "tick.hpp"

namespace slat::sim {

namespace fs = std::filesystem;


CameraFeed::CameraFeed(const core::FieldModel& field, core::CameraConfig cameras, const Scenario& scenario,
                       fs::path frames_dir)
    : cameras_(std::move(cameras)),
      scenario_(scenario),
      renderer_(field, render::RenderOptions{}),
      frames_dir_(std::move(frames_dir)) {}

void CameraFeed::add_robot(std::size_t index, const shm::BoardName& camera_board) {
  Robot r;
  r.index = index;
  r.board = std::make_unique<shm::Writer<shm::CameraBoard>>(camera_board);
  r.next_frame_s = static_cast<double>(robots_.size()) * kTick_s;  // robot i's first frame in tick i
  robots_.push_back(std::move(r));
}

double CameraFeed::render_ms_mean() const {
  return rendered_ ? core::to_seconds(render_ns_) * 1e3 / static_cast<double>(rendered_) : 0.0;
}

std::vector<RenderedView> CameraFeed::render_due(const World& world) {
  const double t = world.time_s();
  std::vector<RenderedView> views;
  std::vector<render::RenderRobot> robots;
  for (auto& r : robots_) {
    if (t + 1e-9 < r.next_frame_s) continue;
    r.next_frame_s += 1.0 / scenario_.camera_rate_hz;
    const auto& body = world.robots()[r.index].body;
    if (body.stamp_ns == 0) continue;  // no body yet: its motion has not started
    if (robots.empty()) {
      for (const auto& w : world.robots()) robots.push_back({w.pose, w.config.team, w.config.player, true});
    }
    views.push_back(render(world, r, core::CameraId::upper, r.board->entry<"upper">(), robots));
    if (scenario_.lower_camera) views.push_back(render(world, r, core::CameraId::lower, r.board->entry<"lower">(), robots));
    r.last_head_yaw = body.head_yaw;
    ++frame_;
  }
  return views;
}

RenderedView CameraFeed::render(const World& world, Robot& r, core::CameraId id,
                                shm::RingWriter<shm::CameraImage>& ring, std::vector<render::RenderRobot>& robots) {
  const auto& robot = world.robots()[r.index];
  // The true camera: the body as reported, plus its orientation error
  // (perception computes its camera from the report on the motion board).
  const auto& error = robot.camera_error;
  const core::TorsoState torso{robot.body.torso_height_mm, robot.body.torso_roll + error.torso_roll,
                               robot.body.torso_pitch + error.torso_pitch};
  const auto model = core::camera_model(cameras_, id, torso, robot.body.head_yaw + error.head_yaw,
                                        robot.body.head_pitch);
  for (std::size_t i = 0; i < robots.size(); ++i) robots[i].visible = i != r.index;
  // Blur follows how fast the camera turns: the body's turn plus the head's.
  const double head_rate = (robot.body.head_yaw - r.last_head_yaw) * scenario_.camera_rate_hz;
  render::RenderScene scene{robots, world.ball().position, frame_, robot.velocity.omega_rad_s + head_rate};
  const auto start = core::monotonic_ns();
  auto& image = ring.begin();
  image.stamp_ns = robot.body.stamp_ns;
  image.frame_number = frame_;
  image.camera = static_cast<std::uint8_t>(id);
  image.width = static_cast<std::uint16_t>(model.width());
  image.height = static_cast<std::uint16_t>(model.height());
  image.fx = model.intrinsics().fx;
  image.fy = model.intrinsics().fy;
  image.cx = model.intrinsics().cx;
  image.cy = model.intrinsics().cy;
  image.extrinsics = model.extrinsics();
  render::Visibility visibility;
  renderer_.render(scene, render::CameraView::of_robot(robot.pose, model), image.pixels(), &visibility);
  ring.commit(image.stamp_ns);
  render_ns_ += core::monotonic_ns() - start;
  if (!frames_dir_.empty() && id == core::CameraId::upper) record_frame(robot.config, image);
  ++rendered_;
  auto observation = observation_of(visibility, world.time_s(), robot.config.team, robot.config.player,
                                    std::string(core::to_string(id)), frame_);
  auto json = visibility_json(observation, visibility, robot.pose);
  return {std::move(observation), std::move(json)};
}

/// frames/robot_T_P/FRAME.png: the frame's Y channel, for the image
/// baselines of the keyframe experiments.
void CameraFeed::record_frame(const ScenarioRobot& robot, const shm::CameraImage& image) const {
  const auto folder = frames_dir_ / ("robot_" + robot_id(robot.team, robot.player));
  fs::create_directories(folder);
  const cv::Mat yuyv(image.height, image.width, CV_8UC2, const_cast<std::uint8_t*>(image.pixels().data()));
  cv::Mat grey;
  cv::extractChannel(yuyv, grey, 0);
  cv::imwrite((folder / (std::to_string(image.frame_number) + ".png")).string(), grey);
}

}  // namespace slat::sim

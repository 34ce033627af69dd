#include "pipeline.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <type_traits>

#include "keyframe_status.hpp"
#include "slat/perception/camera/camera_at_frame.hpp"
#include "slat/perception/detection/detection.hpp"
#include "slat/perception/preprocessing/color_table.hpp"

namespace slat::perception {

namespace {

using Clock = std::chrono::steady_clock;

float ms_since(Clock::time_point start) {
  return std::chrono::duration<float, std::milli>(Clock::now() - start).count();
}

/// Times the stages of one frame, out of the data path's way.
class StageClock {
 public:
  template <class Work>
  auto time(float StageTiming::*stage, Work&& work) {
    const auto start = Clock::now();
    if constexpr (std::is_void_v<std::invoke_result_t<Work>>) {
      work();
      timing_.*stage += ms_since(start);
    } else {
      auto result = work();
      timing_.*stage += ms_since(start);
      return result;
    }
  }
  StageTiming total() {
    timing_.total_ms = ms_since(start_);
    return timing_;
  }

 private:
  Clock::time_point start_ = Clock::now();
  StageTiming timing_;
};

FrameInfo frame_info(const shm::CameraImage& image, std::uint64_t processed) {
  FrameInfo info;
  info.stamp_ns = image.stamp_ns;
  info.frame_number = image.frame_number;
  info.camera = image.camera;
  info.width = image.width;
  info.height = image.height;
  info.processed = processed;
  info.camera_valid = 1;
  return info;
}

core::YuyvView view_of(const shm::CameraImage& image) { return {image.pixels(), image.width, image.height}; }

}  // namespace

/// The stages of process(), each one step of the data path.
struct Pipeline::Stages {
  Pipeline& p;

  bool preprocess(const shm::CameraImage& image, const core::CameraModel& model) {
    try {
      p.preprocessor_.run(view_of(image), model, p.preprocessed_);
      return true;
    } catch (const preprocessing::FrameError& e) {
      spdlog::warn("frame {}: {}", image.frame_number, e.what());
      return false;
    }
  }

  /// Every frame: localization's prediction. The game state saying the
  /// robot was placed makes this frame a keyframe whatever the odometry
  /// says (it stood still while carried), pending until localization has
  /// had a keyframe.
  void predict(core::Nanoseconds stamp, const motion::MotionSample& body, const TeamInput& team,
               const std::optional<motion::MotionState>& state) {
    if (p.localization_.frame(stamp, body.odometry, team, state)) p.restart_gate_ = true;
    if (p.restart_gate_) p.gate_->restart();
  }

  /// The keyframe gate on this frame's candidates (and, for the image
  /// baselines, its grey image).
  keyframe::GateScore decide(const shm::CameraImage& image, const motion::MotionSample& body,
                             const Eigen::Vector2d& self_velocity) {
    p.gate_moving_ = keyframe::ground_points(p.preprocessed_.objects);
    p.gate_lines_ = keyframe::ground_points(p.preprocessed_.lines);
    keyframe::GateFrame frame{p.gate_moving_, p.gate_lines_, body.odometry, self_velocity, {}};
    if (p.gate_->needs_image()) {
      // YUYV as two 8-bit channels: Y is the first of each pair.
      const cv::Mat yuyv(image.height, image.width, CV_8UC2, const_cast<std::uint8_t*>(image.pixels().data()));
      cv::extractChannel(yuyv, p.grey_, 0);
      frame.grey = p.grey_;
    }
    p.gate_frame_ = frame;
    return p.gate_->decide(frame);
  }

  void detect(const shm::CameraImage& image, const core::CameraModel& model) {
    const auto& pre = p.preprocessed_;
    detection::detect(pre.lines, pre.objects, pre.boundary, model, view_of(image), p.detection_params_,
                      *p.detections_);
  }

  /// What the camera covered: its horizontal field of view around the head's yaw.
  localization::ViewCone view(const motion::MotionSample& body, const core::CameraIntrinsics& intrinsics) const {
    auto cone = p.localization_.default_view();
    cone.centre_bearing_rad = body.head_yaw;
    cone.half_angle_rad = std::atan2(0.5 * intrinsics.width, intrinsics.fx);
    return cone;
  }
};

Pipeline::Pipeline(const PipelineSetup& setup)
    : cameras_(core::load_camera_config(setup.config_dir)),
      camera_(setup.camera),
      preprocessor_(preprocessing::Preprocessor::load(setup.config_dir)),
      detection_params_(detection::DetectionParams::load(setup.config_dir)),
      gate_(keyframe::make_gate(keyframe::load_gate_params(setup.config_dir))),
      detections_(std::make_unique<Detections>()),
      localization_(setup.localization) {}

std::optional<FrameResult> Pipeline::unusable() {
  ++unusable_;
  return std::nullopt;
}

std::optional<FrameResult> Pipeline::process(const Frame& frame, BodyInput& body_input, const TeamInput& team,
                                             std::uint64_t source_dropped) {
  Stages stage{*this};
  StageClock clock;
  const auto& image = *frame.image;
  FrameResult out;
  out.info = frame_info(image, ++processed_);

  // 1. The camera model at the frame's time (no body then: nothing to project).
  const auto body = body_input.at(image.stamp_ns);
  if (!body) return unusable();
  const auto intrinsics = cameras_.mount(camera_).intrinsics.scaled(image.width, image.height);
  const auto model = clock.time(&StageTiming::camera_ms, [&] { return camera_at(cameras_, camera_, *body, intrinsics); });
  // 2. Image preprocessing: the gate's candidates, the boundary.
  if (!clock.time(&StageTiming::preprocessing_ms, [&] { return stage.preprocess(image, model); })) return unusable();
  // 3. Localization's prediction, every frame.
  clock.time(&StageTiming::localization_ms, [&] { stage.predict(image.stamp_ns, *body, team, body_input.state()); });
  // 4. The keyframe gate.
  const auto score = clock.time(&StageTiming::gate_ms, [&] {
    return stage.decide(image, *body, body_input.velocity_at(image.stamp_ns));
  });
  // 5. Object detection, on keyframes only.
  if (score.keyframe) clock.time(&StageTiming::detection_ms, [&] { stage.detect(image, model); });
  if (!frame.still_valid()) {
    // The ring slot was reused while we worked on it: drop the results. A
    // keyframe dropped so is the gate's reference all the same: the next
    // frame is a keyframe instead, or a still view would pass none for long.
    if (score.keyframe) restart_gate_ = true;
    return unusable();
  }
  // 6. Localization's update, on keyframes only.
  const auto view = stage.view(*body, intrinsics);
  if (score.keyframe) {
    clock.time(&StageTiming::localization_ms, [&] { localization_.keyframe(image.stamp_ns, *detections_, view); });
    restart_gate_ = false;
    ++keyframes_;
  }
  // 7. What the frame gave, for the outputs.
  out.info.keyframe = score.keyframe ? 1 : 0;
  out.info.keyframes = keyframes_;
  out.info.dropped = source_dropped + unusable_;
  out.gate = keyframe_status(score, gate_frame_, image.frame_number, last_keyframe_number_);
  out.preprocessed = &preprocessed_;
  out.world = &localization_.world(image.stamp_ns);  // before the team message, which carries its own pose
  if (score.keyframe) {
    last_keyframe_number_ = image.frame_number;
    out.detections = detections_.get();
    out.message = localization_.team_message(image.stamp_ns, *detections_, body->odometry, score.utility, view);
  }
  out.timing = clock.total();
  return out;
}

}  // namespace slat::perception

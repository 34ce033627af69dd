#pragma once
// The path of one camera frame through slat-perception, in the order the
// data flows (pipeline.cpp's process() lists the stages):
//
//   camera model -> preprocessing -> keyframe gate -> detection (keyframes)
//                -> localization -> outputs (the perception board)
//
// Each stage is a library that knows no board; the pipeline hands each what
// it needs and collects what the frame gives (FrameResult) for the outputs.
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "inputs.hpp"
#include "localization_stage.hpp"
#include "slat/core/camera.hpp"
#include "slat/perception/board.hpp"
#include "slat/perception/detection/params.hpp"
#include "slat/perception/keyframe/gate.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/representations.hpp"

namespace slat::perception {

/// What one frame gave, for the perception board.
struct FrameResult {
  FrameInfo info;
  StageTiming timing;
  KeyframeStatus gate;
  const preprocessing::PreprocessingOutput* preprocessed = nullptr;
  const Detections* detections = nullptr;  // keyframes only
  const WorldModel* world = nullptr;
  std::optional<net::TeamMeasurement> message;  // keyframes only
};

/// The stages' configuration (config/*.yaml) and the camera read.
struct PipelineSetup {
  std::filesystem::path config_dir;
  core::CameraId camera = core::CameraId::upper;
  LocalizationSetup localization;
};

class Pipeline {
 public:
  explicit Pipeline(const PipelineSetup& setup);

  /// One frame's way through the stages; none when the frame cannot be used
  /// (no body for its time, a bad image, or overtaken while processed).
  std::optional<FrameResult> process(const Frame& frame, BodyInput& body, const TeamInput& team,
                                     std::uint64_t source_dropped);

 private:
  struct Stages;  // the per-stage helpers of pipeline.cpp
  std::optional<FrameResult> unusable();

  core::CameraConfig cameras_;
  core::CameraId camera_;
  preprocessing::Preprocessor preprocessor_;
  preprocessing::PreprocessingOutput preprocessed_;
  detection::DetectionParams detection_params_;
  std::unique_ptr<keyframe::FrameGate> gate_;
  std::vector<RobotPoint> gate_moving_, gate_lines_;
  cv::Mat grey_;
  keyframe::GateFrame gate_frame_;  // the last frame the gate saw
  bool restart_gate_ = false;       // the robot was placed: the next keyframe is localization's
  std::uint64_t last_keyframe_number_ = 0;
  std::unique_ptr<Detections> detections_;  // 10 KB: not on the stack
  LocalizationStage localization_;
  std::uint64_t processed_ = 0;
  std::uint64_t keyframes_ = 0;
  std::uint64_t unusable_ = 0;  // no motion data, bad frame, or overtaken while processed
};

}  // namespace slat::perception

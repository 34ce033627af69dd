// slat-perception: per camera frame, the camera model at the frame's time,
// image preprocessing, the keyframe gate, and (on keyframes) object
// detection, and localization (odometry prediction every frame, the
// measurement update on keyframes and teammates' messages); everything goes
// to the perception board.
//
// reads:  camera board (or V4L2, or an image folder), motion board (history,
//         and the state's action for the own kick),
//         team board (teammates' messages, GameController state)
// writes: perception board (frame, camera_matrix, boundary, lines, moving,
//         keyframe, detections, world, timing, outgoing)
#include <spdlog/spdlog.h>

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>

#include "localization_stage.hpp"

#include "slat/core/nao_kinematics.hpp"
#include "slat/motion/board.hpp"
#include "slat/perception/board.hpp"
#include "slat/perception/camera/camera_at_frame.hpp"
#include "slat/perception/detection/detection.hpp"
#include "slat/perception/detection/params.hpp"
#include "slat/perception/frames/frame_source.hpp"
#include "slat/perception/keyframe/gate.hpp"
#include "slat/perception/preprocessing/color_table.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/team/team_message.hpp"
#include "slat/runtime/process.hpp"

using namespace slat;

namespace {

struct Options {
  std::string source = "board";  // board, v4l2, folder
  std::string camera = "upper";
  std::string device = "/dev/video0";
  std::filesystem::path folder;
  // Folder frames have no motion board: the body they were taken with.
  double head_yaw = 0, head_pitch = 0, torso_roll = 0, torso_pitch = 0;
  std::vector<double> start_pose;  // x_mm, y_mm, heading_deg (field frame); empty: from the game state
};

std::optional<core::RobotPose> start_pose_of(const Options& o) {
  if (o.start_pose.empty()) return std::nullopt;
  return core::RobotPose(o.start_pose[0], o.start_pose[1], core::deg_to_rad(o.start_pose[2]));
}

float ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// The body a frame was taken with: from the motion board's history at the
/// frame's stamp, or fixed (image folders).
class BodySource {
 public:
  BodySource(runtime::Context& ctx, const Options& o) {
    fixed_.head_yaw = o.head_yaw;
    fixed_.head_pitch = o.head_pitch;
    fixed_.torso_roll = o.torso_roll;
    fixed_.torso_pitch = o.torso_pitch;
    if (o.source == "folder") return;
    auto board = shm::BoardReader::wait_open(ctx.board(std::string(motion::kBoard)), motion::board_layout(),
                                             30 * core::kNanosPerSecond);
    if (!board) throw std::runtime_error("no motion board appeared within 30 s");
    motion_.emplace(std::move(*board));
    history_ = motion_->latest<motion::MotionHistory>("history");
    state_ = motion_->latest<motion::MotionState>("state");
  }

  /// What the body does now (its action: the own kick); none for folders.
  std::optional<motion::MotionState> state() {
    if (!motion_ || !state_.read(state_copy_)) return std::nullopt;
    return state_copy_;
  }

  std::optional<motion::MotionSample> at(core::Nanoseconds stamp) {
    if (!motion_) return fixed_;
    if (!history_.read(history_copy_)) return std::nullopt;
    return perception::body_at(history_copy_, stamp);
  }
  /// The robot's own velocity at the stamp of the last at() (robot frame, mm/s).
  Eigen::Vector2d velocity_at(core::Nanoseconds stamp) const {
    if (!motion_) return Eigen::Vector2d::Zero();
    return perception::self_velocity_at(history_copy_, stamp);
  }

 private:
  motion::MotionSample fixed_;
  std::optional<shm::BoardReader> motion_;
  shm::EntryReader<motion::MotionHistory> history_;
  motion::MotionHistory history_copy_;
  shm::EntryReader<motion::MotionState> state_;
  motion::MotionState state_copy_;
};

std::unique_ptr<perception::FrameSource> open_source(runtime::Context& ctx, const Options& o,
                                                     core::CameraId camera) {
  if (o.source == "v4l2") {
    perception::V4l2Settings settings;
    settings.device = o.device;
    return perception::v4l2_source(settings, camera);
  }
  if (o.source == "folder") return perception::image_folder_source(o.folder, camera);
  return perception::camera_board_source(ctx.board(std::string(shm::kCameraBoard)), camera,
                                         30 * core::kNanosPerSecond);
}

class Pipeline {
 public:
  Pipeline(runtime::Context& ctx, const Options& o)
      : cameras_(core::load_camera_config(ctx.config_dir())),
        camera_(o.camera == "lower" ? core::CameraId::lower : core::CameraId::upper),
        board_(ctx.board(std::string(perception::kBoard)), perception::board_layout()),
        source_(open_source(ctx, o, camera_)),
        body_(ctx, o),
        preprocessor_(perception::preprocessing::Preprocessor::load(ctx.config_dir())),
        detection_params_(perception::detection::DetectionParams::load(ctx.config_dir())),
        gate_params_(perception::keyframe::load_gate_params(ctx.config_dir())),
        gate_(perception::keyframe::make_gate(gate_params_)),
        detections_(std::make_unique<perception::Detections>()),
        localization_(ctx, board_, start_pose_of(o)) {
    ctx.attach(board_);
    frame_out_ = board_.latest<perception::FrameInfo>("frame");
    camera_out_ = board_.latest<perception::CameraMatrix>("camera_matrix");
    boundary_out_ = board_.latest<perception::FieldBoundary>("boundary");
    lines_out_ = board_.latest<perception::LineCandidates>("lines");
    moving_out_ = board_.latest<perception::MovingObjectCandidates>("moving");
    keyframe_out_ = board_.latest<perception::KeyframeStatus>("keyframe");
    detections_out_ = board_.latest<perception::Detections>("detections");
    outgoing_out_ = board_.latest<net::TeamMeasurement>(net::kOutgoingEntry);
    timing_out_ = board_.latest<perception::StageTiming>("timing");
  }

  perception::FrameSource& source() { return *source_; }

  /// Takes the next frame if one comes within timeout.
  bool fetch(core::Nanoseconds timeout) {
    pending_ = source_->next(timeout);
    return pending_.has_value();
  }
  void process_pending() {
    if (pending_) process(*pending_);
    pending_.reset();
  }

 private:
  void process(const perception::Frame& frame) {
    const auto start = std::chrono::steady_clock::now();
    const auto& image = *frame.image;
    perception::FrameInfo info;
    info.stamp_ns = image.stamp_ns;
    info.frame_number = image.frame_number;
    info.camera = image.camera;
    info.width = image.width;
    info.height = image.height;
    info.processed = ++processed_;

    perception::StageTiming timing;
    const auto body = body_.at(image.stamp_ns);
    info.camera_valid = body ? 1 : 0;
    if (!body) {
      // No motion data for the frame's time: no camera model, nothing to project.
      ++unusable_;
      return;
    }
    const auto intrinsics = cameras_.mount(camera_).intrinsics.scaled(image.width, image.height);
    const auto model = perception::camera_at(cameras_, camera_, *body, intrinsics);
    timing.camera_ms = ms_since(start);

    const auto preprocessing_start = std::chrono::steady_clock::now();
    try {
      preprocessor_.run({image.pixels(), image.width, image.height}, model, preprocessed_);
    } catch (const perception::preprocessing::FrameError& e) {
      ++unusable_;
      spdlog::warn("frame {}: {}", image.frame_number, e.what());
      return;
    }
    timing.preprocessing_ms = ms_since(preprocessing_start);

    const auto prediction_start = std::chrono::steady_clock::now();
    // The game state says the robot was placed: this frame is a keyframe
    // whatever the odometry says (it stood still while carried), and stays
    // pending until localization has had a keyframe.
    if (localization_.frame(image.stamp_ns, body->odometry)) restart_gate_ = true;
    if (const auto motion_state = body_.state()) localization_.own_motion(*motion_state);
    if (restart_gate_) gate_->restart();
    timing.localization_ms = ms_since(prediction_start);

    const auto gate_start = std::chrono::steady_clock::now();
    const auto score = gate(image, *body);
    timing.gate_ms = ms_since(gate_start);
    if (score.keyframe) {  // only keyframes go on to object detection and the team
      const auto detection_start = std::chrono::steady_clock::now();
      perception::detection::detect(preprocessed_.lines, preprocessed_.objects, preprocessed_.boundary, model,
                                    {image.pixels(), image.width, image.height}, detection_params_, *detections_);
      timing.detection_ms = ms_since(detection_start);
    }
    if (!frame.still_valid()) {
      ++unusable_;  // the ring slot was reused while we worked on it: drop the results
      // A keyframe dropped so is the gate's reference all the same: the next
      // frame is a keyframe instead, or a still view would pass none for long
      // and nothing would be detected (seen on a loaded host: no detections).
      if (score.keyframe) restart_gate_ = true;
      return;
    }
    info.keyframe = score.keyframe ? 1 : 0;
    if (score.keyframe) ++keyframes_;
    info.keyframes = keyframes_;
    const auto view = view_of(*body, intrinsics);
    if (score.keyframe) {
      const auto update_start = std::chrono::steady_clock::now();
      localization_.keyframe(image.stamp_ns, *detections_, view);
      timing.localization_ms += ms_since(update_start);
      restart_gate_ = false;
    }
    info.dropped = source_->dropped() + unusable_;
    timing.total_ms = ms_since(start);
    camera_out_.write(preprocessed_.camera_matrix, image.stamp_ns);
    boundary_out_.write(preprocessed_.boundary, image.stamp_ns);
    lines_out_.write(preprocessed_.lines, image.stamp_ns);
    moving_out_.write(preprocessed_.objects, image.stamp_ns);
    keyframe_out_.write(status_of(score, image.frame_number), image.stamp_ns);
    localization_.publish(image.stamp_ns);  // before the team message, which carries its own pose
    if (score.keyframe) {
      last_keyframe_number_ = image.frame_number;
      detections_out_.write(*detections_, image.stamp_ns);
      // A penalised robot does not know where it stands: its measurements would mislead the team.
      if (!localization_.penalised()) write_team_message(*body, image.stamp_ns, score.utility, view);
    }
    timing_out_.write(timing, image.stamp_ns);
    frame_out_.write(info, image.stamp_ns);  // last: readers take it as "this frame is complete"
  }

  /// The keyframe gate on this frame's candidates (and, for the image
  /// baselines, its grey image).
  perception::keyframe::GateScore gate(const shm::CameraImage& image, const motion::MotionSample& body) {
    gate_moving_ = perception::keyframe::ground_points(preprocessed_.objects);
    gate_lines_ = perception::keyframe::ground_points(preprocessed_.lines);
    perception::keyframe::GateFrame frame{gate_moving_, gate_lines_, body.odometry,
                                          body_.velocity_at(image.stamp_ns), {}};
    if (gate_->needs_image()) {
      // YUYV as two 8-bit channels: Y is the first of each pair.
      const cv::Mat yuyv(image.height, image.width, CV_8UC2, const_cast<std::uint8_t*>(image.pixels().data()));
      cv::extractChannel(yuyv, grey_, 0);
      frame.grey = grey_;
    }
    gate_frame_ = frame;
    return gate_->decide(frame);
  }

  perception::KeyframeStatus status_of(const perception::keyframe::GateScore& s, std::uint64_t frame_number) const {
    perception::KeyframeStatus out;
    out.frame_number = frame_number;
    out.keyframe_number = last_keyframe_number_;
    out.method = static_cast<std::uint8_t>(s.method);
    out.keyframe = s.keyframe ? 1 : 0;
    out.e = static_cast<float>(s.utility);
    out.threshold = static_cast<float>(s.threshold);
    out.h_mo = static_cast<float>(s.h_mo);
    out.h_so = static_cast<float>(s.h_so);
    out.lambda = static_cast<float>(s.lambda);
    out.background = static_cast<float>(s.moving.background);
    out.outcomes = static_cast<std::uint8_t>(s.moving.outcomes);
    const auto candidates = std::min(s.moving.candidate_probability.size(), out.probability.size());
    out.candidate_count = static_cast<std::uint8_t>(candidates);
    for (std::size_t i = 0; i < candidates; ++i) {
      out.probability[i] = static_cast<float>(s.moving.candidate_probability[i]);
      out.merged[i] = s.moving.merged[i] ? 1 : 0;
    }
    for (const auto& m : s.moving.matches) {
      if (out.match_count == out.matches.size()) break;
      out.matches[out.match_count++] = {static_cast<std::uint8_t>(m.current), static_cast<std::uint8_t>(m.keyframe),
                                        static_cast<float>(m.similarity)};
    }
    out.icp_valid = s.stationary.icp_error_mm ? 1 : 0;
    out.icp_error_mm = static_cast<float>(s.stationary.icp_error_mm.value_or(0.0));
    out.icp_current_to_keyframe_mm = static_cast<float>(s.stationary.current_to_keyframe_mm.value_or(0.0));
    out.icp_keyframe_to_current_mm = static_cast<float>(s.stationary.keyframe_to_current_mm.value_or(0.0));
    out.similarity_so = static_cast<float>(s.stationary.similarity);
    out.icp_iterations = static_cast<std::uint16_t>(s.stationary.icp_iterations);
    out.line_points = static_cast<std::uint16_t>(gate_lines_.size());
    out.self_vx_mm_s = static_cast<float>(gate_frame_.self_velocity.x());
    out.self_vy_mm_s = static_cast<float>(gate_frame_.self_velocity.y());
    out.odometry = gate_frame_.odometry;
    out.odometry_since_keyframe = s.odometry_since_keyframe;
    out.frames_since_keyframe = static_cast<std::uint32_t>(s.frames_since_keyframe);
    return out;
  }

  /// The keyframe's message for the teammates, with the odometry since the
  /// last one, the keyframe's utility e_t, the own kick since the last one and what the camera covered.
  void write_team_message(const motion::MotionSample& body, core::Nanoseconds stamp, double utility,
                          const perception::localization::ViewCone& view) {
    std::optional<core::OdometryDelta> moved;
    // Corrected by the own calibration: the teammates predict this robot
    // with it. (Applied to the whole step since the last message, not per
    // frame: a turn within it mixes forward and lateral scale a little.)
    if (last_message_odometry_) moved = localization_.corrected_odometry(last_message_odometry_->inverse() * body.odometry);
    last_message_odometry_ = body.odometry;
    auto message = perception::team_message(*detections_, stamp, moved, utility, localization_.world().own);
    if (const auto kick = localization_.take_kick_for_message(stamp)) perception::add_kick(message, *kick);
    perception::add_view(message, view);
    outgoing_out_.write(message, stamp);
  }

  /// What the camera covered: its horizontal field of view around the head's yaw.
  perception::localization::ViewCone view_of(const motion::MotionSample& body,
                                             const core::CameraIntrinsics& intrinsics) const {
    auto view = localization_.default_view();
    view.centre_bearing_rad = body.head_yaw;
    view.half_angle_rad = std::atan2(0.5 * intrinsics.width, intrinsics.fx);
    return view;
  }

  core::CameraConfig cameras_;
  core::CameraId camera_;
  shm::BoardWriter board_;
  std::unique_ptr<perception::FrameSource> source_;  // first: a bad device fails at once
  BodySource body_;
  perception::preprocessing::Preprocessor preprocessor_;
  perception::preprocessing::PreprocessingOutput preprocessed_;
  perception::detection::DetectionParams detection_params_;
  perception::keyframe::GateParams gate_params_;
  std::unique_ptr<perception::keyframe::FrameGate> gate_;
  std::vector<perception::RobotPoint> gate_moving_, gate_lines_;
  cv::Mat grey_;
  perception::keyframe::GateFrame gate_frame_;  // the last frame the gate saw
  bool restart_gate_ = false;                     // the robot was placed: the next keyframe is localization's
  std::uint64_t last_keyframe_number_ = 0;
  std::unique_ptr<perception::Detections> detections_;  // 10 KB: not on the stack
  perception::LocalizationStage localization_;
  std::optional<perception::Frame> pending_;
  shm::EntryWriter<perception::FrameInfo> frame_out_;
  shm::EntryWriter<perception::CameraMatrix> camera_out_;
  shm::EntryWriter<perception::FieldBoundary> boundary_out_;
  shm::EntryWriter<perception::LineCandidates> lines_out_;
  shm::EntryWriter<perception::MovingObjectCandidates> moving_out_;
  shm::EntryWriter<perception::KeyframeStatus> keyframe_out_;
  shm::EntryWriter<perception::Detections> detections_out_;
  shm::EntryWriter<net::TeamMeasurement> outgoing_out_;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> last_message_odometry_;
  shm::EntryWriter<perception::StageTiming> timing_out_;
  std::uint64_t processed_ = 0;
  std::uint64_t keyframes_ = 0;
  std::uint64_t unusable_ = 0;  // no motion data, bad frame, or overtaken while processed
};

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-perception", "Perception: camera model, preprocessing, keyframe gate, detection");
  Options o;
  auto& cli = process.cli();
  cli.add_option("--source", o.source, "board (the robot's camera board), v4l2, or folder")
      ->check(CLI::IsMember({"board", "v4l2", "folder"}))
      ->capture_default_str();
  cli.add_option("--camera", o.camera, "upper or lower")->check(CLI::IsMember({"upper", "lower"}));
  cli.add_option("--device", o.device, "V4L2 device (--source v4l2)")->capture_default_str();
  cli.add_option("--folder", o.folder, "JPEG/PNG folder (--source folder)")->check(CLI::ExistingDirectory);
  cli.add_option("--head-yaw", o.head_yaw, "folder frames: HeadYaw (rad)");
  cli.add_option("--head-pitch", o.head_pitch, "folder frames: HeadPitch (rad)");
  cli.add_option("--torso-roll", o.torso_roll, "folder frames: torso roll (rad)");
  cli.add_option("--torso-pitch", o.torso_pitch, "folder frames: torso pitch (rad)");
  cli.add_option("--start-pose", o.start_pose,
                 "known start pose X_MM Y_MM HEADING_DEG (field frame); default: from the game state")
      ->expected(3);
  return process.run(argc, argv, [&](runtime::Context& ctx) {
    if (o.source == "folder" && o.folder.empty()) throw std::invalid_argument("--source folder needs --folder");
    Pipeline pipeline(ctx, o);
    const auto process_frame = [&] { pipeline.process_pending(); };
    if (ctx.lockstep()) {
      // Each tick of the perception phase takes the frame the sim rendered in it.
      ctx.run_periodic(100, runtime::Phase::perception, [&] {
        if (pipeline.fetch(0)) pipeline.process_pending();
      });
    } else if (o.source == "folder") {
      while (!ctx.stop_requested() && pipeline.source().more()) {
        if (pipeline.fetch(0)) pipeline.process_pending();
      }
      ctx.publish();
    } else {
      ctx.run_on_input([&](core::Nanoseconds timeout) { return pipeline.fetch(timeout); }, process_frame);
    }
  });
}

// slat-perception: per camera frame, the camera model at the frame's time,
// image preprocessing, the keyframe gate, and (on keyframes) object
// detection, and localization (odometry prediction every frame, the
// measurement update on keyframes and teammates' messages); everything goes
// to the perception board. The frame's path is pipeline.cpp's process().
//
// reads:  camera board (or V4L2, or an image folder), motion board (history,
//         and the state's action for the own kick),
//         team board (teammates' messages, GameController state)
// writes: perception board (frame, camera_matrix, boundary, lines, moving,
//         keyframe, detections, world, timing, outgoing)
#include "inputs.hpp"
#include "outputs.hpp"
#include "pipeline.hpp"
#include "slat/perception/board.hpp"
#include "slat/runtime/cli_values.hpp"
#include "slat/runtime/process.hpp"

using namespace slat;

namespace {

struct Options {
  perception::SourceOptions source;
  std::vector<double> start_pose;  // x_mm, y_mm, heading_deg (field frame); empty: from the game state
};

void add_options(CLI::App& cli, Options& o) {
  cli.add_option("--source", o.source.source, "board (the robot's camera board), v4l2, or folder")
      ->check(CLI::IsMember({"board", "v4l2", "folder"}))
      ->capture_default_str();
  cli.add_option("--camera", o.source.camera, "upper or lower")->check(CLI::IsMember({"upper", "lower"}));
  cli.add_option("--device", o.source.device, "V4L2 device (--source v4l2)")->capture_default_str();
  cli.add_option("--folder", o.source.folder, "JPEG/PNG folder (--source folder)")->check(CLI::ExistingDirectory);
  runtime::add_body_options(cli, o.source.folder_body, "folder frames");
  cli.add_option("--start-pose", o.start_pose,
                 "known start pose X_MM Y_MM HEADING_DEG (field frame); default: from the game state")
      ->expected(3);
}

/// What localization knows at the start: the known start pose, or (a
/// restart) what the previous perception published on this board.
perception::LocalizationSetup localization_setup(const runtime::Context& ctx, const Options& o,
                                                 shm::Writer<perception::Board>& board) {
  perception::LocalizationSetup setup{ctx.config_dir(), ctx.options().team, ctx.options().player, std::nullopt,
                                      std::nullopt};
  if (!o.start_pose.empty()) {
    setup.start = core::RobotPose(o.start_pose[0], o.start_pose[1], core::deg_to_rad(o.start_pose[2]));
  }
  if (board.board().took_over()) {
    shm::Reader<perception::Board> previous(board.name());
    const auto last = previous.read<"world">();
    setup.resume = last ? last->value.own : perception::PoseEstimate{};
  }
  return setup;
}

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-perception", "Perception: camera model, preprocessing, keyframe gate, detection");
  Options o;
  add_options(process.cli(), o);
  return process.run(argc, argv, [&](runtime::Context& ctx) {
    if (o.source.source == "folder" && o.source.folder.empty()) {
      throw std::invalid_argument("--source folder needs --folder");
    }
    // writes: the perception board
    shm::Writer<perception::Board> board(ctx.board<perception::Board>());
    ctx.attach(board);
    // reads: frames, the body (motion board), the team board
    auto frames = perception::open_frame_source(ctx, o.source);  // first: a bad device fails at once
    perception::BodyInput body(ctx, o.source);
    perception::TeamBoardInput team(ctx.board<net::TeamBoard>());
    perception::Pipeline pipeline({ctx.config_dir(), perception::camera_of(o.source), localization_setup(ctx, o, board)});

    const auto cycle = [&](const perception::Frame& frame) {
      if (const auto result = pipeline.process(frame, body, team.read(), frames->dropped())) {
        perception::write_frame(board, *result);
      }
    };
    std::optional<perception::Frame> pending;
    const auto fetch = [&](core::Nanoseconds timeout) {
      pending = frames->next(timeout);
      return pending.has_value();
    };
    const auto process_pending = [&] {
      if (pending) cycle(*pending);
      pending.reset();
    };
    if (ctx.lockstep()) {
      // Each tick of the perception phase takes the frame the sim rendered in it.
      ctx.run_periodic(100, runtime::Phase::perception, [&] {
        if (fetch(0)) process_pending();
      });
    } else if (o.source.source == "folder") {
      while (!ctx.stop_requested() && frames->more()) {
        if (fetch(0)) process_pending();
      }
      ctx.publish();
    } else {
      ctx.run_on_input(fetch, process_pending);
    }
  });
}

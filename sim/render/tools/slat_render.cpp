// slat-render: renders one synthetic NAO camera image to PNG.
//
//   slat-render --pose 1300,1220,-135 --head-pitch 0.126 --camera upper -o top.png
//   slat-render ... --compare real.jpg -o side_by_side.png --stats
//
// Poses in mm and degrees, head and torso angles in radians (as the NAO's
// sensors report them). --stats prints the mean Y/U/V of carpet and line
// pixels (and of the --compare image, classified the same way).
#include "slat/runtime/cli_values.hpp"
#include "slat/core/camera.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace slat;

struct Stats {
  double carpet[3] = {0, 0, 0};
  double line[3] = {0, 0, 0};
  long carpet_n = 0;
  long line_n = 0;
  double carpet_sd_y = 0.0;
};

/// The same classifier as docs/renders/README.md: carpet is greenish
/// (U < 120, V < 125, Y > 30), line is bright and grey (Y > 160, |U-128|,
/// |V-128| < 16), counted from row first_row down.
/// yuv: 3 channels Y, U, V.
Stats statistics(const cv::Mat& yuv, int first_row) {
  Stats s;
  double y2 = 0.0;
  for (int r = std::max(0, first_row); r < yuv.rows; ++r) {
    for (int c = 0; c < yuv.cols; ++c) {
      const auto p = yuv.at<cv::Vec3b>(r, c);
      if (p[1] < 120 && p[2] < 125 && p[0] > 30) {
        for (int i = 0; i < 3; ++i) s.carpet[i] += p[i];
        y2 += p[0] * p[0];
        ++s.carpet_n;
      } else if (p[0] > 160 && std::abs(p[1] - 128) < 16 && std::abs(p[2] - 128) < 16) {
        for (int i = 0; i < 3; ++i) s.line[i] += p[i];
        ++s.line_n;
      }
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (s.carpet_n > 0) s.carpet[i] /= static_cast<double>(s.carpet_n);
    if (s.line_n > 0) s.line[i] /= static_cast<double>(s.line_n);
  }
  if (s.carpet_n > 0) {
    s.carpet_sd_y = std::sqrt(std::max(0.0, y2 / static_cast<double>(s.carpet_n) - s.carpet[0] * s.carpet[0]));
  }
  return s;
}

void print(const char* name, const Stats& s) {
  std::printf("%-8s carpet n=%7ld Y/U/V %5.1f %5.1f %5.1f (sd Y %4.1f)   line n=%6ld Y/U/V %5.1f %5.1f %5.1f\n",
              name, s.carpet_n, s.carpet[0], s.carpet[1], s.carpet[2], s.carpet_sd_y, s.line_n,
              s.line[0], s.line[1], s.line[2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slat-render: one synthetic NAO camera image to PNG"};
  std::string config_dir = core::kDefaultConfigDir;
  std::string pose_text = "0,0,0";
  std::string camera_name = "upper";
  double head_yaw = 0.0, head_pitch = 0.0, torso_roll = 0.0, torso_pitch = 0.0;
  double torso_height = 0.0;
  int width = 0, height = 0;
  std::string ball_text;
  std::vector<std::string> robot_texts;
  std::string out = "render.png";
  std::string compare;
  std::uint64_t frame = 0;
  double turn_rate = 0.0;
  bool no_noise = false, no_clutter = false, stats = false;
  int stats_row = 0;
  std::uint32_t seed = 1;
  app.add_option("--config-dir", config_dir, "folder with field.yaml and cameras.yaml");
  app.add_option("--pose", pose_text, "robot pose x,y (mm), heading (deg)");
  app.add_option("--camera", camera_name, "upper or lower")->check(CLI::IsMember({"upper", "lower"}));
  app.add_option("--head-yaw", head_yaw, "HeadYaw (rad)");
  app.add_option("--head-pitch", head_pitch, "HeadPitch (rad, positive looks down)");
  app.add_option("--torso-roll", torso_roll, "torso roll (rad)");
  app.add_option("--torso-pitch", torso_pitch, "torso pitch (rad)");
  app.add_option("--torso-height", torso_height, "torso height (mm; default from cameras.yaml)");
  app.add_option("--width", width, "image width (default from cameras.yaml)");
  app.add_option("--height", height, "image height");
  app.add_option("--ball", ball_text, "ball x,y (mm); default none");
  app.add_option("--robot", robot_texts, "another robot x,y,heading_deg[,team[,player]] (repeatable)");
  app.add_option("-o,--out", out, "PNG to write");
  app.add_option("--compare", compare, "an image to put to the right of the render");
  app.add_option("--frame", frame, "frame number (noise pattern)");
  app.add_option("--turn-rate", turn_rate, "head turn rate (rad/s) for motion blur");
  app.add_option("--seed", seed, "texture, light and clutter layout");
  app.add_flag("--no-noise", no_noise, "no sensor noise");
  app.add_flag("--no-clutter", no_clutter, "no walls' posters, people, boxes");
  app.add_flag("--stats", stats, "print carpet and line colour statistics");
  app.add_option("--stats-row", stats_row, "first image row the statistics count");
  CLI11_PARSE(app, argc, argv);

  try {
    const core::FieldModel field = core::FieldModel::load(config_dir);
    const core::CameraConfig cameras = core::load_camera_config(config_dir);
    const auto id = camera_name == "upper" ? core::CameraId::upper : core::CameraId::lower;
    core::CameraConfig config = cameras;
    if (width > 0 && height > 0) {
      auto& m = id == core::CameraId::upper ? config.upper : config.lower;
      m.intrinsics = m.intrinsics.scaled(width, height);
    }
    core::TorsoState torso = config.upright();
    if (torso_height > 0.0) torso.height_mm = torso_height;
    torso.roll = torso_roll;
    torso.pitch = torso_pitch;
    const auto p = runtime::parse_numbers(pose_text, 3, 3, "--pose");
    const core::RobotPose pose(p[0], p[1], core::deg_to_rad(p[2]));
    const core::CameraModel camera = core::camera_model(config, id, torso, head_yaw, head_pitch);
    const auto view = sim::render::CameraView::of_robot(pose, camera);

    std::vector<sim::render::RenderRobot> robots;
    for (const auto& text : robot_texts) {
      const auto r = runtime::parse_numbers(text, 3, 5, "--robot");
      robots.push_back({core::RobotPose(r[0], r[1], core::deg_to_rad(r[2])),
                        r.size() > 3 ? static_cast<int>(r[3]) : 1,
                        r.size() > 4 ? static_cast<int>(r[4]) : static_cast<int>(robots.size() + 1)});
    }
    sim::render::RenderScene scene;
    scene.robots = robots;
    scene.ball = std::nullopt;
    if (!ball_text.empty()) {
      const auto b = runtime::parse_numbers(ball_text, 2, 2, "--ball");
      scene.ball = core::Point2<core::FieldFrame>(b[0], b[1]);
    }
    scene.frame_number = frame;
    scene.turn_rate_rad_s = turn_rate;

    sim::render::RenderOptions options;
    options.noise = !no_noise;
    options.clutter = !no_clutter;
    options.seed = seed;
    sim::render::Renderer renderer(field, options);
    std::vector<std::uint8_t> yuyv(sim::render::yuyv_size(camera.width(), camera.height()));
    sim::render::Visibility truth;
    renderer.render(scene, view, yuyv, &truth);
    cv::Mat bgr = sim::render::yuyv_to_bgr(yuyv, camera.width(), camera.height());

    if (stats) print("render", statistics(sim::render::yuyv_to_yuv(yuyv, camera.width(), camera.height()), stats_row));
    if (!compare.empty()) {
      cv::Mat real = cv::imread(compare);
      if (real.empty()) {
        std::cerr << "slat-render: cannot read " << compare << "\n";
        return 1;
      }
      if (stats) {
        const int row = stats_row * real.rows / std::max(1, bgr.rows);
        // A JPEG's YCbCr is the NAO's full-range YUV.
        cv::Mat ycrcb;
        cv::cvtColor(real, ycrcb, cv::COLOR_BGR2YCrCb);
        cv::Mat planes[3];
        cv::split(ycrcb, planes);
        std::swap(planes[1], planes[2]);
        cv::Mat yuv;
        cv::merge(planes, 3, yuv);
        print("compare", statistics(yuv, row));
      }
      cv::Mat scaled;
      cv::resize(real, scaled, bgr.size());
      cv::hconcat(bgr, scaled, bgr);
    }
    if (!cv::imwrite(out, bgr)) {
      std::cerr << "slat-render: cannot write " << out << "\n";
      return 1;
    }
    std::printf("%s: %dx%d, camera at (%.0f, %.0f, %.0f) mm; visible: %zu robots, %s, %zu line points, %zu landmarks\n",
                out.c_str(), camera.width(), camera.height(), view.camera_in_field.translation().x(),
                view.camera_in_field.translation().y(), view.camera_in_field.translation().z(),
                truth.robots.size(), truth.ball ? "ball" : "no ball", truth.line_points.size(),
                truth.landmarks.size());
  } catch (const std::exception& e) {
    std::cerr << "slat-render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

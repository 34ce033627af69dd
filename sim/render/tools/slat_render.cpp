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

/// The command line's values.
struct Options {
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
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--config-dir", o.config_dir, "folder with field.yaml and cameras.yaml");
  app.add_option("--pose", o.pose_text, "robot pose x,y (mm), heading (deg)");
  app.add_option("--camera", o.camera_name, "upper or lower")->check(CLI::IsMember({"upper", "lower"}));
  app.add_option("--head-yaw", o.head_yaw, "HeadYaw (rad)");
  app.add_option("--head-pitch", o.head_pitch, "HeadPitch (rad, positive looks down)");
  app.add_option("--torso-roll", o.torso_roll, "torso roll (rad)");
  app.add_option("--torso-pitch", o.torso_pitch, "torso pitch (rad)");
  app.add_option("--torso-height", o.torso_height, "torso height (mm; default from cameras.yaml)");
  app.add_option("--width", o.width, "image width (default from cameras.yaml)");
  app.add_option("--height", o.height, "image height");
  app.add_option("--ball", o.ball_text, "ball x,y (mm); default none");
  app.add_option("--robot", o.robot_texts, "another robot x,y,heading_deg[,team[,player]] (repeatable)");
  app.add_option("-o,--out", o.out, "PNG to write");
  app.add_option("--compare", o.compare, "an image to put to the right of the render");
  app.add_option("--frame", o.frame, "frame number (noise pattern)");
  app.add_option("--turn-rate", o.turn_rate, "head turn rate (rad/s) for motion blur");
  app.add_option("--seed", o.seed, "texture, light and clutter layout");
  app.add_flag("--no-noise", o.no_noise, "no sensor noise");
  app.add_flag("--no-clutter", o.no_clutter, "no walls' posters, people, boxes");
  app.add_flag("--stats", o.stats, "print carpet and line colour statistics");
  app.add_option("--stats-row", o.stats_row, "first image row the statistics count");
}

/// The camera of the robot at --pose with the head and torso of the options.
core::CameraModel camera_of(const Options& o) {
  const core::CameraConfig cameras = core::load_camera_config(o.config_dir);
  const auto id = o.camera_name == "upper" ? core::CameraId::upper : core::CameraId::lower;
  core::CameraConfig config = cameras;
  if (o.width > 0 && o.height > 0) {
    auto& m = id == core::CameraId::upper ? config.upper : config.lower;
    m.intrinsics = m.intrinsics.scaled(o.width, o.height);
  }
  core::TorsoState torso = config.upright();
  if (o.torso_height > 0.0) torso.height_mm = o.torso_height;
  torso.roll = o.torso_roll;
  torso.pitch = o.torso_pitch;
  return core::camera_model(config, id, torso, o.head_yaw, o.head_pitch);
}

std::vector<sim::render::RenderRobot> robots_of(const Options& o) {
  std::vector<sim::render::RenderRobot> robots;
  for (const auto& text : o.robot_texts) {
    const auto r = runtime::parse_numbers(text, 3, 5, "--robot");
    robots.push_back({core::RobotPose(r[0], r[1], core::deg_to_rad(r[2])),
                      r.size() > 3 ? static_cast<int>(r[3]) : 1,
                      r.size() > 4 ? static_cast<int>(r[4]) : static_cast<int>(robots.size() + 1)});
  }
  return robots;
}

/// The --compare image put to the right of bgr (and its statistics with
/// --stats); false if it cannot be read.
bool append_compare(const Options& o, cv::Mat& bgr) {
  cv::Mat real = cv::imread(o.compare);
  if (real.empty()) {
    std::cerr << "slat-render: cannot read " << o.compare << "\n";
    return false;
  }
  if (o.stats) {
    const int row = o.stats_row * real.rows / std::max(1, bgr.rows);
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
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slat-render: one synthetic NAO camera image to PNG"};
  Options o;
  add_options(app, o);
  CLI11_PARSE(app, argc, argv);

  try {
    const core::FieldModel field = core::FieldModel::load(o.config_dir);
    const core::CameraModel camera = camera_of(o);
    const auto p = runtime::parse_numbers(o.pose_text, 3, 3, "--pose");
    const core::RobotPose pose(p[0], p[1], core::deg_to_rad(p[2]));
    const auto view = sim::render::CameraView::of_robot(pose, camera);

    const std::vector<sim::render::RenderRobot> robots = robots_of(o);
    sim::render::RenderScene scene;
    scene.robots = robots;
    scene.ball = std::nullopt;
    if (!o.ball_text.empty()) {
      const auto b = runtime::parse_numbers(o.ball_text, 2, 2, "--ball");
      scene.ball = core::Point2<core::FieldFrame>(b[0], b[1]);
    }
    scene.frame_number = o.frame;
    scene.turn_rate_rad_s = o.turn_rate;

    sim::render::RenderOptions options;
    options.noise = !o.no_noise;
    options.clutter = !o.no_clutter;
    options.seed = o.seed;
    sim::render::Renderer renderer(field, options);
    std::vector<std::uint8_t> yuyv(sim::render::yuyv_size(camera.width(), camera.height()));
    sim::render::Visibility truth;
    renderer.render(scene, view, yuyv, &truth);
    cv::Mat bgr = sim::render::yuyv_to_bgr(yuyv, camera.width(), camera.height());

    if (o.stats) print("render", statistics(sim::render::yuyv_to_yuv(yuyv, camera.width(), camera.height()), o.stats_row));
    if (!o.compare.empty() && !append_compare(o, bgr)) return 1;
    if (!cv::imwrite(o.out, bgr)) {
      std::cerr << "slat-render: cannot write " << o.out << "\n";
      return 1;
    }
    std::printf("%s: %dx%d, camera at (%.0f, %.0f, %.0f) mm; visible: %zu robots, %s, %zu line points, %zu landmarks\n",
                o.out.c_str(), camera.width(), camera.height(), view.camera_in_field.translation().x(),
                view.camera_in_field.translation().y(), view.camera_in_field.translation().z(),
                truth.robots.size(), truth.ball ? "ball" : "no ball", truth.line_points.size(),
                truth.landmarks.size());
  } catch (const std::exception& e) {
    std::cerr << "slat-render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

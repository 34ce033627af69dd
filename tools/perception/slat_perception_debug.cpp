// slat-perception-debug: runs image preprocessing on one frame (an image
// file, a pose of the real dataset, or a sim render) and writes a PNG with
// the horizon (cyan), field boundary (yellow), line candidates (red) and
// moving-object boxes (magenta, foot point blue) drawn on it, plus the class
// image when asked. Prints a summary, or --json.
#include "slat/runtime/cli_values.hpp"
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>

namespace pre = slat::perception::preprocessing;
namespace core = slat::core;
namespace render = slat::sim::render;

namespace {

cv::Mat draw(const cv::Mat& bgr, const core::CameraModel& camera, const pre::PreprocessingOutput& r) {
  cv::Mat out = bgr.clone();
  const auto& m = r.camera_matrix;
  if (std::abs(m.horizon_v_left) < 1e5f) {
    cv::line(out, {0, static_cast<int>(m.horizon_v_left)},
             {camera.width() - 1, static_cast<int>(m.horizon_v_right)}, {255, 255, 0}, 1);
  }
  for (std::size_t i = 1; i < r.boundary.count; ++i) {
    const auto& a = r.boundary.points[i - 1];
    const auto& b = r.boundary.points[i];
    cv::line(out, {static_cast<int>(a.u), static_cast<int>(a.v)},
             {static_cast<int>(b.u), static_cast<int>(b.v)}, {0, 255, 255}, 2);
  }
  for (std::size_t i = 0; i < r.lines.count; ++i) {
    const auto& p = r.lines.points[i].pixel;
    cv::circle(out, {static_cast<int>(std::lround(p.u)), static_cast<int>(std::lround(p.v))}, 2,
               {0, 0, 255}, cv::FILLED);
  }
  for (std::size_t i = 0; i < r.objects.count; ++i) {
    const auto& c = r.objects.candidates[i];
    cv::rectangle(out, {c.u0, c.v0}, {c.u1, c.v1}, {255, 0, 255}, 2);
    cv::circle(out, {static_cast<int>(c.foot.u), static_cast<int>(c.foot.v)}, 4, {255, 0, 0},
               cv::FILLED);
  }
  return out;
}

cv::Mat class_image(const pre::ClassImage& c) {
  cv::Mat out(c.height, c.width * 2, CV_8UC3);
  const cv::Vec3b colours[4] = {{80, 80, 200}, {0, 160, 0}, {255, 255, 255}, {0, 0, 0}};
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width * 2; ++u) {
      out.at<cv::Vec3b>(v, u) = colours[static_cast<int>(c.at(u / 2, v))];
    }
  }
  return out;
}

nlohmann::json summary(const pre::PreprocessingOutput& r) {
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < r.objects.count; ++i) {
    const auto& c = r.objects.candidates[i];
    objects.push_back({{"box", {c.u0, c.v0, c.u1, c.v1}},
                       {"foot", {c.foot.u, c.foot.v}},
                       {"ground_mm", {c.ground.x, c.ground.y}},
                       {"ground_valid", c.ground_valid != 0},
                       {"cuts_boundary", c.cuts_boundary != 0},
                       {"pixels", c.pixel_count},
                       {"white_share", c.white_share},
                       {"black_share", c.black_share}});
  }
  nlohmann::json boundary = nlohmann::json::array();
  for (std::size_t i = 0; i < r.boundary.count; ++i) {
    boundary.push_back({r.boundary.points[i].u, r.boundary.points[i].v});
  }
  return {{"horizon", {r.camera_matrix.horizon_v_left, r.camera_matrix.horizon_v_right}},
          {"boundary_valid", r.boundary.valid != 0},
          {"boundary", boundary},
          {"line_candidates", r.lines.count},
          {"moving_objects", objects},
          {"ms", {{"segmentation", r.segmentation_ms}, {"boundary", r.boundary_ms},
                  {"lines", r.lines_ms}, {"objects", r.objects_ms}}}};
}

struct Frame {
  std::string name;
  cv::Mat bgr;
  std::vector<std::uint8_t> yuyv;
  core::CameraModel camera;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs image preprocessing on one frame and draws what it found"};
  std::string config_dir = core::kDefaultConfigDir;
  std::string image, out_dir = "build/perception-debug", pose_text = "0,0,0", camera_name = "upper";
  std::string ball_text;
  std::vector<std::string> robot_texts;
  int real_pose = 0;
  std::string real_dir;
  double head_yaw = 0, head_pitch = 0, torso_roll = 0, torso_pitch = 0;
  bool json = false, classes = false;
  std::uint64_t frame_number = 0;
  app.add_option("--config-dir", config_dir, "folder with color_table.yaml, cameras.yaml, field.yaml");
  app.add_option("--image", image, "an image file (JPEG/PNG, BGR) instead of a render");
  app.add_option("--real", real_pose, "pose 1-5 of the real dataset (both cameras)");
  app.add_option("--real-dir", real_dir, "the dataset folder (default $SLAT_REAL_DATA or ../shared/...)");
  app.add_option("--pose", pose_text, "render: robot pose x,y (mm), heading (deg)");
  app.add_option("--camera", camera_name, "upper or lower")->check(CLI::IsMember({"upper", "lower"}));
  app.add_option("--head-yaw", head_yaw, "HeadYaw (rad)");
  app.add_option("--head-pitch", head_pitch, "HeadPitch (rad, positive looks down)");
  app.add_option("--torso-roll", torso_roll, "torso roll (rad)");
  app.add_option("--torso-pitch", torso_pitch, "torso pitch (rad)");
  app.add_option("--ball", ball_text, "render: ball x,y (mm)");
  app.add_option("--robot", robot_texts, "render: another robot x,y,heading_deg[,team] (repeatable)");
  app.add_option("--frame", frame_number, "render: frame number (noise)");
  app.add_option("-o,--out-dir", out_dir, "folder for the PNGs");
  app.add_flag("--json", json, "print the result as JSON");
  app.add_flag("--classes", classes, "also write the colour classes");
  CLI11_PARSE(app, argc, argv);

  try {
    const pre::ColorTable table = pre::ColorTable::load(config_dir);
    const core::CameraConfig cameras = core::load_camera_config(config_dir);
    const auto id = camera_name == "upper" ? core::CameraId::upper : core::CameraId::lower;
    std::vector<Frame> frames;
    const auto from_file = [&](const std::string& path, const std::string& name,
                               core::CameraId cam, const pre::RealRecord& rec) {
      Frame f;
      f.name = name;
      f.bgr = cv::imread(path, cv::IMREAD_COLOR);
      if (f.bgr.empty() || f.bgr.cols % 2 != 0) throw std::runtime_error(path + ": cannot read an even-width image");
      f.camera = pre::real_camera(cameras, cam, rec, f.bgr.cols, f.bgr.rows);
      f.yuyv.resize(render::yuyv_size(f.bgr.cols, f.bgr.rows));
      render::bgr_to_yuyv(f.bgr, f.yuyv);
      frames.push_back(std::move(f));
    };
    if (real_pose > 0) {
      const auto dir = real_dir.empty()
                           ? pre::real_data_dir("../shared/datasets/nao-v6-field-poses")
                           : std::optional<std::filesystem::path>(real_dir);
      if (!dir) throw std::runtime_error("no real dataset (set SLAT_REAL_DATA or --real-dir)");
      const auto pose_dir = *dir / ("pose" + std::to_string(real_pose));
      const auto rec = pre::read_real_record(pose_dir / "record.csv");
      from_file((pose_dir / "imagetop.jpg").string(), "real" + std::to_string(real_pose) + "_upper",
                core::CameraId::upper, rec);
      from_file((pose_dir / "imagebottom.jpg").string(),
                "real" + std::to_string(real_pose) + "_lower", core::CameraId::lower, rec);
    } else if (!image.empty()) {
      from_file(image, std::filesystem::path(image).stem().string(), id,
                {head_yaw, head_pitch, torso_roll, torso_pitch});
    } else {
      const core::FieldModel field = core::FieldModel::load(config_dir);
      core::TorsoState torso = cameras.upright();
      torso.roll = torso_roll;
      torso.pitch = torso_pitch;
      const auto p = slat::runtime::parse_numbers(pose_text, 3, 3, "--pose");
      const core::RobotPose pose(p[0], p[1], core::deg_to_rad(p[2]));
      Frame f;
      f.name = "render_" + camera_name;
      f.camera = core::camera_model(cameras, id, torso, head_yaw, head_pitch);
      std::vector<render::RenderRobot> robots;
      for (const auto& text : robot_texts) {
        const auto r = slat::runtime::parse_numbers(text, 3, 4, "--robot");
        robots.push_back({core::RobotPose(r[0], r[1], core::deg_to_rad(r[2])),
                          r.size() > 3 ? static_cast<int>(r[3]) : 1,
                          static_cast<int>(robots.size() + 1)});
      }
      render::RenderScene scene;
      scene.robots = robots;
      scene.ball = std::nullopt;
      if (!ball_text.empty()) {
        const auto b = slat::runtime::parse_numbers(ball_text, 2, 2, "--ball");
        scene.ball = core::Point2<core::FieldFrame>(b[0], b[1]);
      }
      scene.frame_number = frame_number;
      render::Renderer renderer(field);
      f.yuyv.resize(render::yuyv_size(f.camera.width(), f.camera.height()));
      renderer.render(scene, render::CameraView::of_robot(pose, f.camera), f.yuyv);
      f.bgr = render::yuyv_to_bgr(f.yuyv, f.camera.width(), f.camera.height());
      frames.push_back(std::move(f));
    }
    std::filesystem::create_directories(out_dir);
    pre::Preprocessor preprocessor = pre::Preprocessor::load(config_dir);
    nlohmann::json all = nlohmann::json::object();
    for (const Frame& f : frames) {
      pre::PreprocessingOutput result;
      preprocessor.run({f.yuyv, f.camera.width(), f.camera.height()}, f.camera, result);
      const auto png = std::filesystem::path(out_dir) / (f.name + ".png");
      if (!cv::imwrite(png.string(), draw(f.bgr, f.camera, result))) {
        throw std::runtime_error("cannot write " + png.string());
      }
      if (classes) {
        cv::imwrite((std::filesystem::path(out_dir) / (f.name + "_classes.png")).string(),
                    class_image(preprocessor.classes()));
      }
      all[f.name] = summary(result);
      if (!json) {
        std::cout << png.string() << ": boundary " << (result.boundary.valid ? "valid" : "none")
                  << ", " << result.lines.count << " line candidates, " << result.objects.count
                  << " moving-object candidates\n";
      }
    }
    if (json) std::cout << all.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "slat-perception-debug: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

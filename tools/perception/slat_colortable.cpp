// slat-colortable: builds config/color_table.yaml from images.
//   automatic:  the field's dominant green from a U, V histogram of the
//               pixels below the horizon (horizon from the camera angles)
//   labelled:   a label mask IMAGE.labels.png next to an image (green = field,
//               white = white, blue = black, red = other; anything else is
//               unlabelled), or --rect CLASS:u0,v0,u1,v1 on every image.
// Prints the YAML (or --json with the statistics), or writes it with -o.
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/preprocessing/calibration.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace pre = slat::perception::preprocessing;
namespace core = slat::core;
namespace render = slat::sim::render;
using slat::perception::ColorClass;

namespace {

struct Image {
  std::string name;
  cv::Mat yuv;  // full-resolution Y, U, V
  core::CameraModel camera;
  std::filesystem::path labels;  // mask, if any
};

cv::Mat bgr_to_yuv(const cv::Mat& bgr) {
  // A JPEG's YCbCr is the NAO's full-range YUV; OpenCV orders it Y, Cr, Cb.
  cv::Mat ycrcb;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  std::vector<cv::Mat> p;
  cv::split(ycrcb, p);
  std::swap(p[1], p[2]);
  cv::Mat yuv;
  cv::merge(p, yuv);
  return yuv;
}

pre::YuvSample at(const cv::Mat& yuv, int u, int v) {
  const auto& px = yuv.at<cv::Vec3b>(v, u);
  return {px[0], px[1], px[2]};
}

ColorClass parse_class(const std::string& name) {
  if (name == "field") return ColorClass::field;
  if (name == "white") return ColorClass::white;
  if (name == "black") return ColorClass::black;
  if (name == "other") return ColorClass::other;
  throw CLI::ValidationError("--rect", "class '" + name + "' is not field, white, black or other");
}

struct Rect {
  ColorClass cls;
  int u0, v0, u1, v1;
};

Rect parse_rect(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw CLI::ValidationError("--rect", "expected CLASS:u0,v0,u1,v1, got '" + text + "'");
  Rect r{parse_class(text.substr(0, colon)), 0, 0, 0, 0};
  std::stringstream ss(text.substr(colon + 1));
  char c1 = 0, c2 = 0, c3 = 0;
  if (!(ss >> r.u0 >> c1 >> r.v0 >> c2 >> r.u1 >> c3 >> r.v1) || r.u1 < r.u0 || r.v1 < r.v0) {
    throw CLI::ValidationError("--rect", "expected CLASS:u0,v0,u1,v1 with u0<=u1, v0<=v1, got '" + text + "'");
  }
  return r;
}

std::optional<ColorClass> label_of(const cv::Vec3b& bgr) {
  const auto is = [&](int b, int g, int r) { return bgr[0] == b && bgr[1] == g && bgr[2] == r; };
  if (is(0, 255, 0)) return ColorClass::field;
  if (is(255, 255, 255)) return ColorClass::white;
  if (is(255, 0, 0)) return ColorClass::black;
  if (is(0, 0, 255)) return ColorClass::other;
  return std::nullopt;
}

nlohmann::json stats_json(const pre::ChannelStats& s) {
  return {{"count", s.count}, {"p01_yuv", s.p01}, {"p50_yuv", s.p50}, {"p99_yuv", s.p99}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Builds the colour table (config/color_table.yaml) from images"};
  std::string config_dir = core::kDefaultConfigDir, out, camera_name = "upper", real_dir;
  std::vector<std::string> images, rects;
  std::vector<int> real_poses;
  bool use_render = false, json = false;
  double head_yaw = 0, head_pitch = 0, torso_roll = 0, torso_pitch = 0;
  app.add_option("--config-dir", config_dir, "folder with cameras.yaml (and field.yaml for --render)");
  app.add_option("--image", images, "an image (JPEG/PNG); a mask IMAGE.labels.png next to it is used");
  app.add_option("--real", real_poses, "poses 1-5 of the real dataset (both cameras)")->check(CLI::Range(1, 5));
  app.add_option("--real-dir", real_dir, "the dataset folder (default $SLAT_REAL_DATA)");
  app.add_flag("--render", use_render, "add sim renders at the real dataset's poses 1, 2, 4");
  app.add_option("--camera", camera_name, "--image: upper or lower")->check(CLI::IsMember({"upper", "lower"}));
  app.add_option("--head-yaw", head_yaw, "--image: HeadYaw (rad)");
  app.add_option("--head-pitch", head_pitch, "--image: HeadPitch (rad)");
  app.add_option("--torso-roll", torso_roll, "--image: torso roll (rad)");
  app.add_option("--torso-pitch", torso_pitch, "--image: torso pitch (rad)");
  app.add_option("--rect", rects, "CLASS:u0,v0,u1,v1 labelled on every image (repeatable)");
  app.add_option("-o,--out", out, "write the YAML here instead of printing it");
  app.add_flag("--json", json, "print thresholds and statistics as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; every usage error exits 2 with CLI11's message.
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    const core::CameraConfig cameras = core::load_camera_config(config_dir);
    std::vector<Image> inputs;
    const auto add_file = [&](const std::filesystem::path& path, const core::CameraConfig& config, core::CameraId cam,
                              const pre::RealRecord& rec) {
      const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (bgr.empty()) throw std::runtime_error(path.string() + ": cannot read the image");
      Image im{path.stem().string(), bgr_to_yuv(bgr), pre::real_camera(config, cam, rec, bgr.cols, bgr.rows), {}};
      auto mask = path;
      mask.replace_extension(".labels.png");
      if (std::filesystem::exists(mask)) im.labels = mask;
      inputs.push_back(std::move(im));
    };
    const auto id = camera_name == "upper" ? core::CameraId::upper : core::CameraId::lower;
    for (const auto& f : images) add_file(f, cameras, id, {head_yaw, head_pitch, torso_roll, torso_pitch});
    if (!real_poses.empty()) {
      const core::CameraConfig real_cameras = pre::real_camera_config(config_dir);  // the dataset robot's
      const auto dir = real_dir.empty() ? pre::real_data_dir("../shared/datasets/nao-v6-field-poses")
                                        : std::optional<std::filesystem::path>(real_dir);
      if (!dir) throw std::runtime_error("no real dataset (set SLAT_REAL_DATA or --real-dir)");
      for (const int n : real_poses) {
        const auto pose_dir = *dir / ("pose" + std::to_string(n));
        const auto rec = pre::read_real_record(pose_dir / "record.csv");
        add_file(pose_dir / "imagetop.jpg", real_cameras, core::CameraId::upper, rec);
        add_file(pose_dir / "imagebottom.jpg", real_cameras, core::CameraId::lower, rec);
      }
    }
    if (use_render) {
      const core::FieldModel field = core::FieldModel::load(config_dir);
      render::Renderer renderer(field);
      const std::array<std::array<double, 7>, 3> poses{{{1300, 1220, -135, 0.0552, 0.1257, -0.0186, -0.0627},
                                                        {2790, 0, 180, 0.0521, 0.0306, -0.0004, -0.1615},
                                                        {-1510, -1300, 45, 0.0214, 0.1687, -0.0065, -0.0640}}};
      for (const auto& p : poses) {
        const core::CameraModel camera = pre::real_camera(cameras, core::CameraId::upper, {p[3], p[4], p[5], p[6]}, 640, 480);
        std::vector<std::uint8_t> yuyv(render::yuyv_size(640, 480));
        render::RenderScene scene;
        renderer.render(scene, render::CameraView::of_robot(core::RobotPose(p[0], p[1], core::deg_to_rad(p[2])), camera), yuyv);
        inputs.push_back({"render", render::yuyv_to_yuv(yuyv, 640, 480), camera, {}});
      }
    }
    if (inputs.empty()) throw CLI::ValidationError("input", "no images: give --image, --real or --render");

    std::vector<Rect> parsed;
    for (const auto& r : rects) parsed.push_back(parse_rect(r));
    std::vector<pre::YuvSample> ground;
    std::array<std::vector<pre::YuvSample>, 4> labelled;
    for (const Image& im : inputs) {
      const int first = pre::first_ground_row(im.camera);
      for (int v = first; v < im.yuv.rows; v += 2) {
        for (int u = 0; u < im.yuv.cols; u += 2) {
          if (im.camera.is_below_horizon(u, v)) ground.push_back(at(im.yuv, u, v));
        }
      }
      for (const Rect& r : parsed) {
        for (int v = std::max(0, r.v0); v <= std::min(im.yuv.rows - 1, r.v1); ++v) {
          for (int u = std::max(0, r.u0); u <= std::min(im.yuv.cols - 1, r.u1); ++u) {
            labelled[static_cast<std::size_t>(r.cls)].push_back(at(im.yuv, u, v));
          }
        }
      }
      if (!im.labels.empty()) {
        const cv::Mat mask = cv::imread(im.labels.string(), cv::IMREAD_COLOR);
        if (mask.size() != im.yuv.size()) throw std::runtime_error(im.labels.string() + ": mask size differs from its image");
        for (int v = 0; v < mask.rows; ++v) {
          for (int u = 0; u < mask.cols; ++u) {
            if (const auto c = label_of(mask.at<cv::Vec3b>(v, u))) labelled[static_cast<std::size_t>(*c)].push_back(at(im.yuv, u, v));
          }
        }
      }
    }
    const bool any_labels = std::any_of(labelled.begin(), labelled.end(), [](const auto& s) { return !s.empty(); });
    nlohmann::json report;
    pre::ColorThresholds t;
    if (any_labels) {
      t = pre::calibrate_labelled(labelled);
      for (int c = 0; c < 4; ++c) {
        report["labelled"][std::string(pre::to_string(static_cast<ColorClass>(c)))] =
            stats_json(pre::channel_stats(labelled[static_cast<std::size_t>(c)]));
      }
    } else {
      const pre::AutoCalibration a = pre::calibrate_auto(ground);
      if (a.field_samples < 100) throw std::runtime_error("no dominant green below the horizon (" + std::to_string(a.samples) + " samples)");
      t = a.thresholds;
      report["auto"] = {{"peak_uv", {a.peak_u, a.peak_v}}, {"field_samples", a.field_samples}, {"samples", a.samples}};
    }
    // How the result classifies the ground, as a check.
    std::array<std::size_t, 4> counts{};
    for (const auto& s : ground) ++counts[static_cast<std::size_t>(t.classify(s.y, s.u, s.v))];
    for (int c = 0; c < 4; ++c) {
      report["ground_share"][std::string(pre::to_string(static_cast<ColorClass>(c)))] =
          ground.empty() ? 0.0 : static_cast<double>(counts[static_cast<std::size_t>(c)]) / static_cast<double>(ground.size());
    }
    const std::string yaml = pre::to_yaml(t);
    report["yaml"] = yaml;
    if (!out.empty()) {
      std::ofstream f(out);
      if (!(f << yaml)) throw std::runtime_error("cannot write " + out);
    }
    if (json) {
      std::cout << report.dump(2) << "\n";
    } else if (out.empty()) {
      std::cout << yaml;
    } else {
      std::cout << "wrote " << out << "; ground: field " << report["ground_share"]["field"] << ", white "
                << report["ground_share"]["white"] << ", black " << report["ground_share"]["black"] << ", other "
                << report["ground_share"]["other"] << "\n";
    }
  } catch (const CLI::Error& e) {
    // A bad option value found after parsing (e.g. --pose 1,x).
    std::cerr << "slat-colortable: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "slat-colortable: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// slat-perception-debug: runs image preprocessing and object detection on
// one frame (an image file, a pose of the real dataset, or a sim render) and
// writes a PNG with the horizon (cyan), field boundary (yellow), line
// candidates (red) and moving-object boxes (magenta, foot point blue), and
// the detections: lines (green), centre circle (orange), corners, penalty
// marks and goal posts (labelled), robots (red boxes), the ball (white
// ring); plus the class image when asked. Prints a summary, or --json.
#include "slat/runtime/cli_values.hpp"
#include "slat/core/angle.hpp"
#include "slat/core/field.hpp"
#include "slat/core/nao_kinematics.hpp"
#include "slat/perception/detection/detection.hpp"
#include "slat/perception/localization/pose_from_one_frame.hpp"
#include "slat/perception/preprocessing/preprocessing.hpp"
#include "slat/perception/preprocessing/real_data.hpp"
#include "slat/sim/render/renderer.hpp"
#include "slat/sim/render/yuyv.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace pre = slat::perception::preprocessing;
namespace det = slat::perception::detection;
using slat::perception::Detections;
using slat::perception::LandmarkKind;
using slat::perception::RobotPoint;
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

std::optional<cv::Point> pixel_of(const core::CameraModel& camera, const Eigen::Vector2d& ground) {
  const auto px = camera.ground_to_pixel(RobotPoint(ground));
  if (!px) return std::nullopt;
  return cv::Point(static_cast<int>(std::lround(px->x())), static_cast<int>(std::lround(px->y())));
}

std::string_view kind_name(LandmarkKind k) {
  switch (k) {
    case LandmarkKind::l_corner: return "L";
    case LandmarkKind::t_corner: return "T";
    case LandmarkKind::x_corner: return "X";
    case LandmarkKind::centre_circle: return "circle";
    case LandmarkKind::penalty_mark: return "mark";
    case LandmarkKind::goal_post: return "post";
  }
  return "?";
}

void draw_detections(cv::Mat& out, const core::CameraModel& camera, const Detections& d, double circle_radius) {
  for (std::size_t i = 0; i < d.line_count; ++i) {
    const Eigen::Vector2d a = d.lines[i].a.vec(), b = d.lines[i].b.vec();
    // Piecewise: a long line's far end may lie behind the camera's view.
    const int n = std::max(2, static_cast<int>((b - a).norm() / 100.0));
    for (int k = 0; k < n; ++k) {
      const auto p = pixel_of(camera, a + (b - a) * (static_cast<double>(k) / n));
      const auto q = pixel_of(camera, a + (b - a) * (static_cast<double>(k + 1) / n));
      if (p && q) cv::line(out, *p, *q, {0, 255, 0}, 2);
    }
  }
  for (std::size_t i = 0; i < d.landmark_count; ++i) {
    const auto& l = d.landmarks[i];
    const Eigen::Vector2d c = l.position.vec();
    if (l.kind == LandmarkKind::centre_circle) {
      for (int k = 0; k < 72; ++k) {
        const double t0 = 2.0 * std::numbers::pi * k / 72.0, t1 = 2.0 * std::numbers::pi * (k + 1) / 72.0;
        const auto p = pixel_of(camera, c + circle_radius * Eigen::Vector2d(std::cos(t0), std::sin(t0)));
        const auto q = pixel_of(camera, c + circle_radius * Eigen::Vector2d(std::cos(t1), std::sin(t1)));
        if (p && q) cv::line(out, *p, *q, {0, 140, 255}, 2);
      }
    }
    if (const auto p = pixel_of(camera, c)) {
      cv::drawMarker(out, *p, {0, 140, 255}, cv::MARKER_CROSS, 14, 2);
      cv::putText(out, std::string(kind_name(l.kind)), *p + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  {0, 140, 255}, 1);
    }
  }
  for (std::size_t i = 0; i < d.robot_count; ++i) {
    const auto& r = d.robots[i];
    cv::rectangle(out, {r.u0, r.v0}, {r.u1, r.v1}, {0, 0, 255}, 2);
    cv::putText(out, "robot" + (r.team != 0 ? " t" + std::to_string(r.team) : std::string()), {r.u0, r.v0 - 4},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 255}, 1);
  }
  if (d.ball.valid) {
    cv::circle(out, {static_cast<int>(d.ball.pixel.u), static_cast<int>(d.ball.pixel.v)},
               static_cast<int>(d.ball.radius_px) + 3, {255, 255, 255}, 2);
  }
}

nlohmann::json detections_json(const Detections& d) {
  nlohmann::json lines = nlohmann::json::array(), landmarks = nlohmann::json::array(),
                 robots = nlohmann::json::array();
  for (std::size_t i = 0; i < d.line_count; ++i) {
    lines.push_back({{"a_mm", {d.lines[i].a.x, d.lines[i].a.y}}, {"b_mm", {d.lines[i].b.x, d.lines[i].b.y}},
                     {"support", d.lines[i].support}});
  }
  for (std::size_t i = 0; i < d.landmark_count; ++i) {
    const auto& l = d.landmarks[i];
    landmarks.push_back({{"kind", kind_name(l.kind)}, {"position_mm", {l.position.x, l.position.y}}, {"score", l.score}});
  }
  for (std::size_t i = 0; i < d.robot_count; ++i) {
    const auto& r = d.robots[i];
    robots.push_back({{"position_mm", {r.position.x, r.position.y}}, {"box", {r.u0, r.v0, r.u1, r.v1}},
                      {"team", r.team}, {"score", r.score}});
  }
  nlohmann::json ball = nullptr;
  if (d.ball.valid) ball = {{"position_mm", {d.ball.position.x, d.ball.position.y}}, {"score", d.ball.score}};
  return {{"lines", lines}, {"landmarks", landmarks}, {"robots", robots}, {"ball", ball}};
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
  double head_yaw = 0;
  std::optional<core::Point2<core::FieldFrame>> truth;  // where the robot stood, if known
};

/// The detections without goal posts. The real dataset's hall has its own
/// goals at its carpet's edge: their posts are found 4.2-5.4 m away where
/// the SPL field model (config/field.yaml) has them 6-7.3 m away, so they
/// would pull a pose found on that model off (pose 2 by 2.5 m).
Detections without_goal_posts(const Detections& d) {
  Detections out = d;
  out.landmark_count = 0;
  for (std::uint32_t i = 0; i < d.landmark_count; ++i) {
    if (d.landmarks[i].kind != LandmarkKind::goal_post) out.landmarks[out.landmark_count++] = d.landmarks[i];
  }
  return out;
}

/// --localize: the pose found from this frame alone, searched over the field
/// half the robot stood in (the only prior), against where it stood.
nlohmann::json localize(const Frame& f, const Detections& d, const std::string& config_dir) {
  namespace loc = slat::perception::localization;
  const core::FieldModel field = core::FieldModel::load(config_dir);
  const auto params = loc::LocalizationParams::load(config_dir);
  loc::OneFrameSearch search;
  const auto area = field.field_area();
  search.area = f.truth && f.truth->x < 0 ? core::FieldRect{area.x_min, 0.0, area.y_min, area.y_max}
                                          : core::FieldRect{0.0, area.x_max, area.y_min, area.y_max};
  loc::ViewCone view;
  view.centre_bearing_rad = f.head_yaw;
  view.half_angle_rad = std::atan2(0.5 * f.camera.width(), f.camera.intrinsics().fx);
  const auto found = loc::pose_from_one_frame(params, field, d, view, search);
  nlohmann::json out{{"found", found.has_value()}};
  if (!found) return out;
  const auto& p = found->pose;
  out["pose"] = {std::round(p.x()), std::round(p.y()), std::round(core::rad_to_deg(p.theta()))};
  out["sigma_mm"] = std::round(std::sqrt(found->covariance(0, 0) + found->covariance(1, 1)));
  out["associated"] = found->associated;
  out["unassociated"] = found->unassociated;
  if (f.truth) {
    out["truth"] = {std::round(f.truth->x), std::round(f.truth->y)};
    out["error_mm"] = std::round(core::distance(p.position(), *f.truth));
  }
  return out;
}

/// One pose of the real dataset, for --calibrate-pitch.
struct RealPose {
  int n = 0;
  pre::RealRecord record;
  std::vector<std::uint8_t> yuyv;
  int width = 0, height = 0;
  double circle_distance_mm = 0;  // where the dataset says the robot stood: |position|
};

/// The centre circle's robot-relative distance in one pose's upper image
/// with the upper camera pitched by correction (rad) more than configured:
/// the detected circle nearest the expected distance, or nullopt.
std::optional<double> circle_distance(const RealPose& pose, core::CameraConfig cameras, double correction,
                                      pre::Preprocessor& preprocessor, const det::DetectionParams& params,
                                      Detections& detections) {
  cameras.upper.pitch += correction;
  const core::CameraModel camera = pre::real_camera(cameras, core::CameraId::upper, pose.record, pose.width, pose.height);
  pre::PreprocessingOutput result;
  preprocessor.run({pose.yuyv, pose.width, pose.height}, camera, result);
  det::detect(result.lines, result.objects, result.boundary, camera, {pose.yuyv, pose.width, pose.height}, params, detections);
  std::optional<double> best;
  for (std::size_t i = 0; i < detections.landmark_count; ++i) {
    if (detections.landmarks[i].kind != LandmarkKind::centre_circle) continue;
    const double d = detections.landmarks[i].position.vec().norm();
    if (!best || std::abs(d - pose.circle_distance_mm) < std::abs(*best - pose.circle_distance_mm)) best = d;
  }
  return best;
}

/// How well one correction fits a set of poses: how many have their circle
/// within 5 % of the expected distance (the more the better), then the sum
/// of squared relative errors of those found (the less the better).
struct Fit {
  int within = 0;
  double squared = 0;
  bool better_than(const Fit& o) const { return within != o.within ? within > o.within : squared < o.squared; }
};

/// --calibrate-pitch: the upper camera's pitch correction for the dataset's
/// robot. Every pose's image sees the centre circle, and the robot-relative
/// distance to its centre is |position| whatever the heading (which the
/// dataset gives only roughly). On a 0.25 degree grid, the correction that
/// fits the five poses best (Fit). A correction that puts a pose's circle
/// right for one pose may lose it in another (the circle search is
/// sensitive to the ground points' spacing), so the fit counts poses, not
/// a mean error. Each pose is also checked against the correction fitted
/// to the other four (leave one out), so that no pose is judged by a value
/// fitted to it.
nlohmann::json calibrate_pitch(const std::filesystem::path& dir, const std::string& config_dir) {
  const core::CameraConfig cameras = core::load_camera_config(config_dir);
  pre::Preprocessor preprocessor = pre::Preprocessor::load(config_dir);
  const det::DetectionParams params = det::DetectionParams::load(config_dir);
  auto detections = std::make_unique<Detections>();
  std::vector<RealPose> poses;
  for (int n = 1; n <= 5; ++n) {
    const auto pose_dir = dir / ("pose" + std::to_string(n));
    const cv::Mat bgr = cv::imread((pose_dir / "imagetop.jpg").string(), cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.cols % 2 != 0) {
      throw std::runtime_error((pose_dir / "imagetop.jpg").string() + ": cannot read an even-width image");
    }
    RealPose p{n, pre::read_real_record(pose_dir / "record.csv"), std::vector<std::uint8_t>(render::yuyv_size(bgr.cols, bgr.rows)),
               bgr.cols, bgr.rows, pre::read_real_position(pose_dir / "optitrack.csv").vec().norm()};
    render::bgr_to_yuyv(bgr, p.yuyv);
    poses.push_back(std::move(p));
  }
  // Relative circle errors per grid step and pose (nullopt: no circle).
  constexpr double kFromDeg = -4.0, kToDeg = 12.0, kStepDeg = 0.25;
  std::vector<double> grid;
  std::vector<std::vector<std::optional<double>>> error;
  for (double deg = kFromDeg; deg <= kToDeg + 1e-9; deg += kStepDeg) {
    grid.push_back(deg);
    auto& row = error.emplace_back();
    for (const auto& pose : poses) {
      const auto d = circle_distance(pose, cameras, core::deg_to_rad(deg), preprocessor, params, *detections);
      row.push_back(d ? std::optional<double>((*d - pose.circle_distance_mm) / pose.circle_distance_mm) : std::nullopt);
    }
  }
  // The best grid step over the poses not left out (left_out: none if -1).
  const auto best_step = [&](int left_out) {
    std::size_t best = 0;
    Fit best_fit{-1, 0};
    for (std::size_t k = 0; k < grid.size(); ++k) {
      Fit fit;
      for (std::size_t i = 0; i < poses.size(); ++i) {
        if (static_cast<int>(i) == left_out || !error[k][i]) continue;
        fit.within += std::abs(*error[k][i]) <= 0.05 ? 1 : 0;
        fit.squared += *error[k][i] * *error[k][i];
      }
      if (fit.better_than(best_fit)) {
        best_fit = fit;
        best = k;
      }
    }
    return best;
  };
  const auto zero = static_cast<std::size_t>(std::lround(-kFromDeg / kStepDeg));
  const std::size_t all = best_step(-1);
  const bool any_circle = std::any_of(error[all].begin(), error[all].end(), [](const auto& e) { return e.has_value(); });
  if (!any_circle) throw std::runtime_error("no pose shows the centre circle at any correction: no calibration");
  const auto mm = [&](std::size_t k, std::size_t i) {
    return error[k][i] ? nlohmann::json(std::round(poses[i].circle_distance_mm * (1.0 + *error[k][i]))) : nlohmann::json(nullptr);
  };
  nlohmann::json out{{"upper_pitch_correction_deg", grid[all]}, {"poses", nlohmann::json::array()}};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::size_t held_out = best_step(static_cast<int>(i));
    out["poses"].push_back({{"pose", poses[i].n},
                            {"expected_mm", std::round(poses[i].circle_distance_mm)},
                            {"uncalibrated_mm", mm(zero, i)},
                            {"calibrated_mm", mm(all, i)},
                            {"held_out_deg", grid[held_out]},
                            {"held_out_mm", mm(held_out, i)}});
  }
  return out;
}

void print_calibration(const nlohmann::json& c) {
  std::cout << "upper camera pitch correction: " << c["upper_pitch_correction_deg"].get<double>()
            << " deg (put it in config/real_data.yaml)\n"
            << "pose  circle expected  uncalibrated  calibrated  fitted without this pose: correction, circle\n";
  const auto text = [](const nlohmann::json& v) { return v.is_null() ? std::string("none") : std::to_string(v.get<long>()); };
  for (const auto& p : c["poses"]) {
    std::ostringstream line;
    line << "  " << p["pose"].get<int>() << "   " << p["expected_mm"].get<long>() << " mm        " << text(p["uncalibrated_mm"])
         << "          " << text(p["calibrated_mm"]) << "        " << p["held_out_deg"].get<double>() << " deg, "
         << text(p["held_out_mm"]) << "\n";
    std::cout << line.str();
  }
}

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
  bool json = false, classes = false, localize_frame = false, calibrate = false;
  std::uint64_t frame_number = 0;
  app.add_option("--config-dir", config_dir, "folder with color_table.yaml, cameras.yaml, field.yaml");
  app.add_option("--image", image, "an image file (JPEG/PNG, BGR) instead of a render");
  app.add_option("--real", real_pose, "pose 1-5 of the real dataset (both cameras)")->check(CLI::Range(1, 5));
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
  app.add_flag("--calibrate-pitch", calibrate,
               "estimate the real dataset's upper camera pitch correction from the five poses (see config/real_data.yaml)");
  app.add_flag("--localize", localize_frame,
               "upper camera: the pose found from this frame alone (prior: the field half the robot is in)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; every usage error exits 2 with CLI11's message.
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    const auto dataset_dir = [&] {
      const auto dir = real_dir.empty() ? pre::real_data_dir("../shared/datasets/nao-v6-field-poses")
                                        : std::optional<std::filesystem::path>(real_dir);
      if (!dir) throw std::runtime_error("no real dataset (set SLAT_REAL_DATA or --real-dir)");
      return *dir;
    };
    if (calibrate) {
      const nlohmann::json c = calibrate_pitch(dataset_dir(), config_dir);
      if (json) {
        std::cout << c.dump(2) << "\n";
      } else {
        print_calibration(c);
      }
      return 0;
    }
    const pre::ColorTable table = pre::ColorTable::load(config_dir);
    // The real dataset's robot has a calibration of its own.
    const core::CameraConfig cameras =
        real_pose > 0 ? pre::real_camera_config(config_dir) : core::load_camera_config(config_dir);
    const auto id = camera_name == "upper" ? core::CameraId::upper : core::CameraId::lower;
    std::vector<Frame> frames;
    const auto from_file = [&](const std::string& path, const std::string& name,
                               core::CameraId cam, const pre::RealRecord& rec) {
      Frame f;
      f.name = name;
      f.head_yaw = rec.head_yaw;
      f.bgr = cv::imread(path, cv::IMREAD_COLOR);
      if (f.bgr.empty() || f.bgr.cols % 2 != 0) throw std::runtime_error(path + ": cannot read an even-width image");
      f.camera = pre::real_camera(cameras, cam, rec, f.bgr.cols, f.bgr.rows);
      f.yuyv.resize(render::yuyv_size(f.bgr.cols, f.bgr.rows));
      render::bgr_to_yuyv(f.bgr, f.yuyv);
      frames.push_back(std::move(f));
    };
    if (real_pose > 0) {
      const auto pose_dir = dataset_dir() / ("pose" + std::to_string(real_pose));
      const auto rec = pre::read_real_record(pose_dir / "record.csv");
      from_file((pose_dir / "imagetop.jpg").string(), "real" + std::to_string(real_pose) + "_upper",
                core::CameraId::upper, rec);
      from_file((pose_dir / "imagebottom.jpg").string(),
                "real" + std::to_string(real_pose) + "_lower", core::CameraId::lower, rec);
      frames.front().truth = pre::read_real_position(pose_dir / "optitrack.csv");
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
      f.head_yaw = head_yaw;
      f.truth = pose.position();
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
    const det::DetectionParams detection_params = det::DetectionParams::load(config_dir);
    auto detections = std::make_unique<Detections>();
    nlohmann::json all = nlohmann::json::object();
    for (const Frame& f : frames) {
      pre::PreprocessingOutput result;
      preprocessor.run({f.yuyv, f.camera.width(), f.camera.height()}, f.camera, result);
      det::detect(result.lines, result.objects, result.boundary, f.camera, {f.yuyv, f.camera.width(), f.camera.height()},
                  detection_params, *detections);
      const auto png = std::filesystem::path(out_dir) / (f.name + ".png");
      cv::Mat overlay = draw(f.bgr, f.camera, result);
      draw_detections(overlay, f.camera, *detections, detection_params.circle.radius_mm);
      if (!cv::imwrite(png.string(), overlay)) {
        throw std::runtime_error("cannot write " + png.string());
      }
      if (classes) {
        cv::imwrite((std::filesystem::path(out_dir) / (f.name + "_classes.png")).string(),
                    class_image(preprocessor.classes()));
      }
      all[f.name] = summary(result);
      all[f.name]["detections"] = detections_json(*detections);
      const bool upper = f.name.ends_with("upper");
      if (localize_frame && upper) {
        all[f.name]["localized"] = localize(f, real_pose > 0 ? without_goal_posts(*detections) : *detections, config_dir);
      }
      if (!json) {
        std::cout << png.string() << ": boundary " << (result.boundary.valid ? "valid" : "none")
                  << ", " << result.lines.count << " line candidates, " << result.objects.count
                  << " moving-object candidates; detected " << detections->line_count << " lines, "
                  << detections->landmark_count << " landmarks, " << detections->robot_count << " robots, "
                  << (detections->ball.valid ? "a ball" : "no ball") << "\n";
        for (std::size_t i = 0; i < detections->landmark_count; ++i) {
          const auto& l = detections->landmarks[i];
          std::cout << "  " << kind_name(l.kind) << " at (" << std::lround(l.position.x) << ", "
                    << std::lround(l.position.y) << ") mm\n";
        }
        if (all[f.name].contains("localized")) std::cout << "  from this frame alone: " << all[f.name]["localized"].dump() << "\n";
      }
    }
    if (json) std::cout << all.dump(2) << "\n";
  } catch (const CLI::Error& e) {
    // A bad option value found after parsing (e.g. --pose 1,x).
    std::cerr << "slat-perception-debug: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "slat-perception-debug: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

#include "slat/core/camera.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/config.hpp"
#include "slat/core/nao_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include "slat/testing/source_tree.hpp"

namespace slat::core {
namespace {


constexpr double kUpperHeight = 335.0 + 126.5 + 63.64;
constexpr double kLowerHeight = 335.0 + 126.5 + 17.74;

CameraModel upper_camera(double yaw = 0.0, double pitch = 0.0, TorsoState torso = {}) {
  const CameraConfig c = CameraConfig::nao_v6();
  return camera_model(c, CameraId::upper, torso, yaw, pitch);
}

CameraModel lower_camera(double yaw = 0.0, double pitch = 0.0, TorsoState torso = {}) {
  const CameraConfig c = CameraConfig::nao_v6();
  return camera_model(c, CameraId::lower, torso, yaw, pitch);
}

TEST(CameraIntrinsics, FromFov) {
  const auto k = CameraIntrinsics::from_fov(640, 480, deg_to_rad(56.3), deg_to_rad(43.7));
  EXPECT_NEAR(k.fx, 320.0 / std::tan(deg_to_rad(56.3 / 2)), 1e-9);
  EXPECT_NEAR(k.fy, 240.0 / std::tan(deg_to_rad(43.7 / 2)), 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  EXPECT_NEAR(rad_to_deg(k.hfov()), 56.3, 1e-9);
  EXPECT_NEAR(rad_to_deg(k.vfov()), 43.7, 1e-9);
  const auto half = k.scaled(320, 240);
  EXPECT_NEAR(half.fx, k.fx / 2, 1e-12);
  EXPECT_DOUBLE_EQ(half.cx, 159.5);
  EXPECT_NEAR(rad_to_deg(half.vfov()), 43.7, 1e-9);
  EXPECT_THROW(CameraIntrinsics::from_fov(0, 480, 1.0, 1.0), std::invalid_argument);
  // The image's edges are at -0.5 and width - 0.5.
  EXPECT_TRUE(k.contains({-0.5, -0.5}));
  EXPECT_TRUE(k.contains({639.5, 479.5}));
  EXPECT_FALSE(k.contains({639.6, 10}));
}

TEST(CameraIntrinsics, ProjectsCameraPoints) {
  const auto k = CameraIntrinsics::from_fov(640, 480, deg_to_rad(56.3), deg_to_rad(43.7));
  const auto c = k.project({1000.0, 0.0, 0.0});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), k.cx, 1e-12);
  EXPECT_NEAR(c->y(), k.cy, 1e-12);
  // Left and up in the camera frame are left and up in the image.
  const auto lu = k.project({1000.0, 100.0, 100.0});
  ASSERT_TRUE(lu);
  EXPECT_LT(lu->x(), k.cx);
  EXPECT_LT(lu->y(), k.cy);
  EXPECT_FALSE(k.project({0.0, 1.0, 1.0}));
  EXPECT_FALSE(k.project({-5.0, 1.0, 1.0}));
}

TEST(NaoKinematics, UpperCameraPoseUpright) {
  const auto pose = camera_extrinsics(CameraId::upper, TorsoState{}, 0.0, 0.0);
  EXPECT_TRUE(pose.position().is_approx({58.71, 0.0, kUpperHeight}, 1e-9));
  const Eigen::Vector3d axis = pose.rotate(Eigen::Vector3d::UnitX());
  EXPECT_NEAR(std::asin(-axis.z()), deg_to_rad(1.2), 1e-12);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
}

TEST(NaoKinematics, HeadJointsMoveTheCamera) {
  // Yaw turns the camera about the neck: the optical centre moves on a circle.
  const auto pose = camera_extrinsics(CameraId::upper, TorsoState{}, kPi / 2, 0.0);
  EXPECT_TRUE(pose.position().is_approx({0.0, 58.71, kUpperHeight}, 1e-9));
  const Eigen::Vector3d axis = pose.rotate(Eigen::Vector3d::UnitX());
  EXPECT_GT(axis.y(), 0.99);
  // Positive head pitch looks down.
  const auto down = camera_extrinsics(CameraId::upper, TorsoState{}, 0.0, deg_to_rad(20));
  const Eigen::Vector3d daxis = down.rotate(Eigen::Vector3d::UnitX());
  EXPECT_NEAR(std::asin(-daxis.z()), deg_to_rad(21.2), 1e-12);
  // Pitch about the neck axis, 126.5 mm above the torso: the camera drops.
  EXPECT_LT(down.position().z, kUpperHeight);
  // A torso leaning forward adds to the pitch.
  const auto lean =
      camera_extrinsics(CameraId::upper, TorsoState{335.0, 0.0, deg_to_rad(5)}, 0.0, 0.0);
  EXPECT_NEAR(std::asin(-lean.rotate(Eigen::Vector3d::UnitX()).z()), deg_to_rad(6.2), 1e-12);
  EXPECT_GT(lean.position().x, 58.71);
}

TEST(CameraModel, PointAheadOfTheUpperCameraIsAboveTheCentreByItsPitch) {
  const CameraModel cam = upper_camera();
  const auto& k = cam.intrinsics();
  // 3 m straight ahead at the camera's height: 1.2 deg above the optical axis.
  const auto px = cam.project({58.71 + 3000.0, 0.0, kUpperHeight});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), k.cx, 1e-9);
  EXPECT_NEAR(px->y(), k.cy - k.fy * std::tan(deg_to_rad(1.2)), 1e-9);
  EXPECT_NEAR(k.cy - px->y(), 12.53, 0.01);
  // The same point on the ground.
  const auto g = cam.ground_to_pixel({58.71 + 3000.0, 0.0});
  ASSERT_TRUE(g);
  const double below = std::atan(kUpperHeight / 3000.0) - deg_to_rad(1.2);
  EXPECT_NEAR(g->y(), k.cy + k.fy * std::tan(below), 1e-9);
  EXPECT_TRUE(k.contains(*g));
}

TEST(CameraModel, LowerCameraLooksAtTheGroundInFrontOfTheFeet) {
  const CameraModel cam = lower_camera();
  const auto& k = cam.intrinsics();
  EXPECT_EQ(k.width, 320);
  const auto g = cam.pixel_to_ground(k.cx, k.cy);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->x, 50.71 + kLowerHeight / std::tan(deg_to_rad(39.7)), 1e-6);
  EXPECT_NEAR(g->y, 0.0, 1e-9);
  // The whole lower image looks at the ground.
  for (int v = 0; v < k.height; v += 10) EXPECT_TRUE(cam.is_row_below_horizon(v));
  // Its top row sees about 0.3 m .. 1.1 m ahead.
  const auto top = cam.pixel_to_ground(k.cx, -0.5);
  ASSERT_TRUE(top);
  const double top_angle = deg_to_rad(39.7 - 43.7 / 2);
  EXPECT_NEAR(top->x, 50.71 + kLowerHeight / std::tan(top_angle), 1e-6);
}

TEST(CameraModel, GroundRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const TorsoState torso{300.0 + 50.0 * angle(rng), 0.1 * angle(rng), 0.1 * angle(rng)};
    for (const CameraId id : {CameraId::upper, CameraId::lower}) {
      const CameraConfig config = CameraConfig::nao_v6();
      const CameraModel cam =
          camera_model(config, id, torso, 2.0 * angle(rng), 0.3 + 0.3 * angle(rng));
      const auto& k = cam.intrinsics();
      for (int j = 0; j < 20; ++j) {
        const double u = (0.5 + 0.5 * angle(rng)) * (k.width - 1);
        const double v = (0.5 + 0.5 * angle(rng)) * (k.height - 1);
        const auto g = cam.pixel_to_ground(u, v);
        EXPECT_EQ(g.has_value(), cam.is_below_horizon(u, v));
        if (!g) continue;
        const auto back = cam.ground_to_pixel(*g);
        ASSERT_TRUE(back);
        EXPECT_NEAR(back->x(), u, 1e-6);
        EXPECT_NEAR(back->y(), v, 1e-6);
        // The ray passes through the ground point.
        const RobotRay ray = cam.pixel_to_ray(u, v);
        EXPECT_NEAR(ray.direction.norm(), 1.0, 1e-12);
        const double s = -ray.origin.z / ray.direction.z();
        EXPECT_NEAR(ray.origin.x + s * ray.direction.x(), g->x, 1e-6);
        EXPECT_NEAR(ray.origin.y + s * ray.direction.y(), g->y, 1e-6);
      }
      // 3D points: project, then the ray through the pixel passes through them.
      for (int j = 0; j < 10; ++j) {
        const Point3<RobotFrame> p(3000.0 * angle(rng), 3000.0 * angle(rng),
                                   800.0 * (1 + angle(rng)));
        const auto px = cam.project(p);
        const Point3<CameraFrame> pc = cam.extrinsics().inverse() * p;
        ASSERT_EQ(px.has_value(), pc.x > 0);
        if (!px) continue;
        const RobotRay ray = cam.pixel_to_ray(px->x(), px->y());
        const Eigen::Vector3d to_p = p - ray.origin;
        EXPECT_NEAR(to_p.normalized().dot(ray.direction), 1.0, 1e-9);
      }
    }
  }
}

TEST(CameraModel, PointsBehindTheCameraDoNotProject) {
  const CameraModel cam = upper_camera();
  EXPECT_FALSE(cam.project({-1000.0, 0.0, 0.0}));
  EXPECT_FALSE(cam.ground_to_pixel({-500.0, 200.0}));
  EXPECT_FALSE(cam.pixel_to_ground(cam.intrinsics().cx, 0.0));  // above the horizon
}

TEST(CameraModel, HorizonOfAnUprightCamera) {
  const CameraModel cam = upper_camera(0.7, 0.0);
  const auto h = cam.horizon();
  ASSERT_TRUE(h);
  const auto& k = cam.intrinsics();
  const double expected_v = k.cy - k.fy * std::tan(deg_to_rad(1.2));
  EXPECT_NEAR(*h->v_at(0.0), expected_v, 1e-9);
  EXPECT_NEAR(*h->v_at(639.0), expected_v, 1e-9);
  const auto ends = cam.horizon_endpoints();
  ASSERT_TRUE(ends);
  EXPECT_NEAR(ends->first.y(), expected_v, 1e-9);
  EXPECT_NEAR(ends->second.x(), 639.5, 1e-12);
  EXPECT_LT(h->signed_distance(100, expected_v + 1), 0.0);
  EXPECT_TRUE(cam.is_below_horizon(100, expected_v + 1));
  EXPECT_FALSE(cam.is_below_horizon(100, expected_v - 1));
  EXPECT_TRUE(cam.is_row_below_horizon(expected_v + 1));
  EXPECT_FALSE(cam.is_row_below_horizon(expected_v - 1));
  EXPECT_FALSE(cam.row_touches_ground(expected_v - 1));
  // Far ground points approach the horizon from below.
  const auto far = cam.ground_to_pixel({1e7 * std::cos(0.7), 1e7 * std::sin(0.7)});
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->y(), expected_v, 0.1);
}

TEST(CameraModel, HorizonTiltsWithTorsoRoll) {
  const CameraModel cam = upper_camera(0.0, 0.2, TorsoState{335.0, deg_to_rad(8.0), 0.05});
  const auto h = cam.horizon();
  ASSERT_TRUE(h);
  const double v0 = *h->v_at(0.0);
  const double v1 = *h->v_at(639.0);
  // A rolled torso tilts the horizon by about the roll angle.
  EXPECT_NEAR(std::abs(std::atan2(v1 - v0, 639.0)), deg_to_rad(8.0), deg_to_rad(1.0));
  // Pixels just above / below the line agree with pixel_to_ground.
  for (double u = 0.0; u < 640.0; u += 37.0) {
    const double v = *h->v_at(u);
    EXPECT_TRUE(cam.pixel_to_ground(u, v + 0.5).has_value()) << u;
    EXPECT_FALSE(cam.pixel_to_ground(u, v - 0.5).has_value()) << u;
  }
  // Looking straight down there is no horizon line, and everything is ground.
  const CameraModel down = upper_camera(0.0, kPi / 2 - deg_to_rad(1.2));
  EXPECT_FALSE(down.horizon());
  EXPECT_TRUE(down.is_row_below_horizon(0.0));
}

// --- config -----------------------------------------------------------------

class TempConfig {
 public:
  explicit TempConfig(const std::string& text)
      : dir_(std::filesystem::temp_directory_path() /
             ("slat_test_camera_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++))) {
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "cameras.yaml") << text;
  }
  ~TempConfig() { std::filesystem::remove_all(dir_); }
  TempConfig(const TempConfig&) = delete;
  TempConfig& operator=(const TempConfig&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  static inline int counter_ = 0;
  std::filesystem::path dir_;
};

TEST(CameraConfig, ShippedConfigIsTheNaoV6) {
  const CameraConfig c = load_camera_config(test::config_dir());
  const CameraConfig d = CameraConfig::nao_v6();
  EXPECT_DOUBLE_EQ(c.torso_height_mm, 335.0);
  EXPECT_EQ(c.upper.intrinsics.width, 640);
  EXPECT_EQ(c.upper.intrinsics.height, 480);
  EXPECT_EQ(c.lower.intrinsics.width, 320);
  EXPECT_EQ(c.lower.intrinsics.height, 240);
  EXPECT_NEAR(c.upper.intrinsics.fx, d.upper.intrinsics.fx, 1e-9);
  EXPECT_NEAR(c.lower.intrinsics.fy, d.lower.intrinsics.fy, 1e-9);
  EXPECT_NEAR(c.upper.pitch, deg_to_rad(1.2), 1e-12);
  EXPECT_NEAR(c.lower.pitch, deg_to_rad(39.7), 1e-12);
  EXPECT_TRUE(c.upper.offset_mm.isApprox(Eigen::Vector3d(58.71, 0, 63.64)));
  EXPECT_TRUE(c.lower.offset_mm.isApprox(Eigen::Vector3d(50.71, 0, 17.74)));
  EXPECT_TRUE(c.neck_offset_mm.isApprox(Eigen::Vector3d(0, 0, 126.5)));
}

TEST(CameraConfig, LowerCameraMayRunAt640x480) {
  const TempConfig t("lower:\n  width: 640\n  height: 480\n");
  const CameraConfig c = load_camera_config(t.dir());
  EXPECT_EQ(c.lower.intrinsics.width, 640);
  EXPECT_NEAR(rad_to_deg(c.lower.intrinsics.hfov()), 56.3, 1e-9);
  EXPECT_NEAR(c.lower.pitch, deg_to_rad(39.7), 1e-12);
}

TEST(CameraConfig, BadValuesNameFileAndLine) {
  {
    const TempConfig t("upper:\n  width: 600\n  height: 480\n");
    try {
      load_camera_config(t.dir());
      FAIL() << "expected a ConfigError";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("cameras.yaml:2"), std::string::npos) << what;
      EXPECT_NE(what.find("640x480 or 320x240"), std::string::npos) << what;
    }
  }
  {
    const TempConfig t("lower:\n  pitch_deg: 39.7\n  pitchh: 3\n");
    try {
      load_camera_config(t.dir());
      FAIL() << "expected a ConfigError";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("cameras.yaml:3"), std::string::npos) << what;
      EXPECT_NE(what.find("unknown key"), std::string::npos) << what;
    }
  }
  {
    const TempConfig t("upper:\n  hfov_deg: 190\n");
    EXPECT_THROW(load_camera_config(t.dir()), ConfigError);
  }
}

}  // namespace
}  // namespace slat::core

#include "slat/perception/preprocessing/real_data.hpp"

#include "slat/core/angle.hpp"
#include "slat/core/config.hpp"

#include <array>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace slat::perception::preprocessing {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}
}  // namespace

RealRecord read_real_record(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open");
  std::string header_line;
  std::string data_line;
  if (!std::getline(in, header_line) || !std::getline(in, data_line)) {
    throw std::runtime_error(csv.string() + ": expected a header and a data line");
  }
  const auto header = split(header_line);
  const auto data = split(data_line);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name && i < data.size()) return std::stod(data[i]);
    }
    throw std::runtime_error(csv.string() + ":2: no value for column '" + name + "'");
  };
  return {column("headyawsens"), column("headpitchsens"), column("anglex"), column("angley")};
}

core::Point2<core::FieldFrame> read_real_position(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open");
  // Data rows: Frame, Time (s), rotation X/Y/Z (deg), position X/Y/Z (m), error.
  std::vector<std::array<double, 3>> rows;  // time, x, z
  std::string line;
  bool header = false;  // the data follow the "Frame,Time,..." row
  while (std::getline(in, line)) {
    const auto cells = split(line);
    if (!header) {
      header = cells.size() >= 2 && cells[0] == "Frame" && cells[1] == "Time";
      continue;
    }
    if (cells.size() < 8 || cells[0].empty() || !std::isdigit(static_cast<unsigned char>(cells[0][0]))) continue;
    try {
      rows.push_back({std::stod(cells[1]), std::stod(cells[5]), std::stod(cells[7])});
    } catch (const std::exception&) {
      continue;  // a frame the tracker lost (empty cells)
    }
  }
  if (rows.empty()) throw std::runtime_error(csv.string() + ": no position rows after a 'Frame,Time' header");
  const double from = rows.back()[0] - 2.0;
  double x = 0, y = 0;
  int n = 0;
  for (const auto& r : rows) {
    if (r[0] < from) continue;
    x += r[1];
    y -= r[2];
    ++n;
  }
  return {1000.0 * x / n, 1000.0 * y / n};
}

std::optional<std::filesystem::path> real_data_dir(const std::filesystem::path& fallback) {
  std::filesystem::path dir = fallback;
  if (const char* env = std::getenv("SLAT_REAL_DATA"); env != nullptr && *env != '\0') dir = env;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir / "pose1", ec)) return std::nullopt;
  return dir;
}

core::CameraConfig real_camera_config(const std::filesystem::path& config_dir) {
  core::CameraConfig cameras = core::load_camera_config(config_dir);
  const core::ConfigNode root = core::load_config(config_dir, "real_data.yaml");
  const auto correction = [&](std::string_view key) {
    return core::deg_to_rad(root.get<double>(key, 0.0, core::in_closed(-20.0, 20.0)));
  };
  cameras.upper.pitch += correction("upper_pitch_correction_deg");
  cameras.lower.pitch += correction("lower_pitch_correction_deg");
  root.check_no_unknown_keys();
  return cameras;
}

core::CameraModel real_camera(const core::CameraConfig& config, core::CameraId camera,
                              const RealRecord& record, int width, int height) {
  core::CameraConfig c = config;
  core::CameraMount& mount = camera == core::CameraId::upper ? c.upper : c.lower;
  if (mount.intrinsics.width != width || mount.intrinsics.height != height) {
    mount.intrinsics = mount.intrinsics.scaled(width, height);
  }
  core::TorsoState torso = c.upright();
  torso.roll = record.torso_roll;
  torso.pitch = record.torso_pitch;
  return core::camera_model(c, camera, torso, record.head_yaw, record.head_pitch);
}

}  // namespace slat::perception::preprocessing

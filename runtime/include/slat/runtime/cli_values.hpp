#pragma once
// Command-line values the tools share: "x,y,heading" style number lists.
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "slat/core/nao_kinematics.hpp"

namespace slat::runtime {

/// The comma-separated numbers of option `what`, between min and max of them;
/// anything else is a CLI::ValidationError that names the option and the text.
inline std::vector<double> parse_numbers(const std::string& text, std::size_t min, std::size_t max,
                                         const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  auto bad = [&] {
    return CLI::ValidationError(what, "expected " + std::to_string(min) + ".." + std::to_string(max) +
                                          " comma-separated numbers, got '" + text + "'");
  };
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    try {
      out.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      throw bad();
    }
    if (used != item.size()) throw bad();
  }
  if (out.size() < min || out.size() > max) throw bad();
  return out;
}

/// --head-yaw, --head-pitch, --torso-roll, --torso-pitch: the body a camera
/// image was taken with, for tools that read images without a motion board.
inline void add_body_options(CLI::App& cli, core::BodyAngles& body, const std::string& for_what) {
  const auto help = [&](const std::string& what) { return for_what.empty() ? what : for_what + ": " + what; };
  cli.add_option("--head-yaw", body.head_yaw, help("HeadYaw (rad)"));
  cli.add_option("--head-pitch", body.head_pitch, help("HeadPitch (rad, positive looks down)"));
  cli.add_option("--torso-roll", body.torso_roll, help("torso roll (rad)"));
  cli.add_option("--torso-pitch", body.torso_pitch, help("torso pitch (rad)"));
}

}  // namespace slat::runtime

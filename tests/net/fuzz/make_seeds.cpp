// Writes one valid input per fuzz target into <dir>/<target>/, so that short
// runs start from inside the formats.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "TeamMessagePubSubTypes.h"
#include "slat/net/asan_options.hpp"
#include "slat/net/compact.hpp"
#include "slat/net/convert.hpp"
#include "slat/net/gamecontroller.hpp"

using namespace slat::net;

namespace {

TeamMeasurement sample() {
  TeamMeasurement m;
  m.team = 5;
  m.player = 2;
  m.sequence = 77;
  m.stamp_ns = 3'600'000'000'000 - 5'000'000;
  m.pose_x_mm = 1200;
  m.pose_y_mm = -800;
  m.pose_theta_rad = 0.5;
  m.pose_covariance = {400, 10, 0, 10, 400, 0, 0, 0, 0.01};
  m.keyframe = 1;
  m.entropy = 0.8;
  m.landmark_count = 2;
  m.landmarks[0] = {3, 0, 2000, 0.4, {900, 0, 0.001}};
  m.landmarks[1] = {1, 0, 700, -0.4, {400, 1, 0.002}};
  m.robot_count = 1;
  m.robots[0] = {8, 3, 2500, 1.0, {2500, 0, 0.003}};
  m.ball_count = 1;
  m.ball[0] = {11, 0, 1500, 0.1, {625, 0, 0.001}};
  return m;
}

void write(const std::filesystem::path& file, const void* data, std::size_t size) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary).write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const auto m = sample();
  const auto compact = encode_compact(m);
  write(dir / "fuzz_compact" / "sample", compact->bytes.data(), compact->size);

  std::array<std::uint8_t, 1 + kGcDataSize> gc{};
  gc[0] = 5;  // our team
  std::memcpy(gc.data() + 1, "RGme", 4);
  gc[1 + 4] = kGcVersion;
  gc[1 + 18] = 5;   // teams[0].teamNumber
  gc[1 + 18 + kGcTeamInfoSize] = 9;
  write(dir / "fuzz_gamecontroller" / "data", gc.data(), gc.size());
  const auto ret = encode_return(GcReturn{2, 5, 0, {100, 200, 0.3f}, 1.5f, {300, 400}});
  std::array<std::uint8_t, 1 + kGcReturnSize> ret_seed{};
  ret_seed[0] = 5;
  std::memcpy(ret_seed.data() + 1, ret.data(), ret.size());
  write(dir / "fuzz_gamecontroller" / "return", ret_seed.data(), ret_seed.size());

  idl::TeamMessagePubSubType type;
  auto msg = to_idl(m);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&msg, &payload)) return 1;
  write(dir / "fuzz_team_message" / "sample", payload.data, payload.length);
  return 0;
}

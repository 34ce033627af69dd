#include "keyframe_status.hpp"

#include <algorithm>

namespace slat::perception {

namespace {

void copy_moving_term(const keyframe::MovingObjectTerm& moving, KeyframeStatus& out) {
  out.background = static_cast<float>(moving.background);
  out.outcomes = static_cast<std::uint8_t>(moving.outcomes);
  const auto candidates = std::min(moving.candidate_probability.size(), out.probability.size());
  out.candidate_count = static_cast<std::uint8_t>(candidates);
  for (std::size_t i = 0; i < candidates; ++i) {
    out.probability[i] = static_cast<float>(moving.candidate_probability[i]);
    out.merged[i] = moving.merged[i] ? 1 : 0;
  }
  for (const auto& m : moving.matches) {
    if (out.match_count == out.matches.size()) break;
    out.matches[out.match_count++] = {static_cast<std::uint8_t>(m.current), static_cast<std::uint8_t>(m.keyframe),
                                      static_cast<float>(m.similarity)};
  }
}

void copy_stationary_term(const keyframe::StationaryObjectTerm& stationary, KeyframeStatus& out) {
  out.icp_valid = stationary.icp_error_mm ? 1 : 0;
  out.icp_error_mm = static_cast<float>(stationary.icp_error_mm.value_or(0.0));
  out.icp_current_to_keyframe_mm = static_cast<float>(stationary.current_to_keyframe_mm.value_or(0.0));
  out.icp_keyframe_to_current_mm = static_cast<float>(stationary.keyframe_to_current_mm.value_or(0.0));
  out.similarity_so = static_cast<float>(stationary.similarity);
  out.icp_iterations = static_cast<std::uint16_t>(stationary.icp_iterations);
}

}  // namespace

KeyframeStatus keyframe_status(const keyframe::GateScore& s, const keyframe::GateFrame& frame,
                               std::uint64_t frame_number, std::uint64_t keyframe_number) {
  KeyframeStatus out;
  out.frame_number = frame_number;
  out.keyframe_number = keyframe_number;
  out.method = static_cast<std::uint8_t>(s.method);
  out.keyframe = s.keyframe ? 1 : 0;
  out.e = static_cast<float>(s.utility);
  out.threshold = static_cast<float>(s.threshold);
  out.h_mo = static_cast<float>(s.h_mo);
  out.h_so = static_cast<float>(s.h_so);
  out.lambda = static_cast<float>(s.lambda);
  copy_moving_term(s.moving, out);
  copy_stationary_term(s.stationary, out);
  out.line_points = static_cast<std::uint16_t>(frame.lines.size());
  out.self_vx_mm_s = static_cast<float>(frame.self_velocity.x());
  out.self_vy_mm_s = static_cast<float>(frame.self_velocity.y());
  out.odometry = frame.odometry;
  out.odometry_since_keyframe = s.odometry_since_keyframe;
  out.frames_since_keyframe = static_cast<std::uint32_t>(s.frames_since_keyframe);
  return out;
}

}  // namespace slat::perception

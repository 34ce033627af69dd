#include "score_input.hpp"

#include <cmath>

namespace slat::tools::keyframe {
namespace {

using nlohmann::json;
using perception::RobotPoint;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path + ": " + what); }

double number_at(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "expected a finite number");
  return v;
}

std::vector<double> numbers_at(const json& j, const std::string& path, std::size_t count) {
  if (!j.is_array() || j.size() != count) {
    fail(path, "expected [" + std::to_string(count) + " numbers], got " + j.dump());
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(number_at(j[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<RobotPoint> points_at(const json& parent, const std::string& key, const std::string& path) {
  std::vector<RobotPoint> points;
  if (!parent.contains(key)) return points;
  const auto& list = parent[key];
  if (!list.is_array()) fail(path + "." + key, "expected a list of [x, y] points, got " + list.dump());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto xy = numbers_at(list[i], path + "." + key + "[" + std::to_string(i) + "]", 2);
    points.emplace_back(xy[0], xy[1]);
  }
  return points;
}

perception::keyframe::GateContent frame_at(const json& in, const std::string& key) {
  if (!in.contains(key) || !in[key].is_object()) fail(key, "missing: expected {\"moving\": [...], \"lines\": [...]}");
  const auto& f = in[key];
  for (const auto& [name, value] : f.items()) {
    if (name != "moving" && name != "lines") fail(key + "." + name, "unknown key");
  }
  return {points_at(f, "moving", key), points_at(f, "lines", key), {}};
}

void read_params(const json& p, perception::keyframe::EntropyGateParams& params) {
  if (!p.is_object()) fail("params", "expected an object, got " + p.dump());
  for (const auto& [name, value] : p.items()) {
    const std::string path = "params." + name;
    if (name == "tau") {
      if (value.is_string() && value.get<std::string>() == "adaptive") {
        params.threshold.adaptive = true;
        continue;
      }
      params.threshold.adaptive = false;
      params.threshold.tau = number_at(value, path);
      if (params.threshold.tau < 0 || params.threshold.tau > 1) fail(path, "expected a number in [0,1] or \"adaptive\"");
      continue;
    }
    const double v = number_at(value, path);
    if (name == "pr_mm") {
      params.moving.predicted_range_mm = v;
    } else if (name == "v_max_mm_s") {
      params.moving.max_speed_mm_s = v;
    } else if (name == "epsilon") {
      params.moving.epsilon = v;
    } else if (name == "c") {
      params.stationary.c = v;
    } else {
      fail(path, "unknown parameter (pr_mm, v_max_mm_s, epsilon, c, tau)");
    }
    if (name == "epsilon" ? (v < 0 || v > 1) : v <= 0) fail(path, name == "epsilon" ? "expected a number in [0,1]" : "expected a positive number");
  }
}

}  // namespace

ScoreInput parse_score_input(const json& in, const perception::keyframe::EntropyGateParams& defaults) {
  if (!in.is_object()) fail("(top level)", "expected an object");
  for (const auto& [name, value] : in.items()) {
    if (name != "params" && name != "self_velocity_mm_s" && name != "odometry_since_keyframe" && name != "keyframe" &&
        name != "current") {
      fail(name, "unknown key");
    }
  }
  ScoreInput input;
  input.params = defaults;
  if (in.contains("params")) read_params(in["params"], input.params);
  if (in.contains("self_velocity_mm_s")) {
    const auto v = numbers_at(in["self_velocity_mm_s"], "self_velocity_mm_s", 2);
    input.self_velocity = {v[0], v[1]};
  }
  input.keyframe = frame_at(in, "keyframe");
  input.current = frame_at(in, "current");
  if (in.contains("odometry_since_keyframe")) {
    const auto o = numbers_at(in["odometry_since_keyframe"], "odometry_since_keyframe", 3);
    // The keyframe sits at the odometry origin, the current frame where it walked to.
    input.current.odometry = perception::keyframe::OdometryPose(o[0], o[1], o[2]);
  }
  return input;
}

json score_json(const perception::keyframe::GateScore& s) {
  json matches = json::array();
  for (const auto& m : s.moving.matches) {
    matches.push_back({{"current", m.current}, {"keyframe", m.keyframe}, {"similarity", m.similarity}});
  }
  json merged = json::array();
  for (const bool m : s.moving.merged) merged.push_back(m);
  return {{"H_MO", s.h_mo},
          {"H_SO", s.h_so},
          {"lambda", s.lambda},
          {"e", s.utility},
          {"threshold", s.threshold},
          {"keyframe", s.keyframe},
          {"matches", matches},
          {"probabilities",
           {{"background", s.moving.background},
            {"candidates", s.moving.candidate_probability},
            {"merged", merged},
            {"outcomes", s.moving.outcomes}}},
          {"icp_error_mm", optional_json(s.stationary.icp_error_mm)},
          {"icp_current_to_keyframe_mm", optional_json(s.stationary.current_to_keyframe_mm)},
          {"icp_keyframe_to_current_mm", optional_json(s.stationary.keyframe_to_current_mm)},
          {"icp_iterations", s.stationary.icp_iterations},
          {"similarity_SO", s.stationary.similarity},
          {"p_SO", s.stationary.p_current}};
}

}  // namespace slat::tools::keyframe

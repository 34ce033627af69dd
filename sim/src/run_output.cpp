#include "slat/sim/run_output.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>

namespace slat::sim {

namespace {

// A robot counts as seen when enough of it shows to be detected.
constexpr double kMinVisibleFraction = 0.25;
constexpr std::size_t kMinRobotPixels = 150;
// visibility.jsonl keeps this many line points per frame ([x_mm, y_mm, u, v]).
constexpr std::size_t kLinePointsKept = 40;

const char* landmark_name(render::LandmarkType t) {
  switch (t) {
    case render::LandmarkType::LCorner: return "L";
    case render::LandmarkType::TCorner: return "T";
    case render::LandmarkType::XCorner: return "X";
    case render::LandmarkType::CentreCircle: return "centre_circle";
    case render::LandmarkType::PenaltyMark: return "penalty_mark";
    case render::LandmarkType::GoalPost: return "goal_post";
  }
  return "?";
}

}  // namespace

TumWriter::TumWriter(const std::filesystem::path& file) : out_(file) {
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  out_ << "# t x y z qx qy qz qw (field frame, metres)\n";
}

void TumWriter::write_raw(double t_s, double x_mm, double y_mm, double theta_rad) {
  char line[160];
  std::snprintf(line, sizeof line, "%.4f %.5f %.5f 0 0 0 %.7f %.7f\n", t_s, x_mm * 1e-3,
                y_mm * 1e-3, std::sin(theta_rad / 2), std::cos(theta_rad / 2));
  out_ << line;
}

CameraObservation observation_of(const render::Visibility& v, double t_s, int team, int player,
                                 const std::string& camera, std::uint64_t frame) {
  CameraObservation o{t_s, team, player, camera, frame, {}, {}};
  for (const auto& r : v.robots) {
    if (r.visible_fraction >= kMinVisibleFraction && r.pixel_count >= kMinRobotPixels) {
      o.robots.emplace(r.team, r.player);
    }
  }
  for (const auto& l : v.landmarks) o.landmark_types.insert(landmark_name(l.type));
  return o;
}

nlohmann::json visibility_json(const CameraObservation& o, const render::Visibility& v,
                               const core::RobotPose& observer) {
  const auto field_to_robot = observer.inverse();
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : v.robots) {
    const auto rel = field_to_robot * r.ground_point;
    robots.push_back({{"team", r.team},
                      {"player", r.player},
                      {"box", {r.box.u0, r.box.v0, r.box.u1, r.box.v1}},
                      {"ground_field_mm", {std::round(r.ground_point.x), std::round(r.ground_point.y)}},
                      {"ground_robot_mm", {std::round(rel.x), std::round(rel.y)}},
                      {"ground_in_image", r.ground_point_in_image},
                      {"visible_fraction", std::round(r.visible_fraction * 1000) / 1000}});
  }
  nlohmann::json landmarks = nlohmann::json::array();
  for (const auto& l : v.landmarks) {
    landmarks.push_back({{"type", landmark_name(l.type)},
                         {"field_mm", {std::round(l.position.x), std::round(l.position.y)}}});
  }
  // A sample of the visible line points (the renderer spreads them evenly).
  nlohmann::json line_points = nlohmann::json::array();
  const std::size_t step = std::max<std::size_t>(1, v.line_points.size() / kLinePointsKept);
  for (std::size_t i = 0; i < v.line_points.size(); i += step) {
    const auto& p = v.line_points[i];
    line_points.push_back({std::round(p.field.x), std::round(p.field.y), std::round(p.pixel.x()),
                           std::round(p.pixel.y())});
  }
  nlohmann::json j{{"t", std::round(o.t_s * 1000) / 1000},           {"team", o.team},
                   {"player", o.player},   {"camera", o.camera},
                   {"frame", o.frame},     {"robots", robots},
                   {"landmarks", landmarks}, {"line_points", line_points}};
  if (v.ball) {
    const auto rel = field_to_robot * v.ball->position;
    j["ball"] = {{"pixel", {std::round(v.ball->centre.x()), std::round(v.ball->centre.y())}},
                 {"radius_px", std::round(v.ball->radius_px * 10) / 10},
                 {"robot_mm", {std::round(rel.x), std::round(rel.y)}}};
  }
  return j;
}

void EventDetector::emit(const CameraObservation& before, const CameraObservation& now) {
  auto event = [&](const char* type, nlohmann::json detail) {
    events_.push_back({{"t", std::round(now.t_s * 1000) / 1000},
                       {"frame", now.frame},
                       {"team", now.team},
                       {"player", now.player},
                       {"camera", now.camera},
                       {"type", type},
                       {"detail", std::move(detail)}});
  };
  for (const auto& r : now.robots) {
    if (!before.robots.count(r)) event("robot_enters", {r.first, r.second});
  }
  for (const auto& r : before.robots) {
    if (!now.robots.count(r)) event("robot_leaves", {r.first, r.second});
  }
  if (now.robots.size() > before.robots.size()) {
    event("robot_count_rises", {{"from", before.robots.size()}, {"to", now.robots.size()}});
  }
  if (now.landmark_types != before.landmark_types) {
    event("landmarks_change", {{"from", before.landmark_types}, {"to", now.landmark_types}});
  }
}

void EventDetector::observe(const CameraObservation& o) {
  const std::string key = std::to_string(o.team) + "." + std::to_string(o.player) + "." + o.camera;
  auto& track = tracks_[key];
  if (!track.started) {
    track.stable = o;
    track.started = true;
    return;
  }
  const bool same_as_stable =
      o.robots == track.stable.robots && o.landmark_types == track.stable.landmark_types;
  if (same_as_stable) {
    track.candidate_frames = 0;
    return;
  }
  const bool same_as_candidate = track.candidate_frames > 0 &&
                                 o.robots == track.candidate.robots &&
                                 o.landmark_types == track.candidate.landmark_types;
  if (!same_as_candidate) {
    track.candidate = o;
    track.candidate_frames = 1;
  } else {
    ++track.candidate_frames;
  }
  if (track.candidate_frames >= hold_) {
    // The event happened when the change first showed.
    emit(track.stable, track.candidate);
    track.stable = track.candidate;
    track.candidate_frames = 0;
  }
}

}  // namespace slat::sim

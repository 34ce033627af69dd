#include "slat/eval/run_eval.hpp"

#include "slat/core/chi_square.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <Eigen/Cholesky>

#include <limits>
#include <numeric>
#include <optional>
#include <map>
#include <stdexcept>

namespace slat::eval {

namespace fs = std::filesystem;

namespace {

constexpr double kTrackMatchMm = 1000;
constexpr double kBallRecentS = 1.0;


/// Truth trajectories of every robot of the run, by "T_P".
std::map<std::string, Trajectory> truth_robots(const fs::path& run) {
  std::map<std::string, Trajectory> out;
  for (const auto& entry : fs::directory_iterator(run / "truth")) {
    const auto name = entry.path().stem().string();
    if (entry.path().extension() == ".tum" && name.rfind("robot_", 0) == 0) {
      out.emplace(name.substr(6), read_tum(entry.path()));
    }
  }
  return out;
}

/// sim-summary.json, or an empty object in runs without the file.
nlohmann::json sim_summary(const fs::path& run) {
  const auto file = run / "sim-summary.json";
  std::ifstream in(file);
  if (!in) return nlohmann::json::object();
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!summary.is_object()) throw std::runtime_error(file.string() + ": not a JSON object");
  for (const char* list : {"stack_robots", "ball_placements"}) {
    if (summary.contains(list) && !summary[list].is_array()) {
      throw std::runtime_error(file.string() + ": " + list + " is not a list");
    }
  }
  return summary;
}

/// What the robot's slat-net sent over the run ({messages, bytes}); none in
/// runs without slat-net.
std::optional<nlohmann::json> team_sent(const nlohmann::json& summary, const std::string& robot) {
  for (const auto& s : summary.value("stack_robots", nlohmann::json::array())) {
    if (!s.is_object()) continue;
    const auto id = std::to_string(s.value("team", 0)) + "_" + std::to_string(s.value("player", 0));
    if (id == robot && s.contains("team_sent")) return s["team_sent"];
  }
  return std::nullopt;
}

double distance(const StampedPose& p, double x, double y) { return std::hypot(p.x_mm - x, p.y_mm - y); }

/// When the sim's referee put the ball back (sim-summary.json), in time order.
std::vector<double> ball_placement_times(const fs::path& run, const nlohmann::json& summary) {
  std::vector<double> times;
  for (const auto& p : summary.value("ball_placements", nlohmann::json::array())) {
    if (!p.is_object() || !p.contains("t") || !p["t"].is_number()) {
      throw std::runtime_error((run / "sim-summary.json").string() + ": a ball placement without a time t");
    }
    times.push_back(p["t"].get<double>());
  }
  std::sort(times.begin(), times.end());
  return times;
}

/// Whether the referee moved the ball in (since, until]: an estimate last
/// seen before that cannot know where it lies now. The run folder's stamps
/// (a frame's t, the ball's age, the placement's t) are each rounded to the
/// millisecond.
bool placed_between(const std::vector<double>& placements, double since, double until) {
  constexpr double kRoundingS = 0.0015;
  const auto after = std::upper_bound(placements.begin(), placements.end(), since + kRoundingS);
  return after != placements.end() && *after <= until + kRoundingS;
}

}  // namespace

std::vector<nlohmann::json> read_jsonl(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::vector<nlohmann::json> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    try {
      out.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  return out;
}

std::vector<GateSample> read_gate_timeline(const fs::path& run, const std::string& robot) {
  std::vector<GateSample> out;
  for (const auto& record : read_jsonl(run / "keyframes" / ("robot_" + robot + ".jsonl"))) {
    GateSample g;
    g.t_s = record.at("t").get<double>();
    g.keyframe = record.value("keyframe", 0) != 0;
    if (const auto gate = record.find("gate"); gate != record.end()) {
      g.e = gate->value("e", 0.0);
      g.h_mo = gate->value("h_mo", 0.0);
      g.h_so = gate->value("h_so", 0.0);
      g.threshold = gate->value("threshold", 0.0);
    }
    if (const auto ms = record.find("ms"); ms != record.end()) g.perception_ms = ms->value("total_ms", 0.0);
    out.push_back(g);
  }
  return out;
}

std::vector<std::string> run_robots(const fs::path& run) {
  std::vector<std::string> out;
  if (!fs::is_directory(run / "estimate")) throw std::runtime_error((run / "estimate").string() + ": no such folder");
  for (const auto& entry : fs::directory_iterator(run / "estimate")) {
    const auto name = entry.path().stem().string();
    if (entry.path().extension() == ".tum" && name.rfind("robot_", 0) == 0) out.push_back(name.substr(6));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<bool> stood_still(const Trajectory& truth, double t_s) {
  constexpr double half_window_s = 0.05, max_speed_mm_s = 20, max_turn_rad_s = 0.05;
  const auto now = pose_at(truth, t_s);
  if (!now) return std::nullopt;
  auto before = pose_at(truth, t_s - half_window_s), after = pose_at(truth, t_s + half_window_s);
  if (!before) before = now;  // at the ends of the truth, the half window there is
  if (!after) after = now;
  if (after->t_s <= before->t_s) return std::nullopt;
  const double span_s = after->t_s - before->t_s;
  const double moved = std::hypot(after->x_mm - before->x_mm, after->y_mm - before->y_mm);
  const double turned = std::abs(std::remainder(after->theta_rad - before->theta_rad, 2.0 * M_PI));
  return moved < max_speed_mm_s * span_s && turned < max_turn_rad_s * span_s;
}

namespace {

/// Frames, keyframes and own-position errors (without alignment) split by
/// whether the robot stood still; what the truth does not cover is left out.
void split_by_motion(const Trajectory& truth, const Trajectory& estimate, const std::vector<GateSample>& gate,
                     RobotEval& r) {
  for (const auto& g : gate) {
    const auto still = stood_still(truth, g.t_s);
    if (!still) continue;  // outside the truth
    auto& phase = *still ? r.at_rest : r.moving;
    ++phase.frames;
    phase.keyframes += g.keyframe ? 1 : 0;
  }
  std::vector<double> resting, moving;
  for (const auto& e : estimate) {
    const auto q = pose_at(truth, e.t_s);
    const auto still = stood_still(truth, e.t_s);
    if (q && still) (*still ? resting : moving).push_back(std::hypot(e.x_mm - q->x_mm, e.y_mm - q->y_mm));
  }
  r.at_rest.position_mm = error_stats(std::move(resting));
  r.moving.position_mm = error_stats(std::move(moving));
}

}  // namespace

RobotEval evaluate_robot(const fs::path& run, const std::string& robot, Alignment alignment) {
  RobotEval r;
  r.robot = robot;
  const auto truths = truth_robots(run);
  const auto own_truth = truths.find(robot);
  if (own_truth == truths.end()) throw std::runtime_error(run.string() + ": no truth/robot_" + robot + ".tum");
  const auto& truth = own_truth->second;
  const auto estimate = read_tum(run / "estimate" / ("robot_" + robot + ".tum"));
  r.estimate = ate(truth, estimate, alignment);
  r.odometry = ate(truth, read_tum(run / "odometry" / ("robot_" + robot + ".tum")), alignment);
  r.odometry_over_estimate = r.estimate.position_mm.rmse > 0 ? r.odometry.position_mm.rmse / r.estimate.position_mm.rmse : 0;

  const auto gate = read_gate_timeline(run, robot);
  double perception_ms = 0;
  bool last_was_keyframe = false;
  for (const auto& g : gate) {
    ++r.frames;
    if (g.keyframe) ++r.keyframes;
    if (g.keyframe && last_was_keyframe) ++r.keyframes_after_keyframe;
    last_was_keyframe = g.keyframe;
    perception_ms += g.perception_ms;
  }
  const double duration_s = gate.size() >= 2 ? gate.back().t_s - gate.front().t_s : 0.0;
  if (duration_s > 0) {
    r.perception_ms_per_s = perception_ms / duration_s;
    r.keyframes_per_minute = 60.0 * static_cast<double>(r.keyframes) / duration_s;
  }
  r.keyframe_share = r.frames ? static_cast<double>(r.keyframes) / static_cast<double>(r.frames) : 0;
  split_by_motion(truth, estimate, gate, r);
  const auto summary = sim_summary(run);
  if (const auto sent = team_sent(summary, robot); sent && duration_s > 0) {
    r.team_messages_per_minute = 60.0 * sent->at("messages").get<double>() / duration_s;
    r.team_bytes_per_minute = 60.0 * sent->at("bytes").get<double>() / duration_s;
  }

  const auto team = robot.substr(0, robot.find('_'));
  const Trajectory ball_truth = read_tum(run / "truth" / "ball.tum");
  const auto placements = ball_placement_times(run, summary);
  std::vector<double> mates, tracks, opponent_tracks, balls, nees;
  double hypotheses = 0;
  std::size_t records = 0;
  for (const auto& w : read_jsonl(run / "estimate" / ("world_" + robot + ".jsonl"))) {
    const double t = w.at("t").get<double>();
    ++records;
    hypotheses += w.value("hypotheses", 0.0);
    if (w.contains("own_covariance") && w.contains("own")) {
      if (const auto q = pose_at(own_truth->second, t)) {
        Eigen::Matrix3d p;
        for (int i = 0; i < 9; ++i) p(i / 3, i % 3) = w["own_covariance"][static_cast<std::size_t>(i)].get<double>();
        const Eigen::Vector3d e(w["own"][0].get<double>() - q->x_mm, w["own"][1].get<double>() - q->y_mm,
                                std::remainder(w["own"][2].get<double>() - q->theta_rad, 2.0 * M_PI));
        const Eigen::LDLT<Eigen::Matrix3d> ldlt(p);
        if (ldlt.info() == Eigen::Success && ldlt.isPositive()) nees.push_back(e.dot(ldlt.solve(e)));
      }
    }
    for (const auto& m : w.value("teammates", nlohmann::json::array())) {
      const auto it = truths.find(team + "_" + std::to_string(m.at("player").get<int>()));
      if (it == truths.end()) continue;
      if (const auto q = pose_at(it->second, t)) {
        mates.push_back(distance(*q, m.at("pose")[0].get<double>(), m.at("pose")[1].get<double>()));
      }
    }
    for (const auto& k : w.value("tracks", nlohmann::json::array())) {
      const double x = k.at("position")[0].get<double>(), y = k.at("position")[1].get<double>();
      double nearest = std::numeric_limits<double>::infinity();
      std::string nearest_robot;
      for (const auto& [other, trajectory] : truths) {
        if (other == robot) continue;
        const auto q = pose_at(trajectory, t);
        if (q && distance(*q, x, y) < nearest) {
          nearest = distance(*q, x, y);
          nearest_robot = other;
        }
      }
      if (nearest <= kTrackMatchMm) {
        tracks.push_back(nearest);
        if (nearest_robot.substr(0, nearest_robot.find('_')) != team) opponent_tracks.push_back(nearest);
      } else {
        ++r.tracks_unmatched;
      }
    }
    const double ball_age = w.contains("ball") ? w["ball"].value("age_s", kBallRecentS + 1.0) : kBallRecentS + 1.0;
    if (ball_age <= kBallRecentS && !placed_between(placements, t - ball_age, t)) {
      if (const auto q = pose_at(ball_truth, t)) {
        balls.push_back(distance(*q, w["ball"]["position"][0].get<double>(), w["ball"]["position"][1].get<double>()));
      }
    }
  }
  r.teammates_mm = error_stats(std::move(mates));
  r.tracks_mm = error_stats(std::move(tracks));
  r.opponent_tracks_mm = error_stats(std::move(opponent_tracks));
  r.ball_mm = error_stats(std::move(balls));
  r.hypotheses_mean = records ? hypotheses / static_cast<double>(records) : 0;
  r.nees_frames = nees.size();
  if (!nees.empty()) {
    const auto n = static_cast<double>(nees.size());
    r.nees_mean = std::accumulate(nees.begin(), nees.end(), 0.0) / n;
    r.nees_within_99 = static_cast<double>(std::count_if(nees.begin(), nees.end(),
                                                         [](double x) { return x <= core::kChiSquare3Dof99; })) / n;
    r.nees_within_bounds = static_cast<double>(std::count_if(nees.begin(), nees.end(), [](double x) {
                             return x >= core::kChiSquare3DofLow995 && x <= core::kChiSquare3DofHigh995;
                           })) / n;
  }
  return r;
}

nlohmann::json to_json(const ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"max", s.max}};
}

nlohmann::json to_json(const AteResult& a) {
  return {{"position_mm", to_json(a.position_mm)}, {"heading_deg_rmse", a.heading_rad.rmse * 180.0 / M_PI}};
}

nlohmann::json to_json(const RobotEval& r) {
  return {{"robot", r.robot},
          {"frames", r.frames},
          {"keyframes", r.keyframes},
          {"keyframes_after_keyframe", r.keyframes_after_keyframe},
          {"keyframe_share", r.keyframe_share},
          {"estimate", to_json(r.estimate)},
          {"odometry", to_json(r.odometry)},
          {"odometry_over_estimate", r.odometry_over_estimate},
          {"teammates_mm", to_json(r.teammates_mm)},
          {"tracks_mm", to_json(r.tracks_mm)},
          {"opponent_tracks_mm", to_json(r.opponent_tracks_mm)},
          {"tracks_unmatched", r.tracks_unmatched},
          {"ball_mm", to_json(r.ball_mm)},
          {"hypotheses_mean", r.hypotheses_mean},
          {"nees", {{"frames", r.nees_frames}, {"mean", r.nees_mean}, {"within_99", r.nees_within_99}, {"within_bounds", r.nees_within_bounds}}},
          {"perception_ms_per_s", r.perception_ms_per_s},
          {"team_messages_per_minute", r.team_messages_per_minute ? nlohmann::json(*r.team_messages_per_minute) : nlohmann::json(nullptr)},
          {"team_bytes_per_minute", r.team_bytes_per_minute ? nlohmann::json(*r.team_bytes_per_minute) : nlohmann::json(nullptr)},
          {"keyframes_per_minute", r.keyframes_per_minute},
          {"at_rest", to_json(r.at_rest)},
          {"moving", to_json(r.moving)}};
}

nlohmann::json to_json(const MotionPhaseEval& p) {
  return {{"frames", p.frames}, {"keyframes", p.keyframes}, {"position_mm", to_json(p.position_mm)}};
}

}  // namespace slat::eval

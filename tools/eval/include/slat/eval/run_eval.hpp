#pragma once
// What a sim run folder says about localization, per stack robot:
//   truth/robot_T_P.tum, truth/ball.tum   ground truth (slat-sim)
//   odometry/robot_T_P.tum                dead reckoning from the start pose (slat-sim)
//   estimate/robot_T_P.tum                localization's own pose per frame
//   estimate/world_T_P.jsonl              its whole world model per frame
//   keyframes/robot_T_P.jsonl             the gate's decision per frame
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/eval/trajectory.hpp"

namespace slat::eval {

/// The frames of a run in which the robot stood still by its truth, or
/// moved: how many, how many of them were keyframes, and the own position's
/// error in them.
struct MotionPhaseEval {
  std::size_t frames = 0;
  std::size_t keyframes = 0;
  ErrorStats position_mm;  // without alignment
  double keyframe_share() const {
    return frames ? static_cast<double>(keyframes) / static_cast<double>(frames) : 0.0;
  }
};

/// Whether the truth says the robot stood still at t: over the 0.1 s around
/// it (what of it the truth covers), slower than 20 mm/s and turning slower
/// than 0.05 rad/s. None where the truth does not cover t.
std::optional<bool> stood_still(const Trajectory& truth, double t_s);

struct RobotEval {
  std::string robot;  // "T_P"
  std::size_t frames = 0;
  std::size_t keyframes = 0;
  std::size_t keyframes_after_keyframe = 0;  // whose frame just before was a keyframe too
  double keyframe_share = 0;
  AteResult estimate;  // own pose against the truth
  AteResult odometry;
  double odometry_over_estimate = 0;  // ATE RMSE ratio: > 1 means localization beats dead reckoning
  ErrorStats teammates_mm;   // teammates' positions in the world model against their truth
  ErrorStats tracks_mm;      // each track against the nearest other robot (within 1 m)
  ErrorStats opponent_tracks_mm;  // those of them whose nearest robot is of the other team
  std::size_t tracks_unmatched = 0;  // track samples with no robot within 1 m
  ErrorStats ball_mm;        // the ball when seen within the last second (and not put back by the referee since)
  double hypotheses_mean = 0;
  /// Normalised estimation error squared of the own pose (3 dof) per frame
  /// against the truth: its mean (3 if consistent) and the share of frames
  /// below the chi-square 99 % bound (11.34).
  double nees_mean = 0;
  double nees_within_99 = 0;      ///< share below the one-sided 99 % bound
  double nees_within_bounds = 0;  ///< share inside the two-sided 99 % interval
  std::size_t nees_frames = 0;
  double perception_ms_per_s = 0;  // perception's CPU time per second of sim time
  double keyframes_per_minute = 0; // = team messages per minute (one per keyframe)
  MotionPhaseEval at_rest, moving;
  // What its slat-net sent, from sim-summary.json (none without slat-net).
  std::optional<double> team_messages_per_minute;
  std::optional<double> team_bytes_per_minute;
};

/// One frame's gate decision as slat-sim recorded it.
struct GateSample {
  double t_s = 0;
  bool keyframe = false;
  double e = 0, h_mo = 0, h_so = 0, threshold = 0;
  double perception_ms = 0;  // the frame's whole cost in slat-perception (0: not recorded)
};
std::vector<GateSample> read_gate_timeline(const std::filesystem::path& run, const std::string& robot);

/// The records of a JSON-lines file (blank lines skipped); errors name file:line.
std::vector<nlohmann::json> read_jsonl(const std::filesystem::path& file);

/// The robots of a run: every estimate/robot_*.tum.
std::vector<std::string> run_robots(const std::filesystem::path& run);
/// Throws std::runtime_error naming the file when something is missing or bad.
RobotEval evaluate_robot(const std::filesystem::path& run, const std::string& robot,
                         Alignment alignment = Alignment::none);

nlohmann::json to_json(const ErrorStats& s);
nlohmann::json to_json(const AteResult& a);
nlohmann::json to_json(const MotionPhaseEval& p);
nlohmann::json to_json(const RobotEval& r);

}  // namespace slat::eval

#include "robot_recorder.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>

#include "robot_records.hpp"

namespace slat::sim {

namespace fs = std::filesystem;

std::string robot_id(int team, int player) { return std::to_string(team) + "_" + std::to_string(player); }

RobotRecorder::RobotRecorder(const fs::path& run, const ScenarioRobot& robot, shm::BoardName perception,
                             shm::BoardName behavior)
    : flip_(robot.team == 2 ? -1.0 : 1.0),
      perception_(std::move(perception)),
      behavior_(std::move(behavior)),
      odometry_tum_(run / "odometry" / ("robot_" + robot_id(robot.team, robot.player) + ".tum")),
      estimate_tum_(run / "estimate" / ("robot_" + robot_id(robot.team, robot.player) + ".tum")),
      world_log_(run / "estimate" / ("world_" + robot_id(robot.team, robot.player) + ".jsonl")),
      keyframes_(run / "keyframes" / ("robot_" + robot_id(robot.team, robot.player) + ".jsonl")),
      behavior_log_(run / "behavior" / ("robot_" + robot_id(robot.team, robot.player) + ".jsonl")) {}

double RobotRecorder::odometry_rmse_mm() const {
  return odometry_samples_ ? std::sqrt(odometry_sq_error_sum_ / static_cast<double>(odometry_samples_)) : 0.0;
}

void RobotRecorder::record(const SimRobot& robot, const std::optional<motion::MotionState>& state, double t_s,
                           double dt_s, core::Nanoseconds sim_now) {
  if (state) write_odometry(robot, *state, t_s, dt_s);
  record_perception(t_s, sim_now);
  record_behavior(t_s);
}

void RobotRecorder::write_odometry(const SimRobot& robot, const motion::MotionState& state, double t, double dt_s) {
  const auto& odo = state.sample.odometry;
  if (!first_odometry_) first_odometry_ = odo;
  const core::RobotPose estimate = robot.config.start * (first_odometry_->inverse() * odo);
  odometry_tum_.write(t, estimate);
  const double error = core::distance(estimate.position(), robot.pose.position());
  odometry_sq_error_sum_ += error * error;
  ++odometry_samples_;
  path_mm_ += std::hypot(robot.velocity.vx_mm_s, robot.velocity.vy_mm_s) * dt_s;
}

/// Per perception frame: the gate's decision and localization's world
/// model (the own pose also as TUM, for the trajectory tools).
void RobotRecorder::record_perception(double t, core::Nanoseconds sim_now) {
  if (!perception_.open() || perception_.entry<"frame">().version() <= perception_seen_) return;
  const auto frame = perception_.read<"frame">();
  if (!frame) return;
  perception_seen_ = frame->info.version;
  keyframes_ << gate_record(t, frame->value).dump() << '\n';
  record_world(t, sim_now, frame->value);
}

/// One line of keyframes/robot_T_P.jsonl: the gate's decision with every
/// value it computed and its inputs (the candidates' ground points and the
/// odometry), so that slat-keyframe can replay the run with other
/// parameters. Candidates are the frame's only if written for it.
nlohmann::json RobotRecorder::gate_record(double t, const perception::FrameInfo& frame) {
  nlohmann::json record{{"t", std::round(t * 1000) / 1000},
                        {"frame", frame.frame_number},
                        {"camera", frame.camera},
                        {"keyframe", frame.keyframe}};
  const auto status = perception_.read<"keyframe">();
  if (!status || status->value.frame_number != frame.frame_number) return record;
  record["gate"] = shm::to_json_value(status->value);
  const auto same_frame = [&](const auto& entry) { return entry && entry->info.stamp_ns == frame.stamp_ns; };
  if (const auto timing = perception_.read<"timing">(); same_frame(timing)) {
    record["ms"] = shm::to_json_value(timing->value);  // perception's cost of the frame, per stage
  }
  const auto round_mm = [](const auto& p) { return nlohmann::json{std::round(p.x), std::round(p.y)}; };
  if (const auto moving = perception_.read<"moving">(); same_frame(moving)) {
    auto& out = record["moving"] = nlohmann::json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(moving->value.count, moving->value.candidates.size()); ++i) {
      const auto& c = moving->value.candidates[i];
      if (c.ground_valid) out.push_back(round_mm(c.ground));
    }
  }
  if (const auto lines = perception_.read<"lines">(); same_frame(lines)) {
    auto& out = record["lines"] = nlohmann::json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(lines->value.count, lines->value.points.size()); ++i) {
      out.push_back(round_mm(lines->value.points[i].ground));
    }
  }
  if (const auto found = perception_.read<"detections">(); frame.keyframe && same_frame(found)) {
    record["detections"] = detections_record(found->value);
  }
  return record;
}

/// estimate/world_T_P.jsonl: localization's world model of the frame, and
/// the own pose in estimate/robot_T_P.tum.
void RobotRecorder::record_world(double t, core::Nanoseconds sim_now, const perception::FrameInfo& frame) {
  const auto world = perception_.read<"world">();
  if (!world || world->info.stamp_ns != frame.stamp_ns) return;
  const auto& w = world->value;
  t -= core::to_seconds(sim_now - frame.stamp_ns);  // the frame's own time, not this tick's
  if (w.own.valid) estimate_tum_.write(t, to_sim_field(w.own.pose, flip_));  // unknown while penalised
  world_log_ << world_record(w, t, frame.keyframe != 0, flip_).dump() << '\n';
}

/// One line of behavior/robot_T_P.jsonl whenever the game state, the role
/// or the role's state changes, and twice a second anyway.
void RobotRecorder::record_behavior(double t) {
  const auto status = behavior_.read<"status">();
  if (!status) return;
  const auto& b = status->value;
  const std::string what = fmt::format("{}/{}/{}", b.game.view(), b.role.view(), b.state.view());
  if (what == last_behavior_ && t < next_behavior_s_) return;
  last_behavior_ = what;
  next_behavior_s_ = t + 0.5;
  const auto pose = [](const core::RobotPose& p) {
    return nlohmann::json{std::round(p.x()), std::round(p.y()), std::round(core::rad_to_deg(p.theta()) * 10) / 10};
  };
  behavior_log_ << nlohmann::json{{"t", std::round(t * 1000) / 1000}, {"game", b.game}, {"role", b.role},
                                  {"state", b.state}, {"target", pose(b.target)},
                                  {"believed", pose(b.believed_pose)}}.dump()
                << '\n';
}

}  // namespace slat::sim

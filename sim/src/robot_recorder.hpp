#pragma once
// The run folder's record of one stack robot, written every tick from its
// boards and the world:
//   odometry/robot_T_P.tum    its odometry, placed at its start pose
//   estimate/robot_T_P.tum    localization's own pose per perception frame
//   estimate/world_T_P.jsonl  localization's whole world model per frame
//   keyframes/robot_T_P.jsonl the gate's decision per frame, with its inputs
//   behavior/robot_T_P.jsonl  its behavior's game state, role, state, target
// and, for the summary, how far its odometry was off the truth.
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "slat/behavior/board.hpp"
#include "slat/motion/board.hpp"
#include "slat/perception/board.hpp"
#include "slat/shm/board_spec.hpp"
#include "slat/sim/run_output.hpp"
#include "slat/sim/world.hpp"

namespace slat::sim {

/// robot_T_P: how run folders name a robot's files.
std::string robot_id(int team, int player);

class RobotRecorder {
 public:
  RobotRecorder(const std::filesystem::path& run, const ScenarioRobot& robot, shm::BoardName perception,
                shm::BoardName behavior);

  /// One tick at sim time t_s (sim_now its clock): the odometry of `state`
  /// against the truth, and what perception and behavior wrote since.
  void record(const SimRobot& robot, const std::optional<motion::MotionState>& state, double t_s, double dt_s,
              core::Nanoseconds sim_now);

  double path_m() const { return path_mm_ * 1e-3; }
  double odometry_rmse_mm() const;

 private:
  void write_odometry(const SimRobot& robot, const motion::MotionState& state, double t_s, double dt_s);
  void record_perception(double t_s, core::Nanoseconds sim_now);
  nlohmann::json gate_record(double t_s, const perception::FrameInfo& frame);
  void record_world(double t_s, core::Nanoseconds sim_now, const perception::FrameInfo& frame);
  void record_behavior(double t_s);

  double flip_;  // -1 for team 2, which localizes in its own team's frame
  shm::Reader<perception::Board> perception_;
  shm::Reader<behavior::Board> behavior_;
  std::uint64_t perception_seen_ = 0;
  TumWriter odometry_tum_;
  TumWriter estimate_tum_;
  std::ofstream world_log_;
  std::ofstream keyframes_;
  std::ofstream behavior_log_;
  std::string last_behavior_;  // game/role/state of the latest line
  double next_behavior_s_ = 0;
  std::optional<core::Pose2D<core::OdometryFrame, core::RobotFrame>> first_odometry_;
  double odometry_sq_error_sum_ = 0;
  std::size_t odometry_samples_ = 0;
  double path_mm_ = 0;
};

}  // namespace slat::sim

#pragma once
// slat-sim's world loop: each tick it takes every stack robot's latest motion
// state, steps the world (sim/world.hpp), lets the referee send the game's
// packets, writes the truth, hands the cameras' frames to perception and
// records the run folder; in lockstep it then drives the team's phases.
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera_feed.hpp"
#include "game_controller_sender.hpp"
#include "lockstep_driver.hpp"
#include "robot_recorder.hpp"
#include "slat/runtime/process.hpp"
#include "slat/sim/run_output.hpp"
#include "slat/sim/scenario.hpp"
#include "slat/sim/truth_board.hpp"
#include "slat/sim/world.hpp"

namespace slat::sim {

struct SimOptions {
  std::filesystem::path scenario;
  std::string gc_address = "127.255.255.255";  // the sim's GameController broadcasts here
  int gc_port = 3838;
  std::filesystem::path out;
  double duration_s = 0;            // 0: the scenario's
  std::vector<std::string> expect;  // process kinds of each stack robot (lockstep)
  double ack_timeout_s = 60;
  bool record_frames = false;  // the upper cameras' grey images to frames/ (gate baselines)
};

class Simulation {
 public:
  Simulation(runtime::Context& ctx, const SimOptions& options);
  void run();

 private:
  /// What the sim keeps of one stack robot: its motion input and its record.
  struct StackRobot {
    std::size_t index = 0;  // into World::robots()
    std::unique_ptr<shm::Reader<motion::Board>> motion;
    std::optional<motion::MotionState> latest;
    std::unique_ptr<RobotRecorder> recorder;
  };

  void add_stack_robot(std::size_t index);
  void run_real_time();
  void run_lockstep();
  void tick(core::Nanoseconds sim_now, double dt_s);
  void write_truth(double dt_s);
  void publish_clock(runtime::Phase phase, bool running = true);
  void finish();
  nlohmann::json stack_robot_summary(const StackRobot& s);

  runtime::Context& ctx_;
  SimOptions options_;
  core::FieldModel field_;
  Scenario scenario_;
  World world_;
  shm::Writer<runtime::ClockBoard> clock_board_;
  shm::Writer<TruthBoard> truth_board_;
  GameControllerSender game_controller_;
  CameraFeed cameras_;
  LockstepDriver lockstep_;
  std::vector<StackRobot> stack_;
  std::map<std::string, std::unique_ptr<TumWriter>> truth_tum_;
  std::unique_ptr<TumWriter> ball_tum_;
  std::ofstream visibility_;
  EventDetector events_;
  double duration_s_ = 0;
  std::uint64_t tick_ = 0;
  core::Nanoseconds sim_now_ = 0;
  core::Nanoseconds wall_start_ = 0;
};

}  // namespace slat::sim

// slat-sim: the simulated world of a scenario. It moves the robots (stack
// robots by what their motion executed, through the error model; scripted
// robots by their script), renders every stack robot's camera, writes the
// ground truth, and in lockstep drives the whole team's clock (simulation.hpp).
//
// reads:  every stack robot's motion board (state), and for the run folder
//         its perception, behavior and team boards
// writes: every stack robot's camera board, the sim's clock and truth boards,
//         the run folder, the GameController's packets (UDP)
#include "simulation.hpp"

using namespace slat;

int main(int argc, char** argv) {
  runtime::Process process("slat-sim", "Simulated world, cameras and ground truth of a scenario");
  sim::SimOptions o;
  auto& cli = process.cli();
  cli.add_option("--scenario", o.scenario, "scenario file")->required()->check(CLI::ExistingFile);
  cli.add_option("--out", o.out, "run folder")->required();
  cli.add_option("--duration", o.duration_s, "seconds to simulate (default: the scenario's)")
      ->check(CLI::Range(0.0, 3600.0));
  cli.add_option("--expect", o.expect, "lockstep: process kinds each stack robot runs")
      ->delimiter(',')
      ->check(CLI::IsMember({"motion", "perception", "behavior", "net"}));
  cli.add_option("--ack-timeout", o.ack_timeout_s, "lockstep: seconds to wait for a process");
  cli.add_flag("--record-frames", o.record_frames, "write the upper cameras' grey frames to RUN/frames/");
  cli.add_option("--gc-address", o.gc_address, "where the scenario's GameController packets go");
  cli.add_option("--gc-port", o.gc_port, "their UDP port")->check(CLI::Range(1, 65535));
  return process.run(argc, argv, [&](runtime::Context& ctx) {
    sim::Simulation sim(ctx, o);
    sim.run();
  });
}

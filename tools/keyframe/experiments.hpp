#pragma once
// The keyframe experiments of the thesis (§5.1-5.2) on recorded sim runs:
// keyframe timelines and counts over PR x tau (Figures 5.2-5.4), event
// recall and precision per tau for the gate and its baselines at matched
// keyframe ratios (Figures 5.5, 5.7), entropy over time (Figures 5.6b,
// 5.8b). Writes PNGs and results.json to the output folder.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "slat/perception/keyframe/params.hpp"

namespace slat::tools::keyframe {

struct ExperimentRun {
  std::string name;  // the scenario's: fig51a-still-watcher, fig51b-walking-watcher, line-tour
  std::filesystem::path folder;
  std::string robot = "1_1";
};

nlohmann::json run_experiments(const std::vector<ExperimentRun>& runs, const perception::keyframe::GateParams& base,
                               const std::filesystem::path& out);

}  // namespace slat::tools::keyframe

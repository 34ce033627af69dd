#pragma once
// One gate comparison as JSON, in and out (slat-keyframe score).
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "slat/perception/keyframe/gate.hpp"

namespace slat::tools::keyframe {

/// A comparison: the keyframe's and the current frame's candidates, the
/// robot's motion and the gate's parameters.
struct ScoreInput {
  perception::keyframe::EntropyGateParams params;
  perception::keyframe::GateContent keyframe;
  perception::keyframe::GateContent current;
  Eigen::Vector2d self_velocity{0, 0};
};

/// Bad input: the message names the JSON path ("current.moving[2]: ...").
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the input format over `defaults` (from config/keyframe.yaml).
ScoreInput parse_score_input(const nlohmann::json& in, const perception::keyframe::EntropyGateParams& defaults);

/// Every intermediate value of the score as JSON.
nlohmann::json score_json(const perception::keyframe::GateScore& score);

}  // namespace slat::tools::keyframe

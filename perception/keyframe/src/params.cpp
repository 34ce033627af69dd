#include "slat/perception/keyframe/params.hpp"

namespace slat::perception::keyframe {
namespace {

using core::ConfigNode;

constexpr std::array kMethods{"entropy", "histogram", "orb", "fixed_rate"};

template <class T>
void read_positive(const ConfigNode& n, std::string_view key, T& value) {
  value = n.get<T>(key, value, core::positive<T>());
}

void read_threshold(const ConfigNode& n, ThresholdParams& p) {
  if (n.has("threshold")) {
    if (n.get_optional<std::string>("threshold") == "adaptive") {
      p.adaptive = true;
    } else {
      p.adaptive = false;
      p.tau = n.require<double>("threshold", core::in_closed(0.0, 1.0));
    }
  }
  if (const auto a = n.optional_child("adaptive")) {
    p.adaptive_without_moving = a->get<double>("without_moving", p.adaptive_without_moving, core::in_closed(0.0, 1.0));
    p.adaptive_with_moving = a->get<double>("with_moving", p.adaptive_with_moving, core::in_closed(0.0, 1.0));
    a->check_no_unknown_keys();
  }
}

void read_entropy(const ConfigNode& n, EntropyGateParams& p) {
  read_threshold(n, p.threshold);
  read_positive(n, "predicted_range_mm", p.moving.predicted_range_mm);
  read_positive(n, "max_speed_mm_s", p.moving.max_speed_mm_s);
  p.moving.epsilon = n.get<double>("epsilon", p.moving.epsilon, core::in_closed(0.0, 1.0));
  read_positive(n, "c", p.stationary.c);
  p.stationary.min_points = n.get<int>("min_line_points", p.stationary.min_points, core::at_least(1));
  p.stationary.symmetric_error = n.get<bool>("symmetric_error", p.stationary.symmetric_error);
  p.stationary.max_range_mm = n.get<double>("max_line_range_mm", p.stationary.max_range_mm, core::at_least(0.0));
  p.max_frames_between = n.get<int>("max_frames_between", p.max_frames_between, core::at_least(0));
  p.min_frames_between = n.get<int>("min_frames_between", p.min_frames_between, core::at_least(0));
  if (p.max_frames_between > 0 && p.min_frames_between > p.max_frames_between) {
    n.fail("min_frames_between", "is " + std::to_string(p.min_frames_between) + ", above max_frames_between (" +
                                     std::to_string(p.max_frames_between) + ")");
  }
  p.max_walk_between_mm = n.get<double>("max_walk_between_mm", p.max_walk_between_mm, core::at_least(0.0));
  p.max_turn_between_rad = n.get<double>("max_turn_between_rad", p.max_turn_between_rad, core::at_least(0.0));
  p.stationary_term_alone = n.get<bool>("stationary_term_alone", p.stationary_term_alone);
  if (const auto icp = n.optional_child("icp")) {
    read_positive(*icp, "max_iterations", p.stationary.icp.max_iterations);
    read_positive(*icp, "max_correspondence_mm", p.stationary.icp.max_correspondence_mm);
    read_positive(*icp, "converged_mm", p.stationary.icp.converged_mm);
    p.stationary.icp.downsample_cell_mm =
        icp->get<double>("downsample_cell_mm", p.stationary.icp.downsample_cell_mm, core::at_least(0.0));
    icp->check_no_unknown_keys();
  }
  if (const auto still = n.optional_child("still")) {
    read_positive(*still, "translation_mm", p.still.translation_mm);
    read_positive(*still, "rotation_rad", p.still.rotation_rad);
    still->check_no_unknown_keys();
  }
  n.check_no_unknown_keys();
}

}  // namespace

std::string_view method_name(GateMethod method) { return kMethods[static_cast<std::size_t>(method)]; }

GateParams parse_gate_params(const ConfigNode& root) {
  GateParams p;
  const auto method = root.get<std::string>("method", "entropy",
                                            core::one_of({kMethods.begin(), kMethods.end()}));
  for (std::size_t i = 0; i < kMethods.size(); ++i) {
    if (method == kMethods[i]) p.method = static_cast<GateMethod>(i);
  }
  if (const auto n = root.optional_child("entropy")) read_entropy(*n, p.entropy);
  if (const auto n = root.optional_child("histogram")) {
    read_positive(*n, "threshold_bits", p.histogram.threshold_bits);
    n->check_no_unknown_keys();
  }
  if (const auto n = root.optional_child("orb")) {
    read_positive(*n, "features", p.orb.features);
    p.orb.min_tracked_share = n->get<double>("min_tracked_share", p.orb.min_tracked_share, core::in_closed(0.0, 1.0));
    read_positive(*n, "max_frames", p.orb.max_frames);
    read_positive(*n, "max_hamming_distance", p.orb.max_hamming_distance);
    p.orb.ratio = n->get<double>("ratio", p.orb.ratio, core::in_open(0.0, 1.0 + 1e-12));
    n->check_no_unknown_keys();
  }
  if (const auto n = root.optional_child("fixed_rate")) {
    read_positive(*n, "every", p.fixed_rate.every);
    n->check_no_unknown_keys();
  }
  root.check_no_unknown_keys();
  return p;
}

GateParams load_gate_params(const std::filesystem::path& config_dir) {
  return parse_gate_params(ConfigNode::load(config_dir / "keyframe.yaml"));
}

}  // namespace slat::perception::keyframe

#pragma once
// Special actions as timed joint keyframes (config/motions/<name>.yaml):
//
//   stiffness: 0.8            # default for the keyframes
//   contact_s: 0.95           # optional, kicks: when the swinging foot meets a ball before it
//   keyframes:
//     - duration_s: 0.5       # time to reach this keyframe from the last
//       stiffness: 0.9        # optional
//       joints: {LHipPitch: -0.4, RHipPitch: -0.4}
//
// A joint a keyframe does not name keeps its previous target (the pose the
// motion started from, for the first keyframe). Values must lie within the
// NAO v6 limits; RHipYawPitch is another name of LHipYawPitch.
#include <bitset>
#include <filesystem>
#include <string>
#include <vector>

#include "slat/core/config.hpp"
#include "slat/motion/joints.hpp"

namespace slat::motion {

struct Keyframe {
  double duration_s = 0.5;
  double stiffness = 0.8;
  JointArray joints{};
  std::bitset<kJointCount> set;  // which joints this keyframe names
};

struct KeyframeMotion {
  std::string name;
  std::vector<Keyframe> keyframes;
  /// Kicks: seconds into the motion when the swinging foot meets a ball in
  /// front of it (the sim kicks the ball then, perception tells its ball
  /// tracker); 0: the motion kicks nothing.
  double contact_s = 0.0;
  double duration_s() const;
};

/// Reads one motion from a parsed config node (errors name file:line: key).
KeyframeMotion parse_keyframe_motion(const core::ConfigNode& node, std::string name);
/// config_dir/motions/<name>.yaml.
KeyframeMotion load_keyframe_motion(const std::filesystem::path& config_dir, const std::string& name);

/// Plays a motion from a starting pose: cosine interpolation between keyframes.
class KeyframePlayer {
 public:
  void start(const KeyframeMotion& motion, const JointArray& from, double from_stiffness);
  /// Advances by dt; returns false once the motion is over (it holds its last pose).
  bool step(double dt_s);
  bool playing() const { return motion_ != nullptr && !done_; }
  /// Time since start (s): where in the motion the body is.
  double elapsed_s() const { return elapsed_; }
  /// The motion's contact time (see KeyframeMotion::contact_s); 0 when none plays.
  double contact_s() const { return motion_ != nullptr ? motion_->contact_s : 0.0; }
  const std::string& name() const;
  const JointArray& joints() const { return joints_; }
  double stiffness() const { return stiffness_; }

 private:
  const KeyframeMotion* motion_ = nullptr;
  std::size_t index_ = 0;
  double t_ = 0;
  double elapsed_ = 0;
  bool done_ = true;
  JointArray from_{}, to_{}, joints_{};
  double from_stiffness_ = 0, stiffness_ = 0;
  void begin_keyframe();
};

}  // namespace slat::motion

#include "slat/motion/keyframes.hpp"

#include <algorithm>
#include <cmath>

#include "slat/core/angle.hpp"

namespace slat::motion {

double KeyframeMotion::duration_s() const {
  double total = 0;
  for (const auto& k : keyframes) total += k.duration_s;
  return total;
}

KeyframeMotion parse_keyframe_motion(const core::ConfigNode& node, std::string name) {
  KeyframeMotion motion;
  motion.name = std::move(name);
  const double stiffness = node.get<double>("stiffness", 0.8, core::in_closed(0.0, 1.0));
  for (const auto& k : node.sequence("keyframes")) {
    Keyframe frame;
    frame.duration_s = k.require<double>("duration_s", core::positive<double>());
    frame.stiffness = k.get<double>("stiffness", stiffness, core::in_closed(0.0, 1.0));
    const auto joints = k.child("joints");
    for (const auto& joint_name : joints.keys()) {
      const auto joint = joint_from_name(joint_name);
      if (!joint) joints.fail(joint_name, "unknown joint (the NAO v6 joint names, e.g. LHipPitch)");
      const JointRange range = kNaoV6Limits[index(*joint)];
      frame.joints[index(*joint)] =
          joints.require<double>(joint_name, core::in_closed(range.min, range.max));
      frame.set.set(index(*joint));
    }
    motion.keyframes.push_back(frame);
  }
  if (motion.keyframes.empty()) node.fail("keyframes", "needs at least one keyframe");
  motion.contact_s = node.get<double>("contact_s", 0.0, core::in_closed(0.0, motion.duration_s()));
  node.check_no_unknown_keys();
  return motion;
}

KeyframeMotion load_keyframe_motion(const std::filesystem::path& config_dir, const std::string& name) {
  return parse_keyframe_motion(core::load_config(config_dir, "motions/" + name + ".yaml"), name);
}

void KeyframePlayer::start(const KeyframeMotion& motion, const JointArray& from, double from_stiffness) {
  motion_ = &motion;
  index_ = 0;
  t_ = 0;
  elapsed_ = 0;
  done_ = false;
  joints_ = from;
  stiffness_ = from_stiffness;
  begin_keyframe();
}

void KeyframePlayer::begin_keyframe() {
  from_ = joints_;
  from_stiffness_ = stiffness_;
  const Keyframe& k = motion_->keyframes[index_];
  to_ = from_;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (k.set.test(i)) to_[i] = k.joints[i];
  }
}

bool KeyframePlayer::step(double dt_s) {
  if (!playing()) return false;
  t_ += dt_s;
  elapsed_ += dt_s;
  while (true) {
    const Keyframe& k = motion_->keyframes[index_];
    const double s = std::min(1.0, t_ / k.duration_s);
    const double w = 0.5 * (1 - std::cos(core::kPi * s));
    for (std::size_t i = 0; i < kJointCount; ++i) joints_[i] = from_[i] + w * (to_[i] - from_[i]);
    stiffness_ = from_stiffness_ + w * (k.stiffness - from_stiffness_);
    if (s < 1.0) return true;
    t_ -= k.duration_s;
    if (++index_ == motion_->keyframes.size()) {
      done_ = true;
      return false;
    }
    begin_keyframe();
  }
}

const std::string& KeyframePlayer::name() const {
  static const std::string none;
  return motion_ ? motion_->name : none;
}

}  // namespace slat::motion

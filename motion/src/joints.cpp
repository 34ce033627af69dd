#include "slat/motion/joints.hpp"

namespace slat::motion {

std::optional<Joint> joint_from_name(std::string_view name) {
  if (name == "RHipYawPitch") return Joint::LHipYawPitch;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (kJointNames[i] == name) return static_cast<Joint>(i);
  }
  return std::nullopt;
}

JointArray clamp_to_limits(const JointArray& joints) {
  JointArray out{};
  for (std::size_t i = 0; i < kJointCount; ++i) out[i] = kNaoV6Limits[i].clamp(joints[i]);
  return out;
}

bool within_limits(const JointArray& joints) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!kNaoV6Limits[i].contains(joints[i])) return false;
  }
  return true;
}

}  // namespace slat::motion

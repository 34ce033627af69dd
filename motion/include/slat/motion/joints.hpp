#pragma once
// The NAO v6 joints in the order of the LoLA documentation (the order of
// every 25-element joint array LoLA sends and receives), their names and the
// joint limits of the NAO v6 documentation (Aldebaran/SoftBank "NAO - joints",
// in rad). RHipYawPitch is no joint of its own: it is driven by the same motor
// as LHipYawPitch, so LoLA has no slot for it.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace slat::motion {

enum class Joint : std::size_t {
  HeadYaw, HeadPitch,
  LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll, LWristYaw,
  LHipYawPitch, LHipRoll, LHipPitch, LKneePitch, LAnklePitch, LAnkleRoll,
  RHipRoll, RHipPitch, RKneePitch, RAnklePitch, RAnkleRoll,
  RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll, RWristYaw,
  LHand, RHand,
};
inline constexpr std::size_t kJointCount = 25;

/// One value per joint, indexed by Joint (LoLA order).
using JointArray = std::array<double, kJointCount>;

constexpr std::size_t index(Joint j) { return static_cast<std::size_t>(j); }

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "HeadYaw", "HeadPitch",
    "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
    "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
    "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw",
    "LHand", "RHand"};

constexpr std::string_view joint_name(Joint j) { return kJointNames[index(j)]; }
/// The joint of a name ("RHipYawPitch" is LHipYawPitch's other name).
std::optional<Joint> joint_from_name(std::string_view name);

struct JointRange {
  double min = 0;
  double max = 0;
  constexpr double clamp(double v) const { return v < min ? min : (v > max ? max : v); }
  constexpr bool contains(double v) const { return v >= min && v <= max; }
};

/// NAO v6 joint limits (rad; the hands open 0..1).
inline constexpr std::array<JointRange, kJointCount> kNaoV6Limits = {{
    {-2.0857, 2.0857},    // HeadYaw
    {-0.6720, 0.5149},    // HeadPitch
    {-2.0857, 2.0857},    // LShoulderPitch
    {-0.3142, 1.3265},    // LShoulderRoll
    {-2.0857, 2.0857},    // LElbowYaw
    {-1.5446, -0.0349},   // LElbowRoll
    {-1.8238, 1.8238},    // LWristYaw
    {-1.145303, 0.740810},   // LHipYawPitch
    {-0.379472, 0.790477},   // LHipRoll
    {-1.535889, 0.484090},   // LHipPitch
    {-0.092346, 2.112528},   // LKneePitch
    {-1.189516, 0.922747},   // LAnklePitch
    {-0.397880, 0.769001},   // LAnkleRoll
    {-0.790477, 0.379472},   // RHipRoll
    {-1.535889, 0.484090},   // RHipPitch
    {-0.103083, 2.120198},   // RKneePitch
    {-1.186300, 0.932056},   // RAnklePitch
    {-0.768992, 0.397935},   // RAnkleRoll
    {-2.0857, 2.0857},    // RShoulderPitch
    {-1.3265, 0.3142},    // RShoulderRoll
    {-2.0857, 2.0857},    // RElbowYaw
    {0.0349, 1.5446},     // RElbowRoll
    {-1.8238, 1.8238},    // RWristYaw
    {0.0, 1.0},           // LHand
    {0.0, 1.0},           // RHand
}};

/// Every joint within its limit.
JointArray clamp_to_limits(const JointArray& joints);
bool within_limits(const JointArray& joints);

}  // namespace slat::motion

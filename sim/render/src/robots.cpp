// The NAOs: boxes for feet, legs, arms, torso and head, in white and grey
// with the jersey on the torso.
#include "render_internal.hpp"

namespace slat::sim::render {
namespace detail {

void add_robot(std::vector<Solid>& out, const core::RobotPose& pose, const Yuv& body,
               const Yuv& joints, const Yuv& jersey, std::uint8_t id) {
  const Eigen::Isometry3d base = core::lift(pose).to_isometry();
  for (const double side : {-1.0, 1.0}) {
    const double y = 50.0 * side;
    out.push_back(make_box(placed(base, 20, y, 20), {80, 44, 20}, body, id));        // foot
    out.push_back(make_box(placed(base, 0, y, 125), {40, 38, 85}, body, id));        // shin
    out.push_back(make_box(placed(base, 8, y, 225), {44, 40, 15}, joints, id));      // knee
    out.push_back(make_box(placed(base, 0, y, 290), {42, 42, 50}, body, id));        // thigh
    out.push_back(make_box(placed(base, 0, 113 * side, 450), {36, 30, 28}, body, id));  // shoulder
    out.push_back(make_box(placed(base, 0, 115 * side, 385), {30, 28, 45}, body, id));  // upper arm
    out.push_back(make_box(placed(base, 14, 115 * side, 290), {32, 26, 50}, joints, id));  // forearm
  }
  out.push_back(make_box(placed(base, 0, 0, 350), {45, 78, 22}, joints, id));   // pelvis
  out.push_back(make_box(placed(base, 0, 0, 420), {58, 85, 58}, jersey, id));   // torso + jersey
  out.push_back(make_box(placed(base, 0, 0, 484), {22, 22, 10}, joints, id));   // neck
  out.push_back(make_box(placed(base, 0, 0, 528), {60, 66, 47}, body, id,
                         Yuv{120, 130, 126}));                                  // head, grey face
}

}  // namespace detail

using namespace detail;

Renderer::Impl::RobotSolids Renderer::Impl::add_robots(const RenderScene& scene) {
  RobotSolids robot_solids(scene.robots.size());
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const auto& rob = scene.robots[i];
    const std::size_t first = dynamic.size();
    if (rob.visible) {
      const int n = static_cast<int>(opt.jerseys.size());
      const int idx = ((rob.team - 1) % n + n) % n;
      add_robot(dynamic, rob.pose, opt.robot_body, opt.robot_joints,
                opt.jerseys[static_cast<std::size_t>(idx)], static_cast<std::uint8_t>(1 + i));
    }
    robot_solids[i] = {first, dynamic.size()};
  }
  return robot_solids;
}

}  // namespace slat::sim::render

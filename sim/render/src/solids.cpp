// Convex solids (boxes and prisms) with their faces lit from above.
#include "render_internal.hpp"

#include "slat/core/angle.hpp"

namespace slat::sim::render::detail {
namespace {

const Vec3 kLight = Vec3(-0.35, 0.25, 1.0).normalized();

Yuv lit(const Yuv& c, const Vec3& n) { return shade(c, 0.74 + 0.3 * std::max(0.0, n.dot(kLight))); }

}  // namespace

Solid make_box(const Eigen::Isometry3d& pose, const Vec3& h, const Yuv& colour, std::uint8_t id,
               std::optional<Yuv> front) {
  Solid s;
  s.id = id;
  for (int i = 0; i < 8; ++i) {
    const Vec3 local((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    s.verts.push_back(pose * local);
  }
  s.centre = pose.translation();
  const Eigen::Matrix3d r = pose.linear();
  // Faces with outward normals; vertex order around each face.
  const std::array<std::pair<std::array<int, 4>, Vec3>, 6> faces = {{
      {{1, 3, 7, 5}, Vec3::UnitX()},
      {{0, 4, 6, 2}, -Vec3::UnitX()},
      {{2, 6, 7, 3}, Vec3::UnitY()},
      {{0, 1, 5, 4}, -Vec3::UnitY()},
      {{4, 5, 7, 6}, Vec3::UnitZ()},
      {{0, 2, 3, 1}, -Vec3::UnitZ()},
  }};
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Vec3 n = r * faces[f].second;
    const Yuv c = (f == 0 && front) ? *front : colour;
    s.faces.push_back({{faces[f].first.begin(), faces[f].first.end()}, n, lit(c, n)});
  }
  return s;
}

Solid make_cylinder(const Eigen::Isometry3d& pose, double radius, double half_length, int sides,
                    const Yuv& colour, std::uint8_t id) {
  Solid s;
  s.id = id;
  s.centre = pose.translation();
  const Eigen::Matrix3d r = pose.linear();
  // Circumscribe so that the prism is never thinner than the cylinder.
  const double rr = radius / std::cos(core::kPi / sides);
  for (int i = 0; i < sides; ++i) {
    const double a = 2.0 * core::kPi * (i + 0.5) / sides;
    s.verts.push_back(pose * Vec3(rr * std::cos(a), rr * std::sin(a), -half_length));
    s.verts.push_back(pose * Vec3(rr * std::cos(a), rr * std::sin(a), half_length));
  }
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    const double a = 2.0 * core::kPi * (i + 1.0) / sides;
    const Vec3 n = r * Vec3(std::cos(a), std::sin(a), 0.0);
    s.faces.push_back({{2 * i, 2 * j, 2 * j + 1, 2 * i + 1}, n, lit(colour, n)});
  }
  Solid::Face top{{}, r * Vec3::UnitZ(), lit(colour, r * Vec3::UnitZ())};
  Solid::Face bottom{{}, -(r * Vec3::UnitZ()), lit(colour, -(r * Vec3::UnitZ()))};
  for (int i = 0; i < sides; ++i) {
    top.idx.push_back(2 * i + 1);
    bottom.idx.push_back(2 * (sides - 1 - i));
  }
  s.faces.push_back(std::move(top));
  s.faces.push_back(std::move(bottom));
  return s;
}

}  // namespace slat::sim::render::detail

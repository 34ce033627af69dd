#pragma once
// Schema descriptions of core's value types, so representations can hold
// frame-typed points and poses directly (core knows nothing of boards).
// The type name carries the frames: "Pose2D<field,robot>" is not
// "Pose2D<robot,robot>" in the schema either.
#include <cstring>
#include <string>

#include "slat/core/pose2d.hpp"
#include "slat/core/pose3d.hpp"
#include "slat/shm/schema.hpp"

namespace slat::shm {

namespace detail {
inline FieldInfo f64_field(const char* name, std::size_t offset, std::size_t count = 1) {
  return FieldInfo{name, "f64", offset, count, sizeof(double), {}, {}};
}
template <class... Frames>
std::string frames_suffix() {
  std::string s = "<";
  ((s += std::string(Frames::name) + ","), ...);
  s.back() = '>';
  return s;
}
}  // namespace detail

template <class F>
struct Describe<core::Point2<F>> {
  static_assert(sizeof(core::Point2<F>) == 2 * sizeof(double));
  static TypeInfo info() {
    return {"Point2" + detail::frames_suffix<F>(), 1, sizeof(core::Point2<F>),
            {detail::f64_field("x", offsetof(core::Point2<F>, x)),
             detail::f64_field("y", offsetof(core::Point2<F>, y))}};
  }
};

template <class F>
struct Describe<core::Point3<F>> {
  static_assert(sizeof(core::Point3<F>) == 3 * sizeof(double));
  static TypeInfo info() {
    return {"Point3" + detail::frames_suffix<F>(), 1, sizeof(core::Point3<F>),
            {detail::f64_field("x", offsetof(core::Point3<F>, x)),
             detail::f64_field("y", offsetof(core::Point3<F>, y)),
             detail::f64_field("z", offsetof(core::Point3<F>, z))}};
  }
};

// Pose2D keeps x, y, theta private, in that order; check it on a real value
// instead of trusting the declaration order silently.
template <class To, class From>
struct Describe<core::Pose2D<To, From>> {
  using P = core::Pose2D<To, From>;
  static_assert(sizeof(P) == 3 * sizeof(double));
  static TypeInfo info() {
    const P probe(1.0, 2.0, 0.5);
    double raw[3];
    std::memcpy(raw, &probe, sizeof raw);
    if (raw[0] != 1.0 || raw[1] != 2.0 || raw[2] != 0.5) {
      throw std::logic_error("Pose2D layout is not x, y, theta");
    }
    return {"Pose2D" + detail::frames_suffix<To, From>(), 1, sizeof(P),
            {detail::f64_field("x", 0), detail::f64_field("y", 8),
             detail::f64_field("theta", 16)}};
  }
};

template <class To, class From>
struct Describe<core::Pose3D<To, From>> {
  using P = core::Pose3D<To, From>;
  static_assert(sizeof(P) == 7 * sizeof(double));
  static TypeInfo info() {
    const P probe(Eigen::Quaterniond(1, 0, 0, 0), Eigen::Vector3d(4, 5, 6));
    double raw[7];
    std::memcpy(raw, &probe, sizeof raw);
    if (raw[0] != 1.0 || raw[4] != 4.0 || raw[6] != 6.0) {
      throw std::logic_error("Pose3D layout is not qw, qx, qy, qz, tx, ty, tz");
    }
    return {"Pose3D" + detail::frames_suffix<To, From>(), 1, sizeof(P),
            {detail::f64_field("qw", 0), detail::f64_field("qx", 8), detail::f64_field("qy", 16),
             detail::f64_field("qz", 24), detail::f64_field("tx", 32), detail::f64_field("ty", 40),
             detail::f64_field("tz", 48)}};
  }
};

}  // namespace slat::shm

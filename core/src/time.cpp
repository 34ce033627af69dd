#include "slat/core/time.hpp"

#include <ctime>

namespace slat::core {

namespace {
Nanoseconds read_clock(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<Nanoseconds>(ts.tv_sec) * kNanosPerSecond + ts.tv_nsec;
}
}  // namespace

Nanoseconds monotonic_ns() noexcept { return read_clock(CLOCK_MONOTONIC); }
Nanoseconds wall_ns() noexcept { return read_clock(CLOCK_REALTIME); }

}  // namespace slat::core

#pragma once
// The board that shm-probe writes and the process tests check.
#include "../shm/test_types.hpp"
#include "slat/runtime/process.hpp"
#include "slat/shm/board.hpp"

namespace slat::test {

using SmallPayload = Checked<1024>;
using ImagePayload = Checked<640 * 480 * 2>;  // a 640x480 YUV422 frame

inline constexpr std::uint32_t kImageSlots = 4;

inline shm::BoardLayout probe_layout() {
  shm::BoardLayout layout("probe");
  layout.latest<SmallPayload>("small").ring<ImagePayload>("image", kImageSlots);
  return runtime::with_runtime_entries(layout);
}

}  // namespace slat::test

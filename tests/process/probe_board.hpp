#pragma once
// The board that shm-probe writes and the process tests check.
#include "../shm/test_types.hpp"
#include "slat/runtime/process.hpp"
#include "slat/runtime/board.hpp"

namespace slat::test {

using SmallPayload = Checked<1024>;
using ImagePayload = Checked<640 * 480 * 2>;  // a 640x480 YUV422 frame

inline constexpr std::uint32_t kImageSlots = 4;

using ProbeBoard = runtime::ProcessBoard<"probe", shm::Latest<"small", SmallPayload>,
                                         shm::Ring<"image", ImagePayload, kImageSlots>>;

inline const shm::BoardLayout& probe_layout() { return ProbeBoard::layout(); }

}  // namespace slat::test

#pragma once
// The renderer's YUYV helpers are core's (slat/core/yuyv.hpp): one
// conversion for the sim, perception's image-file source and the tools.
#include "slat/core/yuyv.hpp"
#include "slat/sim/render/renderer.hpp"

namespace slat::sim::render {

using core::bgr_to_yuyv;
using core::yuyv_at;
using core::yuyv_to_bgr;
using core::yuyv_to_yuv;

}  // namespace slat::sim::render

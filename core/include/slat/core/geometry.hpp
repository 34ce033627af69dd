#pragma once
// Everything geometric in one include: angles, frames, typed points, 2D and 3D
// poses and segments.
#include "slat/core/angle.hpp"
#include "slat/core/frames.hpp"
#include "slat/core/point.hpp"
#include "slat/core/pose2d.hpp"
#include "slat/core/pose3d.hpp"
#include "slat/core/segment.hpp"

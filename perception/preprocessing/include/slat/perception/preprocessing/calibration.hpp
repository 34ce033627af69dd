#pragma once
// Building colour thresholds from pixels: automatically from the field's
// dominant green (a U, V histogram of the pixels below the horizon), and
// from labelled pixels (a label mask or rectangles). Used by slat-colortable.
#include "slat/perception/preprocessing/color_table.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace slat::perception::preprocessing {

struct YuvSample {
  std::uint8_t y, u, v;
};

/// Percentiles of one class's samples, for reports.
struct ChannelStats {
  std::size_t count = 0;
  std::array<int, 3> p01{}, p50{}, p99{};  // Y, U, V at 1%, 50%, 99%
};
ChannelStats channel_stats(const std::vector<YuvSample>& samples);

struct AutoCalibration {
  ColorThresholds thresholds;
  int peak_u = 0, peak_v = 0;     // the dominant green
  std::size_t field_samples = 0;  // samples inside the grown peak region
  std::size_t samples = 0;
};

/// Finds the dominant (U, V) peak among the samples (which should be the
/// ground below the horizon), grows its histogram region down to 2% of the
/// peak's count and sets the field box to that region's 0.5..99.5
/// percentiles; white and black keep the given defaults except that white's
/// Y limit is raised above the brightest (99.5%) field-coloured carpet.
AutoCalibration calibrate_auto(const std::vector<YuvSample>& samples,
                               const ColorThresholds& defaults = {});

/// Thresholds from labelled samples (index = ColorClass); classes without
/// samples keep the defaults.
ColorThresholds calibrate_labelled(const std::array<std::vector<YuvSample>, 4>& labelled,
                                   const ColorThresholds& defaults = {});

}  // namespace slat::perception::preprocessing

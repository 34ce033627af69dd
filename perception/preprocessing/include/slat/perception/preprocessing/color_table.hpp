#pragma once
// The colour table: YUV (full-range, as the NAO's YUYV delivers it) to the
// four colour classes. It is stored in config as a few thresholds (a box in
// U, V and Y for the field green, near-neutral chroma with a Y limit for white
// and black), which a reviewer can read, and expanded on load into a lookup
// on YUV >> 2 (64 x 64 x 64 bytes) so that classifying a pixel is one load.
#include "slat/core/config.hpp"
#include "slat/perception/representations.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace slat::perception::preprocessing {

/// How far (U, V) lies from grey: max(|U - 128|, |V - 128|).
inline int chroma(int u, int v) { return std::max(std::abs(u - 128), std::abs(v - 128)); }

/// An inclusive range of 8-bit values.
struct ByteRange {
  int lo = 0;
  int hi = 255;
  bool contains(int x) const { return x >= lo && x <= hi; }
};

/// What config/color_table.yaml holds.
struct ColorThresholds {
  // Field green: a box in (U, V) with a brightness range.
  ByteRange field_u{84, 118};
  ByteRange field_v{96, 127};
  ByteRange field_y{25, 235};
  // ... and at least this chroma (max(|U-128|, |V-128|)): the carpet keeps
  // its tint in shadow and sunlight, a dark curtain or a grey floor beyond
  // it whose (U, V) falls into the box's neutral corner does not.
  int field_chroma_min = 0;
  // White: bright and nearly without colour; chroma = max(|U-128|, |V-128|)
  // may grow linearly from white_chroma_at_y_min at white_y_min to
  // white_chroma_at_255, because sunlit carpet is bright but keeps a tint
  // while a dim line (far, or in shadow) is near-neutral.
  int white_y_min = 160;
  int white_chroma_at_y_min = 5;
  int white_chroma_at_255 = 20;
  // Black: dark and nearly without colour.
  int black_y_max = 55;
  int black_chroma_max = 20;

  /// The class of one YUV value (white wins over field, field over black).
  ColorClass classify(int y, int u, int v) const;
};

class ColorTable {
 public:
  static constexpr int kBits = 6;  // per channel
  static constexpr std::size_t kSize = std::size_t{1} << (3 * kBits);

  ColorTable() : ColorTable(ColorThresholds{}) {}
  explicit ColorTable(const ColorThresholds& thresholds);

  /// Reads the thresholds from a config node laid out as color_table.yaml;
  /// errors are ConfigError naming file:line: key (unknown keys included).
  static ColorTable from_config(const core::ConfigNode& root);
  /// config_dir/color_table.yaml.
  static ColorTable load(const std::filesystem::path& config_dir);

  const ColorThresholds& thresholds() const { return thresholds_; }

  ColorClass classify(std::uint8_t y, std::uint8_t u, std::uint8_t v) const {
    return static_cast<ColorClass>(table_[index(y, u, v)]);
  }
  static std::size_t index(std::uint8_t y, std::uint8_t u, std::uint8_t v) {
    constexpr int shift = 8 - kBits;
    return (std::size_t{y} >> shift) << (2 * kBits) | (std::size_t{u} >> shift) << kBits |
           (std::size_t{v} >> shift);
  }

 private:
  ColorThresholds thresholds_;
  std::vector<std::uint8_t> table_;
};

/// The thresholds as color_table.yaml text (with comments), e.g. for the
/// calibration tool to write.
std::string to_yaml(const ColorThresholds& thresholds);

std::string_view to_string(ColorClass c);

}  // namespace slat::perception::preprocessing

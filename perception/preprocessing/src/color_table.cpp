#include "slat/perception/preprocessing/color_table.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace slat::perception::preprocessing {

namespace {

ByteRange read_range(const core::ConfigNode& node, std::string_view key, ByteRange fallback) {
  const auto values =
      node.get<std::vector<int>>(key, {fallback.lo, fallback.hi},
                                 core::satisfies<std::vector<int>>(
                                     [](const std::vector<int>& r) {
                                       return r.size() == 2 && r[0] >= 0 && r[1] <= 255 &&
                                              r[0] <= r[1];
                                     },
                                     "[lo, hi] with 0 <= lo <= hi <= 255"));
  return {values[0], values[1]};
}

}  // namespace

ColorClass ColorThresholds::classify(int y, int u, int v) const {
  const int c = chroma(u, v);
  if (y >= white_y_min) {
    const int span = std::max(1, 255 - white_y_min);
    const int allowed = white_chroma_at_y_min +
                        (white_chroma_at_255 - white_chroma_at_y_min) * (y - white_y_min) / span;
    if (c <= allowed) return ColorClass::white;
  }
  if (field_u.contains(u) && field_v.contains(v) && field_y.contains(y) && c >= field_chroma_min) {
    return ColorClass::field;
  }
  if (y <= black_y_max && c <= black_chroma_max) return ColorClass::black;
  return ColorClass::other;
}

ColorTable::ColorTable(const ColorThresholds& thresholds)
    : thresholds_(thresholds), table_(kSize) {
  // Each cell stands for the centre of its 4 x 4 x 4 block of YUV values.
  constexpr int step = 1 << (8 - kBits);
  constexpr int half = step / 2;
  for (int y = 0; y < 256; y += step) {
    for (int u = 0; u < 256; u += step) {
      for (int v = 0; v < 256; v += step) {
        table_[index(static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(u),
                     static_cast<std::uint8_t>(v))] =
            static_cast<std::uint8_t>(thresholds.classify(y + half, u + half, v + half));
      }
    }
  }
}

ColorTable ColorTable::from_config(const core::ConfigNode& root) {
  const auto byte = core::in_closed(0, 255);
  ColorThresholds t;
  const core::ConfigNode field = root.child("field");
  t.field_u = read_range(field, "u", t.field_u);
  t.field_v = read_range(field, "v", t.field_v);
  t.field_y = read_range(field, "y", t.field_y);
  t.field_chroma_min = field.get<int>("chroma_min", t.field_chroma_min, core::in_closed(0, 128));
  const core::ConfigNode white = root.child("white");
  t.white_y_min = white.get<int>("y_min", t.white_y_min, byte);
  t.white_chroma_at_y_min =
      white.get<int>("chroma_at_y_min", t.white_chroma_at_y_min, core::in_closed(0, 128));
  t.white_chroma_at_255 =
      white.get<int>("chroma_at_255", t.white_chroma_at_255, core::in_closed(0, 128));
  const core::ConfigNode black = root.child("black");
  t.black_y_max = black.get<int>("y_max", t.black_y_max, byte);
  t.black_chroma_max = black.get<int>("chroma_max", t.black_chroma_max, core::in_closed(0, 128));
  if (t.black_y_max >= t.white_y_min) {
    black.fail("y_max", "must be below white.y_min (" + std::to_string(t.white_y_min) + ")");
  }
  root.check_no_unknown_keys();
  return ColorTable(t);
}

ColorTable ColorTable::load(const std::filesystem::path& config_dir) {
  return from_config(core::load_config(config_dir, "color_table.yaml"));
}

std::string to_yaml(const ColorThresholds& t) {
  std::ostringstream out;
  out << "# Colour table (slat::perception::preprocessing::ColorTable): full-range YUV,\n"
         "# as the NAO's YUYV (a JPEG's YCbCr). Expanded on load into a 64^3 lookup.\n"
         "# Order: white, then field, then black; everything else is 'other'.\n"
      << "field:                 # carpet green: a box in U and V, with a brightness range\n"
      << "  u: [" << t.field_u.lo << ", " << t.field_u.hi << "]\n"
      << "  v: [" << t.field_v.lo << ", " << t.field_v.hi << "]\n"
      << "  y: [" << t.field_y.lo << ", " << t.field_y.hi << "]\n"
      << "  chroma_min: " << t.field_chroma_min << "\n"
      << "white:                 # chroma = max(|U-128|, |V-128|), allowed chroma linear in Y\n"
      << "  y_min: " << t.white_y_min << "\n"
      << "  chroma_at_y_min: " << t.white_chroma_at_y_min << "\n"
      << "  chroma_at_255: " << t.white_chroma_at_255 << "\n"
      << "black:\n"
      << "  y_max: " << t.black_y_max << "\n"
      << "  chroma_max: " << t.black_chroma_max << "\n";
  return out.str();
}

std::string_view to_string(ColorClass c) {
  switch (c) {
    case ColorClass::field: return "field";
    case ColorClass::white: return "white";
    case ColorClass::black: return "black";
    case ColorClass::other: return "other";
  }
  return "other";
}

}  // namespace slat::perception::preprocessing

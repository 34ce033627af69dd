#include "slat/perception/preprocessing/calibration.hpp"

#include <algorithm>
#include <cmath>

namespace slat::perception::preprocessing {

namespace {

int percentile(std::vector<int> values, double q) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

std::vector<int> channel(const std::vector<YuvSample>& s, int which) {
  std::vector<int> out;
  out.reserve(s.size());
  for (const YuvSample& x : s) out.push_back(which == 0 ? x.y : which == 1 ? x.u : x.v);
  return out;
}

/// max(|U-128|, |V-128|) of each sample, as ColorThresholds measures chroma.
std::vector<int> chroma_of(const std::vector<YuvSample>& s) {
  std::vector<int> out;
  out.reserve(s.size());
  for (const YuvSample& x : s) out.push_back(chroma(x.u, x.v));
  return out;
}

constexpr int kBin = 2;  // histogram bin width in U and V
constexpr int kBins = 256 / kBin;

}  // namespace

ChannelStats channel_stats(const std::vector<YuvSample>& samples) {
  ChannelStats st;
  st.count = samples.size();
  for (int c = 0; c < 3; ++c) {
    const auto values = channel(samples, c);
    const auto i = static_cast<std::size_t>(c);
    st.p01[i] = percentile(values, 0.01);
    st.p50[i] = percentile(values, 0.5);
    st.p99[i] = percentile(values, 0.99);
  }
  return st;
}

AutoCalibration calibrate_auto(const std::vector<YuvSample>& samples, const ColorThresholds& defaults) {
  AutoCalibration out;
  out.thresholds = defaults;
  out.samples = samples.size();
  // Coloured pixels only: neutral ones (lines, walls, robots) never make the peak.
  std::vector<int> hist(kBins * kBins, 0);
  const auto bin = [](int u, int v) { return (u / kBin) * kBins + v / kBin; };
  for (const YuvSample& s : samples) {
    if (chroma(s.u, s.v) > 6 && s.y > 20) ++hist[static_cast<std::size_t>(bin(s.u, s.v))];
  }
  const auto peak = std::max_element(hist.begin(), hist.end());
  if (*peak == 0) return out;
  const int peak_index = static_cast<int>(peak - hist.begin());
  out.peak_u = (peak_index / kBins) * kBin + kBin / 2;
  out.peak_v = (peak_index % kBins) * kBin + kBin / 2;
  // Grow the peak's region over bins holding at least 2% of its count.
  const int floor_count = std::max(1, *peak / 50);
  std::vector<std::uint8_t> in_region(hist.size(), 0);
  std::vector<int> stack{peak_index};
  in_region[static_cast<std::size_t>(peak_index)] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int bu = i / kBins;
    const int bv = i % kBins;
    for (int du = -1; du <= 1; ++du) {
      for (int dv = -1; dv <= 1; ++dv) {
        const int nu = bu + du;
        const int nv = bv + dv;
        if (nu < 0 || nv < 0 || nu >= kBins || nv >= kBins) continue;
        const auto j = static_cast<std::size_t>(nu * kBins + nv);
        if (in_region[j] == 0 && hist[j] >= floor_count) {
          in_region[j] = 1;
          stack.push_back(static_cast<int>(j));
        }
      }
    }
  }
  std::vector<YuvSample> field;
  for (const YuvSample& s : samples) {
    if (in_region[static_cast<std::size_t>(bin(s.u, s.v))] != 0 && s.y > 20) field.push_back(s);
  }
  out.field_samples = field.size();
  if (field.size() < 100) return out;
  ColorThresholds& t = out.thresholds;
  const auto u = channel(field, 1);
  const auto v = channel(field, 2);
  const auto y = channel(field, 0);
  // Never let the box reach neutral grey (floor, robots' joints, shadows on white).
  t.field_u = {std::max(0, percentile(u, 0.005) - 2), std::min(122, percentile(u, 0.995) + 2)};
  t.field_v = {std::max(0, percentile(v, 0.005) - 2), std::min(127, percentile(v, 0.995) + 2)};
  t.field_y = {std::max(10, percentile(y, 0.001) - 5), 250};
  t.field_chroma_min = std::max(0, percentile(chroma_of(field), 0.005) - 3);
  return out;
}

ColorThresholds calibrate_labelled(const std::array<std::vector<YuvSample>, 4>& labelled,
                                   const ColorThresholds& defaults) {
  ColorThresholds t = defaults;
  const auto& field = labelled[static_cast<std::size_t>(ColorClass::field)];
  if (field.size() >= 20) {
    t.field_u = {percentile(channel(field, 1), 0.005), percentile(channel(field, 1), 0.995)};
    t.field_v = {percentile(channel(field, 2), 0.005), percentile(channel(field, 2), 0.995)};
    t.field_y = {percentile(channel(field, 0), 0.002), 255};
    t.field_chroma_min = percentile(chroma_of(field), 0.005);
  }
  const auto chroma_p = [](const std::vector<YuvSample>& s, double q) { return percentile(chroma_of(s), q); };
  const auto& white = labelled[static_cast<std::size_t>(ColorClass::white)];
  if (white.size() >= 20) {
    t.white_y_min = percentile(channel(white, 0), 0.02);
    t.white_chroma_at_255 = chroma_p(white, 0.98);
    t.white_chroma_at_y_min = std::min(t.white_chroma_at_255, chroma_p(white, 0.5));
  }
  const auto& black = labelled[static_cast<std::size_t>(ColorClass::black)];
  if (black.size() >= 20) {
    t.black_y_max = std::min(t.white_y_min - 1, percentile(channel(black, 0), 0.98));
    t.black_chroma_max = chroma_p(black, 0.98);
  }
  return t;
}

}  // namespace slat::perception::preprocessing

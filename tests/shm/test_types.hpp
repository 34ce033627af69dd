#pragma once
// Representations used by the blackboard tests.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/schema.hpp"

namespace slat::test {

struct Point {
  float x{};
  float y{};
  SLAT_REPRESENTATION(Point, 1, x, y)
};

struct Sample {
  std::int64_t stamp{};
  double value{};
  std::array<double, 3> xyz{};
  shm::Text<8> label;
  std::uint8_t flag{};
  std::array<Point, 2> points{};
  bool ok{};
  SLAT_REPRESENTATION(Sample, 2, stamp, value, xyz, label, flag, points, ok)
};

enum class Mode : std::uint8_t { stand, walk };
constexpr std::array<std::string_view, 2> enum_names(Mode) { return {"stand", "walk"}; }

struct WithMode {
  Mode mode = Mode::stand;
  Mode unnamed = Mode::stand;
  SLAT_REPRESENTATION(WithMode, 1, mode, unnamed)
};

/// A payload whose words all derive from its first: a torn read shows.
template <std::size_t Bytes>
struct Checked {
  static constexpr std::size_t kWords = Bytes / 8 - 2;
  std::uint64_t sequence{};
  std::array<std::uint64_t, kWords> words{};
  std::uint64_t checksum{};
  SLAT_REPRESENTATION(Checked, 1, sequence, words, checksum)
  void fill(std::uint64_t seq) {
    sequence = seq;
    std::uint64_t sum = seq;
    for (std::size_t i = 0; i < kWords; ++i) {
      words[i] = seq * 2654435761u + i;
      sum ^= words[i] + (sum << 6) + (sum >> 2);
    }
    checksum = sum;
  }
  bool consistent() const {
    std::uint64_t sum = sequence;
    for (std::size_t i = 0; i < kWords; ++i) {
      if (words[i] != sequence * 2654435761u + i) return false;
      sum ^= words[i] + (sum << 6) + (sum >> 2);
    }
    return sum == checksum;
  }
};

}  // namespace slat::test

#pragma once
// Representations used by the blackboard tests.
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "slat/shm/schema.hpp"

namespace slat::test {

struct Point {
  static constexpr std::string_view kTypeName = "Point";
  static constexpr std::uint32_t kSchemaVersion = 1;
  float x{};
  float y{};
  static constexpr auto fields() {
    return std::tuple{shm::field("x", &Point::x), shm::field("y", &Point::y)};
  }
};

struct Sample {
  static constexpr std::string_view kTypeName = "Sample";
  static constexpr std::uint32_t kSchemaVersion = 2;
  std::int64_t stamp{};
  double value{};
  std::array<double, 3> xyz{};
  char label[8]{};
  std::uint8_t flag{};
  std::array<Point, 2> points{};
  bool ok{};
  static constexpr auto fields() {
    using S = Sample;
    return std::tuple{shm::field("stamp", &S::stamp), shm::field("value", &S::value),
                      shm::field("xyz", &S::xyz),     shm::field("label", &S::label),
                      shm::field("flag", &S::flag),   shm::field("points", &S::points),
                      shm::field("ok", &S::ok)};
  }
};

/// A payload whose words all derive from its first: a torn read shows.
template <std::size_t Bytes>
struct Checked {
  static constexpr std::string_view kTypeName = "Checked";
  static constexpr std::uint32_t kSchemaVersion = 1;
  static constexpr std::size_t kWords = Bytes / 8 - 2;
  std::uint64_t sequence{};
  std::array<std::uint64_t, kWords> words{};
  std::uint64_t checksum{};
  static constexpr auto fields() {
    return std::tuple{shm::field("sequence", &Checked::sequence),
                      shm::field("words", &Checked::words),
                      shm::field("checksum", &Checked::checksum)};
  }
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

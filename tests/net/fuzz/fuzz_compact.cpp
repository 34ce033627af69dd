// libFuzzer: the SPL compact decoder. What it decodes passes through
// validation without trouble, and when the values are in range its encoding
// is a fixed point: decoding and encoding it again gives the same bytes (a
// packet itself may differ from it only where it is not canonical, e.g. a
// correlation next to a zero sigma).
#include <cstring>

#include "fuzz_common.hpp"
#include "slat/net/compact.hpp"

using namespace slat::net;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> packet(reinterpret_cast<const std::byte*>(data), size);
  TeamMeasurement m;
  if (decode_compact(packet, fuzz::kNow, m) != CompactDecode::ok) return 0;
  fuzz::require(size <= kCompactMaxBytes);
  fuzz::check_accepted(m);
  const auto again = encode_compact(m);
  if (!again) return 0;  // a value validation refuses (a range beyond 15 m, a kind beyond 11, ...)
  fuzz::require(again->size == size && again->dropped() == 0);
  TeamMeasurement back;
  fuzz::require(decode_compact(again->data(), fuzz::kNow, back) == CompactDecode::ok);
  const auto twice = encode_compact(back);
  fuzz::require(twice && twice->size == again->size);
  fuzz::require(std::memcmp(twice->bytes.data(), again->bytes.data(), again->size) == 0);
  return 0;
}

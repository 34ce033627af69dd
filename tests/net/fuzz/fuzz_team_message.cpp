// libFuzzer: a DDS team message as slat-net's reader gets it: the CDR
// payload Fast DDS deserializes (the generated TeamMessagePubSubType), then
// from_idl and the checks before the team board.
#include <cstring>

#include <fastcdr/exceptions/Exception.h>

#include "TeamMessagePubSubTypes.h"
#include "fuzz_common.hpp"
#include "slat/net/asan_options.hpp"
#include "slat/net/convert.hpp"

using namespace slat::net;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static idl::TeamMessagePubSubType type;
  if (size == 0) return 0;  // Fast DDS never hands over an empty payload
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  idl::TeamMessage msg;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &msg);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;  // Fast DDS drops a sample whose deserialization throws
  }
  if (!ok) return 0;
  TeamMeasurement m;
  if (!from_idl(msg, m)) return 0;
  fuzz::check_accepted(m);
  return 0;
}

// libFuzzer: the GameController packet parser (RoboCupGameControlData v18)
// and the return packet decoder. The first byte picks our team number.
#include "fuzz_common.hpp"
#include "slat/net/gamecontroller.hpp"

using namespace slat::net;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int team = data[0];
  const std::span<const std::byte> packet(reinterpret_cast<const std::byte*>(data + 1), size - 1);
  GameControllerState state;
  const auto result = parse_game_control(packet, team, state);
  count_parse(result, state);
  if (result == GcParse::ok) {
    fuzz::require(packet.size() == kGcDataSize && state.valid == 1);
    fuzz::require(state.own_team().team_number == team && state.own_team_index <= 1);
  } else {
    fuzz::require(state.valid == 0);
  }
  fuzz::require(state.packets + state.rejected_header + state.rejected_version + state.rejected_size +
                    state.rejected_team ==
                1);
  GcReturn r;
  if (decode_return(packet, r)) {
    const auto back = encode_return(r);
    fuzz::require(std::equal(back.begin(), back.end(), packet.begin()));
  }
  return 0;
}

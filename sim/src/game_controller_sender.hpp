#pragma once
// The sim's referee on the wire: the scenario's game (game_controller.hpp)
// as the packets a real GameController broadcasts, twice a second of sim
// time and at once when the state changes.
#include <memory>
#include <optional>
#include <string>

#include "slat/net/game_state.hpp"
#include "slat/net/udp.hpp"
#include "slat/sim/game_controller.hpp"

namespace slat::sim {

class GameControllerSender {
 public:
  GameControllerSender(const GameScript& script, std::string address, int port);
  void tick(double t_s);

 private:
  const GameScript& script_;
  std::string address_;
  int port_;
  std::unique_ptr<net::UdpSocket> socket_;
  std::uint8_t packet_number_ = 0;
  std::optional<net::GameState> last_state_;
  double next_send_s_ = 0;
};

}  // namespace slat::sim

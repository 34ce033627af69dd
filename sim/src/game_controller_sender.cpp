#include "game_controller_sender.hpp"

#include <spdlog/spdlog.h>

#include "slat/net/gamecontroller.hpp"

namespace slat::sim {

GameControllerSender::GameControllerSender(const GameScript& script, std::string address, int port)
    : script_(script), address_(std::move(address)), port_(port) {
  if (script_.enabled()) socket_ = std::make_unique<net::UdpSocket>("0.0.0.0", 0);
}

void GameControllerSender::tick(double t_s) {
  if (!socket_) return;
  const auto game = game_at(script_, t_s, packet_number_);
  if (game.state == last_state_ && t_s < next_send_s_) return;
  if (!socket_->send_to(net::encode_game_control(game), address_, port_)) {
    spdlog::warn("GameController packet to {}:{} not sent", address_, port_);
  }
  ++packet_number_;
  last_state_ = game.state;
  next_send_s_ = t_s + 0.5;
}

}  // namespace slat::sim

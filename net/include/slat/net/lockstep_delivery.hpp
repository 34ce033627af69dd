#pragma once
// Lockstep only: what a robot hears must not depend on how fast DDS is.
// In the tick's net phase every slat-net sends (once the transport reaches
// every teammate that is up, so that no first message goes to a reader DDS
// has not matched yet); in the team_delivery phase after it, each reads on
// its teammates' team boards which message they sent in this tick, waits
// until those arrived (a timeout takes one that did not for lost), and hands
// over what came in a fixed order. So every run of a seed hears the same
// messages at the same ticks.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "slat/net/transport.hpp"
#include "slat/shm/board.hpp"

namespace slat::net {

struct TeammateBoard {
  std::int32_t player = 0;
  shm::BoardName board;  // the teammate's team board
};

class LockstepDelivery {
 public:
  /// Called while waiting (beat the heartbeat); false: stop waiting (the process stops).
  using KeepWaiting = std::function<bool()>;

  LockstepDelivery(std::int32_t team, std::vector<TeammateBoard> teammates, std::int64_t timeout_ns,
                   KeepWaiting keep_waiting);
  ~LockstepDelivery();
  LockstepDelivery(const LockstepDelivery&) = delete;
  LockstepDelivery& operator=(const LockstepDelivery&) = delete;

  /// Net phase, before sending: waits until `transport` reaches this robot's
  /// own reader and each teammate's whose team board exists.
  void wait_until_heard(const TeamTransport& transport);
  /// Team-delivery phase: appends to `out` what `transport` received, once
  /// the message each teammate sent in the tick at now_ns is among it,
  /// sorted by player and sequence (undecodable ones last).
  void collect(TeamTransport& transport, std::int64_t now_ns, std::vector<Incoming>& out);
  /// Teammates' messages given up for lost after the timeout.
  std::uint64_t timeouts() const { return timeouts_; }

 private:
  struct Mate;
  /// The teammates whose message of this tick has not arrived yet.
  std::vector<std::int32_t> missing(std::int64_t now_ns);
  void note_arrivals(const std::vector<Incoming>& items, std::size_t from);
  int teammates_up();

  std::int32_t team_;
  std::vector<std::unique_ptr<Mate>> mates_;
  std::int64_t timeout_ns_;
  KeepWaiting keep_waiting_;
  std::uint64_t timeouts_ = 0;
  int readers_given_up_ = -1;  // the reader count waited for in vain (not waited for again)
};

}  // namespace slat::net

#pragma once
// Lockstep only: what a robot hears must not depend on how fast DDS is.
// In the tick's net phase every slat-net sends; in the team_delivery phase
// after it, each reads on its teammates' team boards the sequence number they
// sent last, waits until those messages arrived (a timeout takes one that did
// not for lost), and hands over what came in a fixed order. So every run of a
// seed hears the same messages at the same ticks.
#include <cstdint>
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
  LockstepDelivery(std::int32_t team, std::vector<TeammateBoard> teammates, std::int64_t timeout_ns);
  ~LockstepDelivery();
  LockstepDelivery(const LockstepDelivery&) = delete;
  LockstepDelivery& operator=(const LockstepDelivery&) = delete;

  /// Appends to `out` what `transport` received, once every teammate's
  /// message of the tick at now_ns (its board stamped now_ns) is among it,
  /// sorted by player and sequence (undecodable ones last).
  void collect(TeamTransport& transport, std::int64_t now_ns, std::vector<Incoming>& out);
  /// Messages given up for lost after the timeout.
  std::uint64_t timeouts() const { return timeouts_; }

 private:
  struct Mate;
  /// The teammates whose message of this tick has not arrived yet.
  std::vector<std::int32_t> missing(std::int64_t now_ns);
  void note_arrivals(const std::vector<Incoming>& items, std::size_t from);

  std::int32_t team_;
  std::vector<std::unique_ptr<Mate>> mates_;
  std::int64_t timeout_ns_;
  std::uint64_t timeouts_ = 0;
};

}  // namespace slat::net

#pragma once
// The team board's bookkeeping: accepts or rejects each incoming message and
// keeps the latest per teammate with its counts.
#include <cstdint>
#include <optional>

#include "slat/net/board.hpp"
#include "slat/net/validate.hpp"

namespace slat::net {

class TeamTracker {
 public:
  TeamTracker(Identity self, StampLimits limits, std::int64_t deadline_ns)
      : self_(self), limits_(limits), deadline_ns_(deadline_ns) {}

  /// Checks `m` (received at now_ns) and, if it passes, stores it; returns
  /// the reason when it was rejected. Either way the counts change.
  std::optional<RejectReason> accept(const TeamMeasurement& m, std::int64_t now_ns);
  void reject(RejectReason reason) { ++status_.rejected[reason]; }
  /// Counts teammates that fell silent for longer than the deadline; true if any did now.
  bool check_silence(std::int64_t now_ns);
  void count_published(std::uint32_t sequence, std::int64_t now_ns) {
    ++status_.published;
    status_.last_published_sequence = sequence;
    status_.last_published_ns = now_ns;
  }
  void count_delivery_timeouts(std::uint64_t total) { status_.delivery_timeouts = total; }
  void count_not_sent() { ++status_.not_sent; }
  void count_withheld() {
    ++status_.not_sent;
    ++status_.withheld;
  }
  /// The wire payload of the message just published.
  void count_wire(std::size_t bytes, std::uint32_t measurements_dropped) {
    status_.last_message_bytes = static_cast<std::uint32_t>(bytes);
    status_.published_bytes += bytes;
    status_.measurements_dropped += measurements_dropped;
  }

  const TeamStatus& status() const { return status_; }

 private:
  /// Restarts are told from duplicates by how far back the number jumps.
  static constexpr std::uint32_t kRestartJump = 64;
  std::optional<RejectReason> check_sequence(Teammate& mate, std::uint32_t sequence) const;
  void store(Teammate& mate, const TeamMeasurement& m, std::int64_t now_ns);

  Identity self_;
  StampLimits limits_;
  std::int64_t deadline_ns_;
  TeamStatus status_;
  std::array<bool, kMaxPlayers> silent_{};
  double latency_sum_ms_ = 0;
};

}  // namespace slat::net

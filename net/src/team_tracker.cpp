#include "slat/net/team_tracker.hpp"

#include <algorithm>

#include "slat/core/time.hpp"

namespace slat::net {

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::foreign_team: return "foreign_team";
    case RejectReason::own_echo: return "own_echo";
    case RejectReason::unknown_player: return "unknown_player";
    case RejectReason::invalid_value: return "invalid_value";
    case RejectReason::from_future: return "from_future";
    case RejectReason::too_old: return "too_old";
    case RejectReason::duplicate: return "duplicate";
    case RejectReason::malformed: return "malformed";
  }
  return "unknown";
}

std::uint64_t& RejectCounts::operator[](RejectReason reason) {
  switch (reason) {
    case RejectReason::foreign_team: return foreign_team;
    case RejectReason::own_echo: return own_echo;
    case RejectReason::unknown_player: return unknown_player;
    case RejectReason::invalid_value: return invalid_value;
    case RejectReason::from_future: return from_future;
    case RejectReason::too_old: return too_old;
    case RejectReason::duplicate: return duplicate;
    case RejectReason::malformed: break;
  }
  return malformed;
}

std::optional<RejectReason> TeamTracker::accept(const TeamMeasurement& m, std::int64_t now_ns) {
  auto reason = check_message(m, self_, limits_, now_ns);
  if (!reason) reason = check_sequence(status_.of(m.player), m.sequence);
  if (reason) {
    reject(*reason);
    return reason;
  }
  store(status_.of(m.player), m, now_ns);
  return std::nullopt;
}

std::optional<RejectReason> TeamTracker::check_sequence(Teammate& mate, std::uint32_t sequence) const {
  if (!mate.active) return std::nullopt;
  const std::uint32_t last = mate.message.sequence;
  const bool at_or_behind = sequence <= last;
  if (at_or_behind && last - sequence < kRestartJump) return RejectReason::duplicate;
  return std::nullopt;
}

void TeamTracker::store(Teammate& mate, const TeamMeasurement& m, std::int64_t now_ns) {
  const bool continues = mate.active && m.sequence > mate.message.sequence;
  if (continues) mate.lost += m.sequence - mate.message.sequence - 1;
  mate.active = 1;
  mate.receive_ns = now_ns;
  mate.latency_ns = now_ns - m.stamp_ns;
  ++mate.received;
  mate.message = m;
  silent_[static_cast<std::size_t>(m.player - 1)] = false;

  ++status_.received;
  const double latency_ms = static_cast<double>(mate.latency_ns) / static_cast<double>(core::kNanosPerMilli);
  latency_sum_ms_ += latency_ms;
  status_.latency_mean_ms = latency_sum_ms_ / static_cast<double>(status_.received);
  status_.latency_max_ms = std::max(status_.latency_max_ms, latency_ms);
}

bool TeamTracker::check_silence(std::int64_t now_ns) {
  bool changed = false;
  for (std::size_t i = 0; i < status_.teammates.size(); ++i) {
    auto& mate = status_.teammates[i];
    if (!mate.active || silent_[i] || now_ns - mate.receive_ns <= deadline_ns_) continue;
    silent_[i] = true;
    ++mate.deadline_missed;
    changed = true;
  }
  return changed;
}

}  // namespace slat::net

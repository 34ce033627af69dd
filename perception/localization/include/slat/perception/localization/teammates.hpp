#pragma once
// The teammates in the state: which of their messages are new (sequence
// numbers, a sender's restart, messages lost between), and each
// hypothesis's estimate of the sender: anchored by its first confident
// message, then predicted by the odometry each message brings and
// re-anchored where its own pose no longer agrees; dropped when a referee
// carries it off.
#include "slat/core/time.hpp"
#include "slat/net/team_measurement.hpp"
#include "slat/perception/localization/hypotheses.hpp"
#include "slat/perception/localization/params.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace slat::perception::localization {

/// What the localizer knows of one teammate's messages.
class TeammateBook {
 public:
  struct News {
    std::uint32_t lost;       // messages lost before this one (those too old to apply included)
    double since_previous_s;  // since its previous message (0: the first)
  };
  /// What message m tells that is new; nullopt: a duplicate or out of order.
  std::optional<News> news(const net::TeamMeasurement& m) const;
  /// m is the latest message; `pending_lost` are lost to the filter before
  /// the next one (m itself, when it came too late to apply).
  void record(const net::TeamMeasurement& m, std::uint32_t pending_lost);
  /// The latest message's stamp (0: none yet).
  core::Nanoseconds stamp() const { return stamp_; }

 private:
  bool seen_ = false;
  std::uint32_t sequence_ = 0;
  core::Nanoseconds stamp_ = 0;
  std::uint32_t pending_lost_ = 0;
};

/// Each hypothesis's estimate of the sender of m (since_previous_s and lost:
/// as TeammateBook::News), before its measurements are applied. Returns its
/// slot in the last hypothesis (-1: none holds it: its first message was not
/// confident).
int follow_teammate(std::vector<Hypothesis>& hypotheses, const net::TeamMeasurement& m, double since_previous_s,
                    std::uint32_t lost, const OdometryNoise& odometry, const TeammateParams& params);

/// The teammate leaves every hypothesis's state.
void forget_teammate(std::vector<Hypothesis>& hypotheses, int player);

}  // namespace slat::perception::localization

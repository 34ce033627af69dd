#pragma once
// The SPL message budget: a team may send a limited number of messages per
// game (1,200 in the 2024+ rules; the GameController counts them and says
// how many are left). The governor decides for each keyframe whether to
// send it, so that
//   - a robot never sends more than its share of what the GameController
//     last said is left (less a reserve for messages in flight), and
//   - what is left is spread over the rest of the game and spent on the
//     keyframes with the highest utility e_t: a keyframe goes when its e_t is
//     at least the quantile of the recent keyframes' e_t that lets through
//     as many as the allowed rate, and a token bucket at that rate has a token.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string_view>

namespace slat::net {

struct BudgetParams {
  int players = 5;             // the team's robots share the budget equally
  int reserve = 10;            // messages kept back from the GameController's count
  double half_duration_s = 600;  // the second half still to come while in the first
  std::size_t window = 32;     // recent keyframes the e_t threshold is taken from
  double burst = 3;            // messages that may go at once after a quiet spell
  /// Without a GameController there is no budget to keep: send everything
  /// (simulation), or nothing (a competition robot must not send blind).
  bool require_gamecontroller = false;
};

/// What the governor needs from the GameController's latest packet.
struct GameBudget {
  bool known = false;             // a packet for our team arrived
  int remaining = 0;              // the team's messages left (messageBudget)
  double secs_remaining = 0;      // of the current half
  bool first_half = true;
  std::uint64_t packet_count = 0; // changes with every new packet
};

enum class BudgetDecision { send, below_threshold, rate, exhausted, no_gamecontroller };
std::string_view to_string(BudgetDecision d);

class BudgetGovernor {
 public:
  explicit BudgetGovernor(BudgetParams params) : params_(params), tokens_(params.burst) {}

  /// Decides for one keyframe of utility `utility` at now_ns; a `send`
  /// counts as spent.
  BudgetDecision offer(std::int64_t now_ns, double utility, const GameBudget& budget);

  /// Own messages the governor still allows until the next GameController packet.
  int allowance(const GameBudget& budget) const;
  /// The messages per second this robot may send now (0 without a budget).
  double allowed_rate(const GameBudget& budget) const;
  /// The e_t a keyframe needs now (-1 when every keyframe may go).
  double threshold(double allowed_rate) const;

 private:
  struct Offer {
    std::int64_t stamp_ns;
    double utility;
  };
  double offered_rate() const;
  void refill(std::int64_t now_ns, double rate);

  BudgetParams params_;
  std::deque<Offer> recent_;
  double tokens_;
  std::int64_t last_refill_ns_ = 0;
  bool refilled_ = false;
  std::uint64_t packet_count_ = 0;
  int sent_since_packet_ = 0;
};

}  // namespace slat::net

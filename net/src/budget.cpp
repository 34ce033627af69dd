#include "slat/net/budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace slat::net {

std::string_view to_string(BudgetDecision d) {
  switch (d) {
    case BudgetDecision::send: return "send";
    case BudgetDecision::below_threshold: return "below_threshold";
    case BudgetDecision::rate: return "rate";
    case BudgetDecision::exhausted: return "exhausted";
    case BudgetDecision::no_gamecontroller: return "no_gamecontroller";
  }
  return "unknown";
}

int BudgetGovernor::allowance(const GameBudget& budget) const {
  const int share = std::max(0, budget.remaining - params_.reserve) / std::max(1, params_.players);
  const int spent = budget.packet_count == packet_count_ ? sent_since_packet_ : 0;
  return share - spent;
}

double BudgetGovernor::allowed_rate(const GameBudget& budget) const {
  if (!budget.known) return 0;
  const double left_s =
      std::max(1.0, std::max(0.0, budget.secs_remaining) + (budget.first_half ? params_.half_duration_s : 0.0));
  const double share = std::max(0, budget.remaining - params_.reserve) / static_cast<double>(std::max(1, params_.players));
  return share / left_s;
}

double BudgetGovernor::offered_rate() const {
  if (recent_.size() < 2) return 0;
  const double span_s = static_cast<double>(recent_.back().stamp_ns - recent_.front().stamp_ns) * 1e-9;
  if (span_s <= 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(recent_.size() - 1) / span_s;
}

double BudgetGovernor::threshold(double rate) const {
  const double offered = offered_rate();
  if (recent_.size() < 2 || offered <= rate) return -1;
  std::vector<double> utilities;
  utilities.reserve(recent_.size());
  for (const auto& o : recent_) utilities.push_back(o.utility);
  std::sort(utilities.begin(), utilities.end());
  // The best ceil(f n) of the recent keyframes pass, f = the share that may go.
  const double n = static_cast<double>(utilities.size());
  const auto passing = static_cast<std::size_t>(std::max(1.0, std::ceil(rate / offered * n)));
  return utilities[utilities.size() - std::min(passing, utilities.size())];
}

void BudgetGovernor::refill(std::int64_t now_ns, double rate) {
  if (refilled_) {
    const double dt_s = static_cast<double>(std::max<std::int64_t>(0, now_ns - last_refill_ns_)) * 1e-9;
    tokens_ = std::min(params_.burst, tokens_ + rate * dt_s);
  }
  refilled_ = true;
  last_refill_ns_ = now_ns;
}

BudgetDecision BudgetGovernor::offer(std::int64_t now_ns, double utility, const GameBudget& budget) {
  recent_.push_back({now_ns, utility});
  while (recent_.size() > std::max<std::size_t>(2, params_.window)) recent_.pop_front();
  if (!budget.known) {
    return params_.require_gamecontroller ? BudgetDecision::no_gamecontroller : BudgetDecision::send;
  }
  if (budget.packet_count != packet_count_) {
    packet_count_ = budget.packet_count;
    sent_since_packet_ = 0;  // the new count includes what was sent before it
  }
  const double rate = allowed_rate(budget);
  refill(now_ns, rate);
  if (allowance(budget) <= 0) return BudgetDecision::exhausted;
  if (utility < threshold(rate)) return BudgetDecision::below_threshold;
  if (tokens_ < 1) return BudgetDecision::rate;
  tokens_ -= 1;
  ++sent_since_packet_;
  return BudgetDecision::send;
}

}  // namespace slat::net

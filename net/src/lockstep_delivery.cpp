#include "slat/net/lockstep_delivery.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <tuple>

#include <spdlog/spdlog.h>

#include "slat/core/time.hpp"
#include "slat/net/board.hpp"

namespace slat::net {

namespace {
/// SPL messages carry 16 bits of the sequence (compact.hpp): compare those.
bool same_sequence(std::uint32_t a, std::uint32_t b) { return (a & 0xffffu) == (b & 0xffffu); }
}  // namespace

struct LockstepDelivery::Mate {
  TeammateBoard where;
  std::unique_ptr<shm::Reader<TeamBoard>> board;  // of where.board
  std::optional<std::uint32_t> last_arrived;  // sequence of the latest message that came in
  bool warned = false;

  /// The sequence of the message this teammate sent in the tick at now_ns;
  /// none if it sent none then. (It also writes its board in the delivery
  /// phase, but these two fields change only when it sends.)
  std::optional<std::uint32_t> sent_at(std::int64_t now_ns) {
    if (!open()) return std::nullopt;
    const auto sample = board->read<"teammates">();
    if (!sample || sample->value.published == 0 || sample->value.last_published_ns != now_ns) return std::nullopt;
    return sample->value.last_published_sequence;
  }

  bool open() {
    if (warned) return false;  // a board of another layout stays one
    try {
      return board->open();
    } catch (const shm::BoardError& e) {
      spdlog::warn("lockstep delivery: team board of player {}: {} (not waited for)", where.player, e.what());
      warned = true;
      return false;
    }
  }
};

LockstepDelivery::LockstepDelivery(std::int32_t team, std::vector<TeammateBoard> teammates, std::int64_t timeout_ns,
                                   KeepWaiting keep_waiting)
    : team_(team), timeout_ns_(timeout_ns), keep_waiting_(std::move(keep_waiting)) {
  for (auto& t : teammates) {
    auto mate = std::make_unique<Mate>();
    mate->board = std::make_unique<shm::Reader<TeamBoard>>(t.board);
    mate->where = std::move(t);
    mates_.push_back(std::move(mate));
  }
}

LockstepDelivery::~LockstepDelivery() = default;

int LockstepDelivery::teammates_up() {
  return static_cast<int>(std::count_if(mates_.begin(), mates_.end(), [](auto& m) { return m->open(); }));
}

void LockstepDelivery::wait_until_heard(const TeamTransport& transport) {
  if (!transport.matched_readers()) return;  // the transport cannot tell
  const int wanted = 1 + teammates_up();     // the own reader matches too
  if (wanted <= readers_given_up_) return;
  const auto deadline = core::monotonic_ns() + timeout_ns_;
  while (transport.matched_readers().value_or(wanted) < wanted) {
    if (core::monotonic_ns() > deadline || !keep_waiting_()) {
      spdlog::warn("lockstep delivery: {} of {} readers matched after {:.1f} s; sending anyway",
                   transport.matched_readers().value_or(0), wanted, core::to_seconds(timeout_ns_));
      readers_given_up_ = wanted;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void LockstepDelivery::note_arrivals(const std::vector<Incoming>& items, std::size_t from) {
  for (std::size_t i = from; i < items.size(); ++i) {
    const auto& m = items[i].received.message;
    if (items[i].malformed || m.team != team_) continue;
    for (auto& mate : mates_) {
      if (mate->where.player == m.player) mate->last_arrived = m.sequence;
    }
  }
}

std::vector<std::int32_t> LockstepDelivery::missing(std::int64_t now_ns) {
  std::vector<std::int32_t> players;
  for (auto& mate : mates_) {
    const auto sent = mate->sent_at(now_ns);
    if (sent && !(mate->last_arrived && same_sequence(*mate->last_arrived, *sent))) {
      players.push_back(mate->where.player);
    }
  }
  return players;
}

void LockstepDelivery::collect(TeamTransport& transport, std::int64_t now_ns, std::vector<Incoming>& out) {
  const std::size_t first = out.size();
  const auto deadline = core::monotonic_ns() + timeout_ns_;
  for (;;) {
    const std::size_t before = out.size();
    transport.receive(out);
    note_arrivals(out, before);
    const auto waiting_for = missing(now_ns);
    if (waiting_for.empty()) break;
    const auto left = deadline - core::monotonic_ns();
    if (left <= 0 || !keep_waiting_()) {
      timeouts_ += waiting_for.size();
      spdlog::warn("lockstep delivery: {} teammate message(s) of t {:.2f} s did not arrive within {:.1f} s "
                   "(first: player {})",
                   waiting_for.size(), core::to_seconds(now_ns), core::to_seconds(timeout_ns_), waiting_for.front());
      break;
    }
    transport.wait(std::min<std::int64_t>(left, 10 * core::kNanosPerMilli));
  }
  const auto key = [](const Incoming& i) {
    return std::tuple{i.malformed, i.received.message.team, i.received.message.player, i.received.message.sequence};
  };
  std::stable_sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                   [&](const Incoming& a, const Incoming& b) { return key(a) < key(b); });
}

}  // namespace slat::net

// slat-net: team communication of one robot. Publishes the outgoing team
// measurement of this robot's perception board whenever perception writes a
// new one (keyframes), writes what teammates send to the team board after
// checking it, and keeps the GameController's state there too (answering
// with the return packet about once a second).
#include <arpa/inet.h>

#include <cmath>
#include <optional>

#include <spdlog/spdlog.h>

#include "slat/net/asan_options.hpp"
#include "slat/net/board.hpp"
#include "slat/net/budget.hpp"
#include "slat/net/config.hpp"
#include "slat/net/dds_transport.hpp"
#include "slat/net/gamecontroller.hpp"
#include "slat/net/lockstep_delivery.hpp"
#include "slat/net/spl_transport.hpp"
#include "slat/net/team_tracker.hpp"
#include "slat/net/udp.hpp"
#include "slat/runtime/process.hpp"

using namespace slat;

namespace {

constexpr core::Nanoseconds kPollTimeout = 2 * core::kNanosPerMilli;
/// Lockstep: how long to wait for a teammate's message before taking it for lost.
constexpr core::Nanoseconds kDeliveryTimeout = 2 * core::kNanosPerSecond;

/// The "outgoing" entry of this robot's perception board: each new version once.
class OutgoingSource {
 public:
  explicit OutgoingSource(shm::BoardName name) : perception_(std::move(name)) {}

  std::optional<net::TeamMeasurement> next() {
    if (perception_.board() && perception_.board()->replaced()) {
      perception_.close();
      seen_ = 0;
    }
    try {
      if (!perception_.open()) return std::nullopt;  // perception has not started yet
    } catch (const shm::BoardError& e) {
      spdlog::warn("perception board {}: {}", perception_.name().segment(), e.what());
      return std::nullopt;
    }
    if (perception_.entry<"outgoing">().version() <= seen_) return std::nullopt;
    auto sample = perception_.read<"outgoing">();
    if (!sample) return std::nullopt;
    seen_ = sample->info.version;
    return sample->value;
  }

 private:
  shm::Reader<net::PerceptionOutgoing> perception_;
  std::uint64_t seen_ = 0;
};

/// Receives the GameController's packets and answers with return packets.
class GameControllerLink {
 public:
  GameControllerLink(const std::string& address, int port, int return_port, core::Nanoseconds return_period)
      : socket_(address, port), return_port_(return_port), return_period_(return_period) {}

  /// Reads every waiting packet into `state`; true if anything changed.
  bool poll(int team, core::Nanoseconds now, net::GameControllerState& state) {
    bool changed = false;
    // One byte more than a packet of version 18: a longer datagram reads as too long.
    std::array<std::byte, net::kGcDataSize + 1> buffer{};
    sockaddr_in from{};
    while (const auto n = socket_.receive(buffer, &from)) {
      const std::size_t size = std::min(*n, buffer.size());
      const auto result = net::parse_game_control(std::span(buffer.data(), size), team, state);
      net::count_parse(result, state);
      if (result == net::GcParse::ok) {
        state.receive_ns = now;
        gc_address_ = from;
      }
      changed = true;
    }
    return changed;
  }

  /// Sends the return packet when one is due and a GameController is known.
  bool maybe_send_return(core::Nanoseconds now, const net::GcReturn& info) {
    if (!gc_address_ || now - last_return_ < return_period_) return false;
    last_return_ = now;
    auto to = *gc_address_;
    to.sin_port = htons(static_cast<std::uint16_t>(return_port_));
    const auto packet = net::encode_return(info);
    return socket_.send_to(packet, to);
  }

 private:
  net::UdpSocket socket_;
  int return_port_;
  core::Nanoseconds return_period_;
  std::optional<sockaddr_in> gc_address_;
  core::Nanoseconds last_return_ = 0;
};

net::GcReturn return_info(const runtime::CommonOptions& o, const std::optional<net::TeamMeasurement>& last) {
  net::GcReturn r;
  r.player = static_cast<std::uint8_t>(o.player);
  r.team = static_cast<std::uint8_t>(o.team);
  if (!last) return r;
  r.pose = {static_cast<float>(last->pose_x_mm), static_cast<float>(last->pose_y_mm),
            static_cast<float>(last->pose_theta_rad)};
  if (last->ball_count > 0) {
    const auto& b = last->ball[0];
    r.ball_age_s = 0.f;
    r.ball = {static_cast<float>(b.range_mm * std::cos(b.bearing_rad)),
              static_cast<float>(b.range_mm * std::sin(b.bearing_rad))};
  }
  return r;
}

net::GameBudget game_budget(const net::GameControllerState& game) {
  net::GameBudget b;
  b.known = game.valid != 0;
  b.remaining = game.own_team().message_budget;
  b.secs_remaining = game.secs_remaining;
  b.first_half = game.first_half != 0;
  b.packet_count = game.packets;
  return b;
}

struct Overrides {
  int domain_id = -1;
  int gc_port = -1;
  int gc_return_port = -1;
  std::string gc_address = "0.0.0.0";
  std::string transport;  // empty: team.yaml's
  std::string dds_profile;
  std::string dds_security;
  std::string spl_address;
  int spl_port_base = -1;
};

net::NetConfig load_config(const runtime::Context& ctx, const Overrides& o) {
  auto config = net::load_net_config(ctx.config_dir());
  if (o.domain_id >= 0) config.domain_id = o.domain_id;
  if (o.gc_port >= 0) config.gc_port = o.gc_port;
  if (o.gc_return_port >= 0) config.gc_return_port = o.gc_return_port;
  if (!o.transport.empty()) config.transport = o.transport == "spl" ? net::TransportKind::spl : net::TransportKind::dds;
  if (!o.spl_address.empty()) config.spl_address = o.spl_address;
  if (!o.dds_profile.empty()) config.participant_profile = o.dds_profile;
  if (!o.dds_security.empty()) config.dds_security_dir = o.dds_security;
  if (o.spl_port_base >= 0) config.spl_port_base = o.spl_port_base;
  return config;
}

std::unique_ptr<net::TeamTransport> make_transport(const runtime::Context& ctx, const net::NetConfig& config) {
  if (config.transport == net::TransportKind::spl) {
    net::SplSettings s;
    s.team = ctx.options().team;
    s.port_base = config.spl_port_base;
    s.address = config.spl_address;
    s.clock = [&ctx] { return ctx.now(); };
    return std::make_unique<net::SplTransport>(s);
  }
  net::DdsSettings s;
  s.profiles_file = core::config_path(ctx.config_dir(), config.dds_profiles);
  s.participant_profile = config.participant_profile;
  s.writer_profile = config.writer_profile;
  s.reader_profile = config.reader_profile;
  s.domain_id = config.domain_id;
  s.team = ctx.options().team;
  s.ns = ctx.options().ns;
  s.player = ctx.options().player;
  if (!config.dds_security_dir.empty()) s.security_dir = core::config_path(ctx.config_dir(), config.dds_security_dir);
  return std::make_unique<net::DdsTransport>(s);
}

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("slat-net", "Team communication: Fast DDS team messages and the GameController");
  Overrides overrides;
  double lockstep_rate_hz = 100;
  auto& cli = process.cli();
  cli.add_option("--domain-id", overrides.domain_id, "DDS domain id (overrides team.yaml)")
      ->check(CLI::Range(0, 232));
  cli.add_option("--gc-port", overrides.gc_port, "GameController data port (overrides team.yaml)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--gc-return-port", overrides.gc_return_port, "GameController return port")
      ->check(CLI::Range(1, 65535));
  cli.add_option("--gc-address", overrides.gc_address, "address to receive GameController packets on");
  cli.add_option("--transport", overrides.transport, "dds or spl (overrides team.yaml)")
      ->check(CLI::IsMember({"dds", "spl"}));
  cli.add_option("--dds-profile", overrides.dds_profile, "DDS participant profile (overrides team.yaml)");
  cli.add_option("--dds-security", overrides.dds_security,
                 "folder of the team's DDS-Security files (scripts/make-team-certs; overrides team.yaml)");
  cli.add_option("--spl-address", overrides.spl_address, "where compact messages go (overrides team.yaml)");
  cli.add_option("--spl-port-base", overrides.spl_port_base, "compact messages on this port + team")
      ->check(CLI::Range(1024, 65000));
  cli.add_option("--lockstep-rate", lockstep_rate_hz, "cycle rate in lockstep (Hz)")->check(CLI::Range(1.0, 1000.0));

  return process.run(argc, argv, [&](runtime::Context& ctx) {
    const auto config = load_config(ctx, overrides);
    const auto& opts = ctx.options();
    // Sockets and DDS first: once the board exists, readers may rely on them.
    auto transport = make_transport(ctx, config);
    GameControllerLink gc(overrides.gc_address, config.gc_port, config.gc_return_port,
                          static_cast<core::Nanoseconds>(config.gc_return_period_s * 1e9));
    shm::Writer<net::TeamBoard> board(ctx.board<net::TeamBoard>());
    ctx.attach(board);

    const net::Identity self{opts.team, opts.player, config.players};
    const net::StampLimits limits{static_cast<std::int64_t>(config.max_age_s * 1e9),
                                  static_cast<std::int64_t>(config.max_future_s * 1e9)};
    net::TeamTracker tracker(self, limits, static_cast<std::int64_t>(2.5 * config.send_period_s * 1e9));
    OutgoingSource outgoing(ctx.board<net::PerceptionOutgoing>());
    net::GameControllerState game;
    std::optional<net::TeamMeasurement> last_own;
    std::uint32_t sequence = 0;
    std::vector<net::Incoming> incoming;
    // The SPL budget applies to compact messages only (DDS is not SPL-legal anyway).
    std::optional<net::BudgetGovernor> governor;
    if (config.transport == net::TransportKind::spl) {
      governor.emplace(net::BudgetParams{config.players, config.spl_budget_reserve, config.spl_half_duration_s, 32,
                                         config.spl_burst, config.spl_require_gamecontroller});
    }
    board.write<"teammates">(tracker.status(), ctx.now());
    board.write<"game">(game, ctx.now());
    spdlog::info("team {} player {}: domain {}, partition {}, GameController port {}", opts.team, opts.player,
                 config.domain_id, net::team_partition(opts.ns, opts.team), config.gc_port);

    // Each part returns whether the team board changed. before_sending runs
    // only when there is a message to send (lockstep waits there for the
    // teammates' readers, so that the first messages are not lost).
    const auto send_own = [&](core::Nanoseconds now, auto&& before_sending) {
      auto m = outgoing.next();
      if (!m) return false;
      before_sending();
      m->team = opts.team;
      m->player = opts.player;
      if (governor && governor->offer(now, m->entropy, game_budget(game)) != net::BudgetDecision::send) {
        tracker.count_withheld();
      } else {
        m->sequence = ++sequence;  // numbers of messages sent: gaps are losses
        if (transport->send(*m)) {
          tracker.count_published(m->sequence, now);
          tracker.count_wire(transport->last_message_bytes(), transport->last_measurements_dropped());
        } else {
          tracker.count_not_sent();
        }
      }
      last_own = *m;
      return true;
    };
    const auto take_incoming = [&](core::Nanoseconds now) {
      for (const auto& item : incoming) {
        if (item.malformed) {
          tracker.reject(net::RejectReason::malformed);
        } else {
          tracker.accept(item.received.message, ctx.lockstep() ? now : item.received.receive_ns);
        }
      }
      return !incoming.empty();
    };
    const auto keep_game = [&](core::Nanoseconds now) {
      if (gc.poll(opts.team, now, game)) board.write<"game">(game, now);
      if (gc.maybe_send_return(now, return_info(opts, last_own))) {
        ++game.returns_sent;
        board.write<"game">(game, now);
      }
    };

    if (ctx.lockstep()) {
      std::vector<net::TeammateBoard> mates;
      for (int p = 1; p <= config.players; ++p) {
        if (p != opts.player) mates.push_back({p, ctx.board<net::TeamBoard>(opts.team, p)});
      }
      net::LockstepDelivery delivery(opts.team, std::move(mates), kDeliveryTimeout, [&] {
        ctx.publish_if_due();  // the heartbeat goes on while it waits
        return !ctx.stop_requested();
      });
      const auto send_step = [&] {
        const core::Nanoseconds now = ctx.now();
        bool team_changed = send_own(now, [&] { delivery.wait_until_heard(*transport); });
        team_changed = tracker.check_silence(now) || team_changed;
        if (team_changed) board.write<"teammates">(tracker.status(), now);
        keep_game(now);
      };
      const auto delivery_step = [&] {
        const core::Nanoseconds now = ctx.now();
        incoming.clear();
        delivery.collect(*transport, now, incoming);
        const auto timeouts_before = tracker.status().delivery_timeouts;
        tracker.count_delivery_timeouts(delivery.timeouts());
        const bool timed_out = tracker.status().delivery_timeouts != timeouts_before;
        if (take_incoming(now) || timed_out) board.write<"teammates">(tracker.status(), now);
      };
      ctx.run_lockstep_steps(lockstep_rate_hz, {{runtime::Phase::net, send_step},
                                                {runtime::Phase::team_delivery, delivery_step}});
    } else {
      const auto cycle = [&] {
        const core::Nanoseconds now = ctx.now();
        bool team_changed = send_own(now, [] {});
        incoming.clear();
        transport->receive(incoming);
        team_changed = take_incoming(now) || team_changed;
        team_changed = tracker.check_silence(now) || team_changed;
        if (team_changed) board.write<"teammates">(tracker.status(), now);
        keep_game(now);
      };
      // Wakes at once for teammates' messages, and polls the perception
      // board (a version counter) at least every kPollTimeout.
      ctx.run_on_input(
          [&](core::Nanoseconds timeout) {
            transport->wait(std::min(timeout, kPollTimeout));
            return true;
          },
          cycle);
    }
  });
}

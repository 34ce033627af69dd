// Team messages: DDS against the SPL compact mode.
//
//   wire/...     bytes of one message on the wire (payload: the CDR sample
//                with its 4-byte encapsulation for DDS, the datagram for
//                compact), as counters, for three messages: the ball only,
//                a typical keyframe (4 landmarks, 2 robots, the ball) and a
//                full one (16 landmarks, 8 robots, 8 moving objects, the
//                ball); the time is one encoding (CDR serialize, the baseline,
//                against the bit packing)
//   e2e/...      end to end on one host: the test writes a message to robot
//                1's perception board, two real slat-net processes carry it,
//                and the time runs until robot 2's team board shows it
//                (spinning on the entry's version); p50_us / p99_us counters,
//                the mean is the manual time
//   e2e_netns/.. the same with each slat-net in a network namespace of its
//                own on a bridge (DDS over UDP only: profile
//                slat_multicast_udp); needs root, skipped otherwise
//
// slat-net is taken from the folder of this program (the same build).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "TeamMessagePubSubTypes.h"
#include "slat/core/time.hpp"
#include "slat/net/asan_options.hpp"
#include "slat/net/board.hpp"
#include "slat/net/compact.hpp"
#include "slat/net/convert.hpp"
#include "slat/shm/naming.hpp"
#include "netns_lab.hpp"

extern char** environ;

using namespace slat;

namespace {

net::RangeBearing rb(net::MeasurementKind kind, double range) {
  return {static_cast<std::uint8_t>(kind), 0, range, 0.3, {900, 1, 0.001}};
}

net::TeamMeasurement message(int landmarks, int robots, int moving) {
  net::TeamMeasurement m;
  m.team = 5;
  m.player = 1;
  m.stamp_ns = core::monotonic_ns();
  m.pose_x_mm = 1200;
  m.pose_covariance = {400, 0, 0, 0, 400, 0, 0, 0, 0.01};
  m.keyframe = 1;
  m.entropy = 0.8;
  m.landmark_count = static_cast<std::uint32_t>(landmarks);
  for (int i = 0; i < landmarks; ++i) m.landmarks[static_cast<std::size_t>(i)] = rb(net::MeasurementKind::corner_l, 2000);
  m.robot_count = static_cast<std::uint32_t>(robots);
  for (int i = 0; i < robots; ++i) m.robots[static_cast<std::size_t>(i)] = rb(net::MeasurementKind::teammate, 2500);
  m.moving_object_count = static_cast<std::uint32_t>(moving);
  for (int i = 0; i < moving; ++i) m.moving_objects[static_cast<std::size_t>(i)] = rb(net::MeasurementKind::robot, 3000);
  m.ball_count = 1;
  m.ball[0] = rb(net::MeasurementKind::ball, 1500);
  return m;
}

net::TeamMeasurement sized(std::int64_t which) {
  if (which == 0) return message(0, 0, 0);
  if (which == 1) return message(4, 2, 0);
  return message(16, 8, 8);
}

void BM_WireDds(benchmark::State& state) {
  const auto m = sized(state.range(0));
  net::idl::TeamMessagePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  for (auto _ : state) {
    auto msg = net::to_idl(m);
    payload.length = 0;
    type.serialize(&msg, &payload);
    benchmark::DoNotOptimize(payload.data);
  }
  state.counters["bytes"] = static_cast<double>(payload.length);
  state.counters["measurements"] = static_cast<double>(m.landmark_count + m.robot_count + m.moving_object_count + m.ball_count);
}

void BM_WireCompact(benchmark::State& state) {
  const auto m = sized(state.range(0));
  std::optional<net::CompactPacket> p;
  for (auto _ : state) {
    p = net::encode_compact(m);
    benchmark::DoNotOptimize(p);
  }
  state.counters["bytes"] = static_cast<double>(p->size);
  state.counters["measurements"] = static_cast<double>(m.landmark_count + m.robot_count + m.moving_object_count + m.ball_count - p->dropped());
  state.counters["dropped"] = static_cast<double>(p->dropped());
}

BENCHMARK(BM_WireDds)->Name("wire/dds")->ArgName("ball_typical_full")->DenseRange(0, 2);
BENCHMARK(BM_WireCompact)->Name("wire/compact")->ArgName("ball_typical_full")->DenseRange(0, 2);

// --- End to end through two slat-net processes. ---

class Spawned {
 public:
  explicit Spawned(std::vector<std::string> argv) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0) pid_ = -1;
  }
  ~Spawned() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  Spawned(const Spawned&) = delete;
  Spawned& operator=(const Spawned&) = delete;
  bool ok() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

std::string program_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path().string(); }

/// The perception board as slat-net reads it: the bench stands in for slat-perception.
using PerceptionStandIn = runtime::ProcessBoard<"perception", net::OutgoingEntry>;

void BM_EndToEnd(benchmark::State& state, bool spl, bool netns) {
  const std::string ns = "bnet" + std::to_string(getpid()) + (spl ? "s" : "d") + (netns ? "n" : "");
  std::unique_ptr<net_test::NetnsLab> lab;
  if (netns) {
    const auto ip = net_test::find_tool("ip");
    const auto nft = net_test::find_tool("nft");
    if (ip.empty() || nft.empty() || ::geteuid() != 0) {
      state.SkipWithError("needs root, ip and nft for network namespaces");
      return;
    }
    lab = std::make_unique<net_test::NetnsLab>(2, ip, nft);
    if (!lab->ok()) {
      state.SkipWithError(lab->error().c_str());
      return;
    }
  }
  constexpr int kTeam = 9;
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  const int domain = 100 + static_cast<int>(getpid() % 100);
  std::vector<std::unique_ptr<shm::Writer<PerceptionStandIn>>> perception;
  std::vector<std::unique_ptr<Spawned>> nets;
  for (int player = 1; player <= 2; ++player) {
    perception.push_back(std::make_unique<shm::Writer<PerceptionStandIn>>(shm::BoardName{ns, kTeam, player, "perception"}));
    std::vector<std::string> argv = lab ? lab->exec_prefix(player) : std::vector<std::string>{};
    const std::vector<std::string> command{program_dir() + "/slat-net", "--ns", ns, "--team", std::to_string(kTeam),
                                  "--player", std::to_string(player), "--config-dir",
                                  std::string(SLAT_BENCH_SOURCE_DIR) + "/config", "--domain-id",
                                  std::to_string(domain), "--gc-port", "0", "--log-level", "warn"};
    argv.insert(argv.end(), command.begin(), command.end());
    if (spl) {
      const std::string address = lab ? net_test::NetnsLab::broadcast() : "127.255.255.255";
      argv.insert(argv.end(), {"--transport", "spl", "--spl-address", address, "--spl-port-base", std::to_string(port)});
    } else if (lab) {
      argv.insert(argv.end(), {"--dds-profile", "slat_multicast_udp"});
    }
    nets.push_back(std::make_unique<Spawned>(argv));
  }
  auto& outgoing = perception[0]->entry<"outgoing">();
  shm::Reader<net::TeamBoard> board(shm::BoardName{ns, kTeam, 2, "team"});
  const bool board_up = board.wait_open(10 * core::kNanosPerSecond);
  auto remove_boards = [&] {
    nets.clear();
    for (const auto& b : shm::list_boards(ns)) shm::remove_board(b);
  };
  if (!board_up || !nets[0]->ok() || !nets[1]->ok()) {
    remove_boards();
    state.SkipWithError("slat-net did not start");
    return;
  }
  const auto& teammates = board.entry<"teammates">();
  net::TeamStatus status;
  auto arrived = [&](double marker) {
    return teammates.read(status) && status.of(1).active && status.of(1).message.pose_x_mm == marker;
  };
  // Discovery: until robot 2 hears robot 1.
  double marker = 1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!arrived(marker) && std::chrono::steady_clock::now() < deadline) {
    auto m = message(4, 2, 0);
    m.pose_x_mm = ++marker;
    outgoing.write(m);
    perception[0]->board().heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!arrived(marker)) {
    remove_boards();
    state.SkipWithError("robot 2 never heard robot 1");
    return;
  }
  std::vector<double> latencies_us;
  for (auto _ : state) {
    auto m = message(4, 2, 0);
    m.pose_x_mm = ++marker;
    const auto start = std::chrono::steady_clock::now();
    m.stamp_ns = core::monotonic_ns();
    outgoing.write(m);
    const auto give_up = start + std::chrono::milliseconds(500);
    while (!arrived(marker) && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    const auto end = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(end - start).count();
    state.SetIterationTime(us * 1e-6);
    if (arrived(marker)) latencies_us.push_back(us);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // keyframes come apart
  }
  remove_boards();
  std::sort(latencies_us.begin(), latencies_us.end());
  auto percentile = [&](double q) {
    if (latencies_us.empty()) return 0.0;
    return latencies_us[static_cast<std::size_t>(q * static_cast<double>(latencies_us.size() - 1))];
  };
  state.counters["p50_us"] = percentile(0.5);
  state.counters["p99_us"] = percentile(0.99);
  state.counters["lost"] = static_cast<double>(state.iterations()) - static_cast<double>(latencies_us.size());
}

BENCHMARK_CAPTURE(BM_EndToEnd, dds, false, false)->Name("e2e/dds")->UseManualTime()->Iterations(400)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EndToEnd, compact, true, false)->Name("e2e/compact")->UseManualTime()->Iterations(400)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EndToEnd, dds, false, true)->Name("e2e_netns/dds")->UseManualTime()->Iterations(400)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_EndToEnd, compact, true, true)->Name("e2e_netns/compact")->UseManualTime()->Iterations(400)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

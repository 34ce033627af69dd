// Several hosts on one machine: each robot's slat-net runs in a network
// namespace of its own, joined by veth pairs to a bridge (in a namespace of
// its own too, so the host's network is untouched), and nftables drops 30 %
// of the team traffic each robot sends, at random (numgen random: this
// kernel has no netem). Messages must flow, the loss counts must match the
// drop rate roughly, and nothing may crash. The test makes and removes its
// namespaces itself and skips where it lacks the rights (not root, no
// ip netns, no nftables).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <thread>

#include "net_test_support.hpp"
#include "netns_lab.hpp"
#include "slat/net/asan_options.hpp"
#include "slat/testing/wait.hpp"

using namespace slat;
using namespace slat::net_test;
using namespace std::chrono_literals;

namespace {

constexpr int kDropPercent = 30;

void lossy_exchange(bool spl) {
  const auto ip = find_tool("ip");
  const auto nft = find_tool("nft");
  if (ip.empty() || nft.empty()) GTEST_SKIP() << "needs ip (iproute2) and nft (nftables)";
  if (::geteuid() != 0) GTEST_SKIP() << "needs root (CAP_NET_ADMIN) for network namespaces";
  constexpr int kRobots = 2;
  NetnsLab lab(kRobots, ip, nft);
  if (!lab.ok()) GTEST_SKIP() << "cannot make network namespaces here: " << lab.error();
  for (int r = 1; r <= kRobots; ++r) {
    if (!lab.drop_outgoing(r, kDropPercent)) GTEST_SKIP() << "nftables numgen is not available here";
  }

  test::ScopedNamespace ns("netns");
  const int team = 7;  // the namespaces are the test's own: no other test hears this team
  // DDS over UDP only: its shared-memory transport would pass by the loss.
  std::vector<std::string> extra{"--dds-profile", "slat_multicast_udp"};
  if (spl) extra = {"--transport", "spl", "--spl-address", NetnsLab::broadcast()};
  std::vector<std::unique_ptr<Robot>> robots;
  for (int r = 1; r <= kRobots; ++r) {
    robots.push_back(std::make_unique<Robot>(ns, team, r, 0, extra, lab.exec_prefix(r)));
  }
  bool all = false;
  for (int i = 0; i < 600 && !all; ++i) {  // discovery, through the loss as well
    for (auto& r : robots) r->send(0);
    std::this_thread::sleep_for(50ms);
    all = true;
    for (auto& r : robots) all = all && sees_all(*r, kRobots);
  }
  ASSERT_TRUE(all) << "the robots did not hear each other within 30 s: " << robots[0]->net_process.err();

  std::vector<net::TeamStatus> before;
  for (auto& r : robots) before.push_back(*r->status());
  constexpr int kMessages = 300;
  for (int i = 1; i <= kMessages; ++i) {
    for (auto& r : robots) r->send(i);
    std::this_thread::sleep_for(5ms);
  }
  // A last message that gets through closes the count of gaps.
  ASSERT_TRUE(test::wait_until(
      [&] {
        for (auto& r : robots) r->send(kMessages + 1);
        for (std::size_t i = 0; i < robots.size(); ++i) {
          const auto s = robots[i]->status();
          if (!s) return false;
          const auto& mate = s->of(static_cast<int>(kRobots - i));
          if (mate.message.pose_x_mm != kMessages + 1) return false;
        }
        return true;
      },
      10.0));
  std::this_thread::sleep_for(100ms);

  for (std::size_t i = 0; i < robots.size(); ++i) {
    auto& r = *robots[i];
    const auto s = *r.status();
    const int other = static_cast<int>(kRobots - i);
    const auto& mate = s.of(other);
    const auto& was = before[i].of(other);
    const auto sender = *robots[static_cast<std::size_t>(other - 1)]->status();
    const auto received = mate.received - was.received;
    const auto lost = mate.lost - was.lost;
    SCOPED_TRACE("robot " + std::to_string(r.player_number));
    EXPECT_TRUE(r.net_process.running());
    EXPECT_EQ(s.rejected.total() - s.rejected.own_echo - s.rejected.duplicate, 0u);
    // Every number the sender used between the two is either received or a gap.
    EXPECT_EQ(received + lost, mate.message.sequence - was.message.sequence);
    // (nftables' drop makes the sender's sendto fail: the compact transport
    // counts those as not sent, Fast DDS does not notice.)
    EXPECT_LE(mate.message.sequence, sender.published + sender.not_sent);
    const double loss = static_cast<double>(lost) / static_cast<double>(received + lost);
    std::cout << "robot " << r.player_number << " heard " << received << ", lost " << lost << " (" << 100 * loss
              << " %) of player " << other << "\n";
    // slat-net sends the latest perception entry per cycle: a few of the
    // test's writes may have been taken together.
    EXPECT_GT(received + lost, static_cast<std::uint64_t>(kMessages * 3 / 4));
    EXPECT_NEAR(loss, kDropPercent / 100.0, 0.12);  // 300 draws: 3 sigma is 8 %
  }
  for (auto& r : robots) {
    r->net_process.kill(SIGTERM);
    EXPECT_EQ(r->net_process.wait(), 0) << r->net_process.err();
  }
}

}  // namespace

TEST(NetNamespaces, CompactMessagesThroughThirtyPercentLoss) { lossy_exchange(true); }

TEST(NetNamespaces, DdsThroughThirtyPercentLoss) { lossy_exchange(false); }

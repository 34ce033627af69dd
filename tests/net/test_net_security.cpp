// DDS-Security: two slat-net robots with the team's certificates
// (scripts/make-team-certs) exchange messages; a participant without a
// certificate, and one with a certificate of another CA, neither receive
// the team's messages nor get theirs onto a team board.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include "net_test_support.hpp"
#include "slat/net/asan_options.hpp"
#include "slat/net/dds_transport.hpp"
#include "slat/testing/wait.hpp"

using namespace slat;
using namespace slat::net_test;
using namespace std::chrono_literals;

namespace {

/// A folder of its own under the temp dir, removed at the end.
class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / test::unique_ns("slat-certs-")) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

void make_certs(const std::filesystem::path& dir, int team) {
  const auto r = test::run_program({std::string(SLAT_SOURCE_DIR) + "/scripts/make-team-certs", "--players", "3",
                                    dir.string(), std::to_string(team)});
  ASSERT_EQ(r.status, 0) << r.err;
}

net::DdsSettings outsider(const test::ScopedNamespace& ns, int team, int domain, const std::filesystem::path& certs) {
  net::DdsSettings s;
  s.profiles_file = std::string(SLAT_SOURCE_DIR) + "/config/dds/profiles.xml";
  s.domain_id = domain;
  s.team = team;
  s.ns = ns.name();
  s.participant_name = "outsider";
  s.security_dir = certs;
  s.player = 3;
  return s;
}

}  // namespace

TEST(NetSecurity, OnlyTheTeamsCertificatesGetIn) {
  TempDir team_certs, rogue_certs;
  const int team = 20 + static_cast<int>(getpid() % 50);
  make_certs(team_certs.path(), team);
  make_certs(rogue_certs.path(), team);  // the same names, another CA
  if (HasFatalFailure()) return;

  test::ScopedNamespace ns("netsec");
  const int domain = unique_domain();
  const std::vector<std::string> secure{"--dds-security", team_certs.path().string()};
  Robot one(ns, team, 1, domain, secure);
  Robot two(ns, team, 2, domain, secure);
  // Without a certificate, and with a certificate of another CA.
  net::DdsTransport plain(outsider(ns, team, domain, {}));
  net::DdsTransport rogue(outsider(ns, team, domain, rogue_certs.path()));

  auto teammate_message = [&](std::uint32_t seq) {
    auto m = measurement(3, 5);
    m.team = team;
    m.player = 3;
    m.sequence = seq;
    return m;
  };
  std::vector<net::Incoming> heard_plain, heard_rogue;
  std::uint32_t seq = 0;
  auto round = [&] {
    one.send(1);
    two.send(2);
    plain.send(teammate_message(++seq));
    rogue.send(teammate_message(++seq));
    std::this_thread::sleep_for(50ms);
    plain.receive(heard_plain);
    rogue.receive(heard_rogue);
  };
  bool both = false;
  for (int i = 0; i < 600 && !both; ++i) {  // the handshakes take a while
    round();
    both = sees_all(one, 2) && sees_all(two, 2);
  }
  ASSERT_TRUE(both) << "the team's robots did not hear each other within 30 s: " << one.net_process.err();
  // The outsiders keep trying for another 2 s after the team is up.
  for (int i = 0; i < 40; ++i) round();

  for (auto* robot : {&one, &two}) {
    const auto s = *robot->status();
    SCOPED_TRACE("robot " + std::to_string(robot->player_number));
    EXPECT_TRUE(robot->net_process.running());
    EXPECT_EQ(s.of(3).active, 0) << "an outsider's message reached the team board";
    EXPECT_EQ(s.rejected.total() - s.rejected.own_echo, 0u);
    EXPECT_GT(s.received, 0u);
  }
  // Each outsider hears its own writer, and nothing of the team.
  auto from_team = [](const std::vector<net::Incoming>& heard) {
    return std::count_if(heard.begin(), heard.end(), [](const net::Incoming& in) {
      return in.received.message.player != 3;
    });
  };
  EXPECT_FALSE(heard_plain.empty());
  EXPECT_EQ(from_team(heard_plain), 0) << "a participant without a certificate received the team's messages";
  EXPECT_EQ(from_team(heard_rogue), 0) << "a participant of another CA received the team's messages";
  EXPECT_EQ(plain.matched_writers(), 1);  // its own writer only
  EXPECT_EQ(rogue.matched_writers(), 1);
  for (auto* robot : {&one, &two}) {
    robot->net_process.kill(SIGTERM);
    EXPECT_EQ(robot->net_process.wait(), 0) << robot->net_process.err();
  }
}

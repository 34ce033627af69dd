// Blackboards between real processes: shm-probe writes and reads the probe
// board; this test starts, kills and restarts them.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "probe_board.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"

using namespace slat;
using test::ChildProcess;
using test::program;

namespace {

std::vector<std::string> probe(std::vector<std::string> args, const std::string& ns) {
  std::vector<std::string> argv{program("shm-probe")};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--ns", ns, "--log-level", "warn"});
  return argv;
}

nlohmann::json last_json_line(const std::string& out) {
  const auto end = out.find_last_not_of('\n');
  const auto start = out.rfind('\n', end);
  return nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1));
}

void expect_clean_report(const nlohmann::json& report) {
  EXPECT_EQ(report["torn"], 0) << report;
  EXPECT_EQ(report["mismatched"], 0) << report;
  EXPECT_EQ(report["regressions"], 0) << report;
}

}  // namespace

TEST(BlackboardProcesses, HundredThousandVersionsArriveUntornAndTheLatestIsSeen) {
  test::ScopedNamespace ns;
  ChildProcess reader(probe({"read", "--entry", "small", "--until", "100000", "--timeout", "240"},
                            ns.name()));
  ChildProcess writer(probe({"write", "--entry", "small", "--count", "100000"}, ns.name()));
  EXPECT_EQ(writer.wait(), 0) << writer.err();
  ASSERT_EQ(reader.wait(), 0) << reader.out() << reader.err();
  const auto report = last_json_line(reader.out());
  expect_clean_report(report);
  EXPECT_EQ(report["last_version"], 100000);
  EXPECT_GT(report["reads"].get<int>(), 0);

  auto board = shm::BoardReader::open(ns.board("probe"), test::probe_layout());
  const auto latest = board.latest<test::SmallPayload>("small").read();
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->info.version, 100000u);
  EXPECT_EQ(latest->value.sequence, 100000u);
}

TEST(BlackboardProcesses, ImageRingFramesArriveUntorn) {
  test::ScopedNamespace ns;
  ChildProcess reader(probe({"read", "--entry", "image", "--until", "2000", "--timeout", "240"},
                            ns.name()));
  ChildProcess writer(probe({"write", "--entry", "both", "--count", "2000"}, ns.name()));
  EXPECT_EQ(writer.wait(), 0) << writer.err();
  ASSERT_EQ(reader.wait(), 0) << reader.out() << reader.err();
  const auto report = last_json_line(reader.out());
  expect_clean_report(report);
  EXPECT_EQ(report["last_version"], 2000);
}

TEST(BlackboardProcesses, WriterKilledAtRandomPointsLeavesTheLastCompleteValue) {
  test::ScopedNamespace ns;
  // Readers run through all the kills and restarts.
  ChildProcess small_reader(
      probe({"read", "--entry", "small", "--until", "1000000000", "--timeout", "600"}, ns.name()));
  ChildProcess image_reader(
      probe({"read", "--entry", "image", "--until", "1000000000", "--timeout", "600"}, ns.name()));
  std::mt19937 rng(20180101);
  std::uniform_int_distribution<int> delay_us(0, 8000);
  std::uint64_t previous_small = 0;
  std::uint64_t previous_image = 0;
  int killed_mid_write = 0;
  for (int kill = 0; kill < 100; ++kill) {
    ChildProcess writer(probe({"write", "--entry", "both"}, ns.name()));
    const auto ready = nlohmann::json::parse(writer.read_out_line(30000));
    ASSERT_EQ(ready["took_over"], kill > 0) << ready;
    // The new writer continues from the value the killed one left.
    EXPECT_EQ(ready["start_version"], previous_small);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    writer.kill(SIGKILL);
    ASSERT_EQ(writer.wait(), 128 + SIGKILL);

    auto board = shm::BoardReader::open(ns.board("probe"), test::probe_layout());
    EXPECT_FALSE(board.writer_status().alive);
    EXPECT_TRUE(board.writer_status().stale);
    EXPECT_EQ(board.writer_status().generation, static_cast<std::uint64_t>(kill + 1));
    if (board.raw_slots("image").write_in_progress() ||
        board.raw_slots("small").write_in_progress()) {
      ++killed_mid_write;
    }
    // Readers never block: these return at once, with a complete value.
    const auto small = board.latest<test::SmallPayload>("small").read();
    if (small) {
      EXPECT_TRUE(small->value.consistent());
      EXPECT_EQ(small->value.sequence, small->info.version);
      EXPECT_GE(small->info.version, previous_small);
      previous_small = small->info.version;
    }
    auto image_ring = board.ring<test::ImagePayload>("image");
    if (auto image = image_ring.latest()) {
      EXPECT_TRUE((*image)->consistent());
      EXPECT_EQ((*image)->sequence, image->info().version);
      EXPECT_TRUE(image->valid());
      EXPECT_GE(image->info().version, previous_image);
      previous_image = image->info().version;
    }
  }
  EXPECT_GT(previous_small, 0u) << "no writer got to write before being killed";
  // The point of the test: some kills must land inside a write.
  EXPECT_GE(killed_mid_write, 10) << "too few kills landed inside a write";
  RecordProperty("killed_mid_write", killed_mid_write);
  small_reader.kill(SIGTERM);
  image_reader.kill(SIGTERM);
  small_reader.wait();
  image_reader.wait();
  expect_clean_report(last_json_line(small_reader.out()));
  expect_clean_report(last_json_line(image_reader.out()));
}

TEST(BlackboardProcesses, ReaderWithoutWriterReturnsAfterItsTimeout) {
  test::ScopedNamespace ns;
  const auto start = std::chrono::steady_clock::now();
  const auto result = test::run_program(probe({"read", "--until", "1", "--timeout", "0.3"}, ns.name()));
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(result.status, 3) << result.err;
  EXPECT_EQ(last_json_line(result.out)["found"], false);
  EXPECT_GE(waited, std::chrono::milliseconds(300));
}

TEST(BlackboardProcesses, WriterOfAnotherLayoutIsRefusedWithBothHashes) {
  test::ScopedNamespace ns;
  shm::BoardLayout other("probe");
  other.latest<test::Point>("small");
  shm::BoardWriter existing(ns.board("probe"), other);
  const auto result = test::run_program(probe({"write", "--count", "1"}, ns.name()));
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("holds schema 0x"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("expects schema 0x"), std::string::npos) << result.err;
  // The existing board is untouched.
  EXPECT_EQ(shm::BoardReader::open(ns.board("probe"), other).writer_status().pid, getpid());
}

TEST(BlackboardProcesses, ProcessStatsArePublishedOnTheOwnBoard) {
  test::ScopedNamespace ns;
  ASSERT_EQ(test::run_program(probe({"write", "--count", "10"}, ns.name())).status, 0);
  auto board = shm::BoardReader::open_any(ns.board("probe"));
  const auto stats = board.read_json("process");
  ASSERT_TRUE(stats);
  EXPECT_EQ(stats->first["process"], "shm-probe");
  EXPECT_GT(stats->first["pid"].get<int>(), 0);
  // It stopped cleanly: no writer now.
  EXPECT_EQ(board.writer_status().pid, 0);
}

TEST(BlackboardProcesses, WrongCommandLineUseExitsWithTwo) {
  test::ScopedNamespace ns;
  EXPECT_EQ(test::run_program({program("shm-probe"), "fly"}).status, 2);
  EXPECT_EQ(test::run_program({program("shm-probe"), "write", "--team", "0"}).status, 2);
  EXPECT_EQ(test::run_program({program("shm-probe"), "write", "--ns", "a.b"}).status, 2);
  EXPECT_EQ(test::run_program({program("shm-probe"), "write", "--log-level", "loud"}).status, 2);
}

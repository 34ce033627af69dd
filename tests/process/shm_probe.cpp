// shm-probe: a writer and a reader of the probe board for the process-level
// blackboard tests. Every payload carries its version and a checksum, so a
// reader can tell a torn value from a complete one.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "probe_board.hpp"

using namespace slat;

namespace {

struct Options {
  std::string mode;
  std::uint64_t count = 0;  // writer: versions to write (0: until stopped)
  std::uint64_t until = 0;  // reader: stop after seeing this version
  double timeout_s = 10;
  std::string entry = "small";
  int pace_us = 0;
};

void write_versions(runtime::Context& ctx, const Options& o) {
  shm::BoardWriter board(ctx.board("probe"), test::probe_layout());
  ctx.attach(board);
  auto small = board.latest<test::SmallPayload>("small");
  auto image = board.ring<test::ImagePayload>("image");
  std::printf("{\"ready\": true, \"took_over\": %s, \"start_version\": %llu}\n",
              board.took_over() ? "true" : "false",
              static_cast<unsigned long long>(small.version()));
  std::fflush(stdout);
  test::SmallPayload value;
  for (std::uint64_t n = 0; (o.count == 0 || n < o.count) && !ctx.stop_requested(); ++n) {
    // Continue the numbering of a writer this one took over from.
    const std::uint64_t v = small.version() + 1;
    value.fill(v);
    small.write(value, static_cast<core::Nanoseconds>(v));
    if (o.entry == "both") {
      image.begin().fill(image.version() + 1);
      image.commit(static_cast<core::Nanoseconds>(v));
    }
    board.heartbeat();
    if (o.pace_us > 0) usleep(static_cast<useconds_t>(o.pace_us));
  }
}

struct ReadReport {
  std::uint64_t reads = 0, torn = 0, mismatched = 0, regressions = 0, overtaken = 0;
  std::uint64_t last_version = 0;
};

// One read of the entry; a torn value is one that passed the slot's check
// but whose checksum fails: that must never happen.
template <class Payload, class Check>
void account(ReadReport& r, const Payload& p, std::uint64_t version, Check&& still_valid) {
  const bool consistent = p.consistent();
  const bool matches = p.sequence == version;
  if (!still_valid()) {
    ++r.overtaken;  // the writer reused the slot while we looked: drop it
    return;
  }
  ++r.reads;
  if (!consistent) ++r.torn;
  if (!matches) ++r.mismatched;
  if (version < r.last_version) ++r.regressions;
  r.last_version = std::max(r.last_version, version);
}

int read_versions(runtime::Context& ctx, const Options& o) {
  const auto deadline = core::monotonic_ns() + core::from_seconds(o.timeout_s);
  auto board = shm::BoardReader::wait_open(ctx.board("probe"), test::probe_layout(),
                                           core::from_seconds(o.timeout_s));
  if (!board) {
    std::printf("{\"found\": false}\n");
    return 3;
  }
  ReadReport r;
  auto small = board->latest<test::SmallPayload>("small");
  auto image = board->ring<test::ImagePayload>("image");
  while (r.last_version < o.until && core::monotonic_ns() < deadline && !ctx.stop_requested()) {
    if (o.entry == "image") {
      image.wait_newer(r.last_version, 100 * core::kNanosPerMilli);
      if (auto view = image.latest()) {
        account(r, **view, view->info().version, [&] { return view->valid(); });
      }
    } else {
      small.wait_newer(r.last_version, 100 * core::kNanosPerMilli);
      if (auto s = small.read()) account(r, s->value, s->info.version, [] { return true; });
    }
  }
  nlohmann::json j{{"found", true},         {"reads", r.reads},
                   {"torn", r.torn},        {"mismatched", r.mismatched},
                   {"regressions", r.regressions}, {"overtaken", r.overtaken},
                   {"last_version", r.last_version}};
  std::printf("%s\n", j.dump().c_str());
  return r.last_version >= o.until ? 0 : 4;
}

}  // namespace

int main(int argc, char** argv) {
  runtime::Process process("shm-probe", "Writes or reads the probe board (blackboard tests)");
  Options o;
  auto& cli = process.cli();
  cli.add_option("mode", o.mode, "write or read")->required()->check(CLI::IsMember({"write", "read"}));
  cli.add_option("--count", o.count, "writer: versions to write, 0 until stopped");
  cli.add_option("--until", o.until, "reader: stop after this version");
  cli.add_option("--timeout", o.timeout_s, "reader: give up after this many seconds");
  cli.add_option("--entry", o.entry, "small, image, or both (writer)")
      ->check(CLI::IsMember({"small", "image", "both"}));
  cli.add_option("--pace-us", o.pace_us, "writer: pause between versions");
  int status = 0;
  const int run = process.run(argc, argv, [&](runtime::Context& ctx) {
    if (o.mode == "write") {
      write_versions(ctx, o);
    } else {
      status = read_versions(ctx, o);
    }
  });
  return run != 0 ? run : status;
}

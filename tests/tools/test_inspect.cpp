// slat-inspect as a user runs it: the real binary against real boards that
// this test process writes (or that a forked child wrote and left behind).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "slat/shm/board.hpp"
#include "slat/testing/unique_ns.hpp"

using namespace slat;
using nlohmann::json;

namespace {

// ------------------------------------------------------ representations ---

struct Vec2 {
  float x{};
  float y{};
  SLAT_REPRESENTATION(Vec2, 1, x, y)
};

struct Status {
  std::int32_t mode{};
  double speed{};
  Vec2 target{};
  std::array<Vec2, 2> path{};
  std::array<std::int16_t, 3> counts{};
  shm::Text<8> label;
  bool ok{};
  SLAT_REPRESENTATION(Status, 3, mode, speed, target, path, counts, label, ok)
};

struct Tick {
  std::uint64_t count{};
  SLAT_REPRESENTATION(Tick, 1, count)
};

shm::BoardLayout probe_layout() {
  shm::BoardLayout layout("probe");
  layout.latest<Status>("status").latest<Tick>("tick").latest<Tick>("idle");
  return layout;
}

Status sample_status() {
  Status s;
  s.mode = 7;
  s.speed = 1.5;
  s.target = {1.5f, -2.25f};
  s.path = {Vec2{0.5f, 1.0f}, Vec2{3.0f, 4.5f}};
  s.counts = {10, 20, 30};
  s.label.assign("kick");
  s.ok = true;
  return s;
}

/// A board "1.1.probe" with status written twice and tick once; idle never.
struct ProbeBoard {
  explicit ProbeBoard(const test::ScopedNamespace& ns, int player = 1)
      : writer(ns.board("probe", 1, player), probe_layout()) {
    auto status = writer.latest<Status>("status");
    status.write(Status{}, 100);
    status.write(sample_status(), 200);
    writer.latest<Tick>("tick").write(Tick{42}, 300);
    writer.heartbeat();
  }
  shm::BoardWriter writer;
};

// ------------------------------------------------------- running the tool ---

struct Run {
  int code = -1;
  std::string out;
  std::string err;
};

void drain(int fd, std::string& into, bool& open) {
  char buf[4096];
  const ssize_t n = read(fd, buf, sizeof buf);
  if (n > 0) {
    into.append(buf, static_cast<std::size_t>(n));
  } else if (n == 0 || errno != EINTR) {
    open = false;
  }
}

int wait_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

/// Runs slat-inspect with args; kills it after timeout_s.
Run inspect(const std::vector<std::string>& args, double timeout_s = 20.0) {
  const std::string program = SLAT_BINARY_DIR "/slat-inspect";
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out_pipe[2];
  int err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(err_pipe[0]);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  Run run;
  bool out_open = true;
  bool err_open = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while ((out_open || err_open) && std::chrono::steady_clock::now() < deadline) {
    pollfd fds[2] = {{out_open ? out_pipe[0] : -1, POLLIN, 0}, {err_open ? err_pipe[0] : -1, POLLIN, 0}};
    if (poll(fds, 2, 100) <= 0) continue;
    if (fds[0].revents) drain(out_pipe[0], run.out, out_open);
    if (fds[1].revents) drain(err_pipe[0], run.err, err_open);
  }
  if (out_open || err_open) kill(pid, SIGKILL);
  close(out_pipe[0]);
  close(err_pipe[0]);
  run.code = wait_exit(pid);
  return run;
}

/// inspect() with --ns of the scoped namespace in front.
Run inspect(const test::ScopedNamespace& ns, std::vector<std::string> args, double timeout_s = 20.0) {
  args.insert(args.begin(), {"--ns", ns.name()});
  return inspect(args, timeout_s);
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out.push_back(json::parse(line));
  }
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::set<std::string> keys(const json& object) {
  std::set<std::string> out;
  for (const auto& [key, value] : object.items()) out.insert(key);
  return out;
}

/// A child process creates the board, writes one value and dies without
/// cleaning up: its pid stays in the segment, dead.
pid_t leave_dead_board(const shm::BoardName& name) {
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      shm::BoardWriter writer(name, probe_layout());
      writer.latest<Tick>("tick").write(Tick{5}, 1);
      _exit(0);  // with the writer still open: no destructor, it "crashes"
    } catch (...) {
      _exit(1);
    }
  }
  EXPECT_EQ(wait_exit(pid), 0);
  return pid;
}

bool segment_exists(const std::string& name) { return std::filesystem::exists("/dev/shm/" + name); }

}  // namespace

// ------------------------------------------------------------------- list ---

TEST(InspectList, TextShowsLiveWriterAndEntries) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"list"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, ns.name() + ".1.1.probe")) << run.out;
  EXPECT_TRUE(contains(run.out, "writer " + std::to_string(getpid()) + "  alive")) << run.out;
  EXPECT_TRUE(contains(run.out, "heartbeat ")) << run.out;
  EXPECT_TRUE(contains(run.out, "status  Status  v2")) << run.out;
  EXPECT_TRUE(contains(run.out, "tick    Tick    v1")) << run.out;
  EXPECT_TRUE(contains(run.out, "idle    Tick    v0  never written")) << run.out;
}

TEST(InspectList, JsonHasTheDocumentedShape) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"list", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = json::parse(run.out);
  EXPECT_EQ(keys(j), (std::set<std::string>{"boards"}));
  ASSERT_EQ(j["boards"].size(), 1u);
  const auto& b = j["boards"][0];
  EXPECT_EQ(keys(b), (std::set<std::string>{"name", "team", "player", "board", "writer_pid",
                                            "alive", "heartbeat_age_s", "entries"}));
  EXPECT_EQ(b["name"], ns.name() + ".1.1.probe");
  EXPECT_EQ(b["team"], 1);
  EXPECT_EQ(b["player"], 1);
  EXPECT_EQ(b["board"], "probe");
  EXPECT_EQ(b["writer_pid"], getpid());
  EXPECT_EQ(b["alive"], true);
  EXPECT_GE(b["heartbeat_age_s"].get<double>(), 0.0);
  EXPECT_LT(b["heartbeat_age_s"].get<double>(), 10.0);
  ASSERT_EQ(b["entries"].size(), 3u);
  const auto& status = b["entries"][0];
  EXPECT_EQ(keys(status), (std::set<std::string>{"name", "type", "version", "sequence", "age_s"}));
  EXPECT_EQ(status["name"], "status");
  EXPECT_EQ(status["type"], "Status");
  EXPECT_EQ(status["version"], 2);
  EXPECT_EQ(status["sequence"], 2);
  EXPECT_GE(status["age_s"].get<double>(), 0.0);
  EXPECT_EQ(b["entries"][1]["name"], "tick");
  EXPECT_EQ(b["entries"][1]["version"], 1);
  EXPECT_EQ(b["entries"][2]["name"], "idle");
  EXPECT_EQ(b["entries"][2]["version"], 0);
  EXPECT_TRUE(b["entries"][2]["age_s"].is_null());
}

TEST(InspectList, ShowsADeadWriterAfterItsProcessIsGone) {
  test::ScopedNamespace ns;
  const pid_t dead = leave_dead_board(ns.board("probe", 2, 4));
  const auto text = inspect(ns, {"list"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, ns.name() + ".2.4.probe  writer " + std::to_string(dead) + "  dead"))
      << text.out;
  const auto run = inspect(ns, {"list", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto b = json::parse(run.out)["boards"][0];
  EXPECT_EQ(b["team"], 2);
  EXPECT_EQ(b["player"], 4);
  EXPECT_EQ(b["writer_pid"], dead);
  EXPECT_EQ(b["alive"], false);
  EXPECT_EQ(b["entries"][1]["version"], 1);
}

TEST(InspectList, LiveWriterWithoutHeartbeatIsStale) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto run = inspect(ns, {"--stale-after", "0.1", "list"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "writer " + std::to_string(getpid()) + "  stale")) << run.out;
  const auto j = json::parse(inspect(ns, {"list", "--json"}).out);
  EXPECT_EQ(j["boards"][0]["alive"], true);  // the process lives; staleness is the age
  EXPECT_GE(j["boards"][0]["heartbeat_age_s"].get<double>(), 0.25);
}

TEST(InspectList, EmptyNamespace) {
  test::ScopedNamespace ns;
  EXPECT_EQ(json::parse(inspect(ns, {"list", "--json"}).out), json::parse(R"({"boards": []})"));
  const auto text = inspect(ns, {"list"});
  EXPECT_EQ(text.code, 0);
  EXPECT_TRUE(contains(text.out, "no boards")) << text.out;
}

// -------------------------------------------------------------------- get ---

TEST(InspectGet, EntryAsText) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"get", "1.1.probe/status"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "# " + ns.name() + ".1.1.probe/status  Status  version 2  stamp_ns 200"))
      << run.out;
  EXPECT_TRUE(contains(run.out, "\nmode: 7\nspeed: 1.5\ntarget:\n  x: 1.5\n  y: -2.25\n")) << run.out;
  EXPECT_TRUE(contains(run.out, "path:\n  - x: 0.5\n    y: 1.0\n  - x: 3.0\n    y: 4.5\n")) << run.out;
  EXPECT_TRUE(contains(run.out, "counts: [10, 20, 30]\nlabel: \"kick\"\nok: true\n")) << run.out;
}

TEST(InspectGet, EntryAsJson) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"get", "1.1.probe/status", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = json::parse(run.out);
  EXPECT_EQ(j["board"], ns.name() + ".1.1.probe");
  EXPECT_EQ(j["entry"], "status");
  EXPECT_EQ(j["type"], "Status");
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(j["stamp_ns"], 200);
  EXPECT_GE(j["age_s"].get<double>(), 0.0);
  const auto& v = j["value"];
  EXPECT_EQ(v["mode"], 7);
  EXPECT_DOUBLE_EQ(v["speed"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(v["target"]["y"].get<double>(), -2.25);
  EXPECT_DOUBLE_EQ(v["path"][1]["y"].get<double>(), 4.5);
  EXPECT_EQ(v["counts"], json::parse("[10, 20, 30]"));
  EXPECT_EQ(v["label"], "kick");
  EXPECT_EQ(v["ok"], true);
}

TEST(InspectGet, FieldPathsReachIntoRecordsAndArrays) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto scalar = [&](const std::string& target) {
    const auto run = inspect(ns, {"get", target});
    EXPECT_EQ(run.code, 0) << target << ": " << run.err;
    const auto newline = run.out.find('\n');
    return run.out.substr(newline + 1);  // after the "# ..." header
  };
  EXPECT_EQ(scalar("1.1.probe/status.mode"), "7\n");
  EXPECT_EQ(scalar("1.1.probe/status.target.y"), "-2.25\n");
  EXPECT_EQ(scalar("1.1.probe/status.path[1].x"), "3.0\n");
  EXPECT_EQ(scalar("1.1.probe/status.path.1.y"), "4.5\n");
  EXPECT_EQ(scalar("1.1.probe/status.counts[2]"), "30\n");
  EXPECT_EQ(scalar("1.1.probe/status.counts"), "[10, 20, 30]\n");
  EXPECT_EQ(scalar("1.1.probe/status.target"), "x: 1.5\ny: -2.25\n");
  const auto run = inspect(ns, {"get", "--json", "1.1.probe/status.path[0]"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = json::parse(run.out);
  EXPECT_EQ(j["field"], "path[0]");
  EXPECT_EQ(j["version"], 2);
  EXPECT_DOUBLE_EQ(j["value"]["y"].get<double>(), 1.0);
}

TEST(InspectGet, WholeBoardAndNeverWrittenEntry) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"get", "1.1.probe", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = json::parse(run.out);
  EXPECT_EQ(j["board"], ns.name() + ".1.1.probe");
  ASSERT_EQ(j["entries"].size(), 3u);
  EXPECT_EQ(j["entries"][0]["value"]["mode"], 7);
  EXPECT_EQ(j["entries"][1]["value"]["count"], 42);
  EXPECT_EQ(j["entries"][2]["entry"], "idle");
  EXPECT_EQ(j["entries"][2]["version"], 0);
  EXPECT_TRUE(j["entries"][2]["value"].is_null());
  const auto text = inspect(ns, {"get", "1.1.probe"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "/tick  Tick  version 1  stamp_ns 300")) << text.out;
  EXPECT_TRUE(contains(text.out, "\ncount: 42\n")) << text.out;
  EXPECT_TRUE(contains(text.out, "/idle  Tick  never written")) << text.out;
}

TEST(InspectGet, AcceptsTheFullSegmentName) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  // No --ns: the namespace comes with the name.
  const auto run = inspect({"get", "--json", ns.name() + ".1.1.probe/tick.count"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out)["value"], 42);
}

// ----------------------------------------------------------------- schema ---

TEST(InspectSchema, TextAndJsonComeFromTheSegment) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"schema", "1.1.probe", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = json::parse(run.out);
  const auto reader = shm::BoardReader::open_any(ns.board("probe"));
  EXPECT_EQ(j["name"], ns.name() + ".1.1.probe");
  EXPECT_EQ(j["schema"], reader.schema());
  char hash[19];
  std::snprintf(hash, sizeof hash, "0x%016llx", static_cast<unsigned long long>(reader.schema_hash()));
  EXPECT_EQ(j["schema_hash"], hash);
  EXPECT_EQ(j["schema"]["entries"][0]["type"], "Status");
  const auto text = inspect(ns, {"schema", "1.1.probe"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "kind probe")) << text.out;
  EXPECT_TRUE(contains(text.out, hash)) << text.out;
  EXPECT_TRUE(contains(text.out, "entry status: Status v3, " + std::to_string(sizeof(Status)) +
                                     " B, latest, 3 slots"))
      << text.out;
  EXPECT_TRUE(contains(text.out, "path    Vec2[2]  @24")) << text.out;
  EXPECT_TRUE(contains(text.out, "    x     f32      @0")) << text.out;
  EXPECT_TRUE(contains(text.out, "label   char[8]")) << text.out;
}

// ------------------------------------------------------------------- echo ---

TEST(InspectEcho, OncePrintsTheLatestVersion) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"echo", "--once", "1.1.probe/status.target"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "/status.target  Status  version 2")) << run.out;
  EXPECT_TRUE(contains(run.out, "\nx: 1.5\ny: -2.25\n---\n")) << run.out;
  const auto j = json_lines(inspect(ns, {"echo", "--once", "--json", "1.1.probe/tick"}).out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["version"], 1);
  EXPECT_EQ(j[0]["value"]["count"], 42);
}

TEST(InspectEcho, CountPrintsEachNewVersion) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    auto tick = board.writer.latest<Tick>("tick");
    for (std::uint64_t i = 100; !stop; ++i) {
      tick.write(Tick{i});
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const auto run = inspect(ns, {"echo", "-n", "3", "--new", "--json", "--timeout", "5", "1.1.probe/tick"});
  stop = true;
  writer.join();
  ASSERT_EQ(run.code, 0) << run.err;
  const auto lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 3u) << run.out;
  std::uint64_t previous = 1;  // the version present at start is skipped with --new
  for (const auto& line : lines) {
    EXPECT_GT(line["version"].get<std::uint64_t>(), previous);
    EXPECT_GE(line["value"]["count"].get<std::uint64_t>(), 100u);
    previous = line["version"].get<std::uint64_t>();
  }
}

TEST(InspectEcho, TimesOutWhenNothingNewArrives) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"echo", "--new", "--timeout", "0.3", "1.1.probe/tick"});
  EXPECT_EQ(run.code, 1);
  EXPECT_TRUE(contains(run.err, "no new version")) << run.err;
}

TEST(InspectEcho, SigintEndsIt) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  // Started by hand (not through inspect()) to send it SIGINT while it waits.
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, STDOUT_FILENO);
    execl(SLAT_BINARY_DIR "/slat-inspect", "slat-inspect", "--ns", ns.name().c_str(), "echo",
          "1.1.probe/tick", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGINT);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(wait_exit(pid), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
}

// --------------------------------------------------------------------- hz ---

TEST(InspectHz, MeasuresTheWriteRateLoosely) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  constexpr double kNominalHz = 50.0;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    auto tick = board.writer.latest<Tick>("tick");
    auto next = std::chrono::steady_clock::now();
    for (std::uint64_t i = 0; !stop; ++i) {
      tick.write(Tick{i});
      next += std::chrono::microseconds(static_cast<long>(1e6 / kNominalHz));
      std::this_thread::sleep_until(next);
    }
  });
  const auto json_run =
      inspect(ns, {"hz", "--json", "--duration", "1.5", "--period", "0.5", "1.1.probe/tick"});
  const auto text_run = inspect(ns, {"hz", "--duration", "1.2", "1.1.probe/tick"});
  stop = true;
  writer.join();
  ASSERT_EQ(json_run.code, 0) << json_run.err;
  const auto lines = json_lines(json_run.out);
  ASSERT_GE(lines.size(), 2u) << json_run.out;
  const auto& last = lines.back();
  EXPECT_EQ(last["entry"], "tick");
  ASSERT_TRUE(last["rate_hz"].is_number()) << json_run.out;
  EXPECT_GT(last["rate_hz"].get<double>(), 0.3 * kNominalHz);
  EXPECT_LT(last["rate_hz"].get<double>(), 3.0 * kNominalHz);
  EXPECT_GT(last["min_s"].get<double>(), 0.0);
  EXPECT_GE(last["max_s"].get<double>(), last["min_s"].get<double>());
  EXPECT_GE(last["window"].get<int>(), 10);
  ASSERT_EQ(text_run.code, 0) << text_run.err;
  EXPECT_TRUE(contains(text_run.out, "average rate: ")) << text_run.out;
  EXPECT_TRUE(contains(text_run.out, "std dev: ")) << text_run.out;
}

TEST(InspectHz, ReportsNoRateWithoutNewVersions) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto run = inspect(ns, {"hz", "--json", "--duration", "0.3", "1.1.probe/tick"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 1u) << run.out;
  EXPECT_TRUE(lines[0]["rate_hz"].is_null());
  EXPECT_EQ(lines[0]["window"], 0);
}

// ------------------------------------------------------------------ clean ---

TEST(InspectClean, RemovesDeadBoardsAndStrayTemporariesOnly) {
  test::ScopedNamespace ns;
  ProbeBoard live(ns);
  const pid_t dead = leave_dead_board(ns.board("probe", 1, 2));
  const std::string stray = ns.name() + ".1.3.probe.new." + std::to_string(dead);
  const std::string busy = ns.name() + ".1.4.probe.new." + std::to_string(getpid());
  for (const auto& name : {stray, busy}) close(open(("/dev/shm/" + name).c_str(), O_CREAT | O_WRONLY, 0600));
  const auto dry = inspect(ns, {"clean", "--dry-run"});
  ASSERT_EQ(dry.code, 0) << dry.err;
  EXPECT_TRUE(contains(dry.out, "would remove  " + ns.name() + ".1.2.probe")) << dry.out;
  EXPECT_TRUE(segment_exists(ns.name() + ".1.2.probe"));

  const auto run = inspect(ns, {"clean", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = json::parse(run.out);
  std::set<std::string> removed;
  std::set<std::string> kept;
  for (const auto& r : j["removed"]) removed.insert(r["name"]);
  for (const auto& k : j["kept"]) kept.insert(k["name"]);
  EXPECT_EQ(removed, (std::set<std::string>{ns.name() + ".1.2.probe", stray}));
  EXPECT_EQ(kept, (std::set<std::string>{ns.name() + ".1.1.probe", busy}));
  EXPECT_FALSE(segment_exists(ns.name() + ".1.2.probe"));
  EXPECT_FALSE(segment_exists(stray));
  EXPECT_TRUE(segment_exists(ns.name() + ".1.1.probe"));
  EXPECT_TRUE(segment_exists(busy));

  const auto all = inspect(ns, {"clean", "--all"});
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_TRUE(contains(all.out, "removed  " + ns.name() + ".1.1.probe")) << all.out;
  EXPECT_FALSE(segment_exists(ns.name() + ".1.1.probe"));
  EXPECT_FALSE(segment_exists(busy));
}

TEST(InspectClean, LeavesOtherNamespacesAlone) {
  test::ScopedNamespace ns;
  test::ScopedNamespace other;
  leave_dead_board(other.board("probe"));
  const auto run = inspect(ns, {"clean", "--all"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "nothing to clean")) << run.out;
  EXPECT_TRUE(segment_exists(other.board("probe").segment()));
}

// ----------------------------------------------------------------- errors ---

TEST(InspectErrors, MissingBoardEntryOrFieldExitsOneNamingIt) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto no_board = inspect(ns, {"get", "1.9.probe"});
  EXPECT_EQ(no_board.code, 1);
  EXPECT_TRUE(contains(no_board.err, ns.name() + ".1.9.probe does not exist")) << no_board.err;
  const auto no_entry = inspect(ns, {"get", "1.1.probe/nope"});
  EXPECT_EQ(no_entry.code, 1);
  EXPECT_TRUE(contains(no_entry.err, "no entry 'nope'")) << no_entry.err;
  const auto no_field = inspect(ns, {"get", "1.1.probe/status.target.z"});
  EXPECT_EQ(no_field.code, 1);
  EXPECT_TRUE(contains(no_field.err, "no field 'target.z'")) << no_field.err;
  const auto no_index = inspect(ns, {"get", "1.1.probe/status.path[2]"});
  EXPECT_EQ(no_index.code, 1);
  EXPECT_TRUE(contains(no_index.err, "no field 'path[2]'")) << no_index.err;
  for (const auto& sub : {"echo", "hz"}) {
    const auto run = inspect(ns, {sub, "1.1.probe/nope"}, 5.0);
    EXPECT_EQ(run.code, 1) << sub;
    EXPECT_TRUE(contains(run.err, "no entry 'nope'")) << sub << ": " << run.err;
  }
  const auto schema = inspect(ns, {"schema", "3.3.probe"});
  EXPECT_EQ(schema.code, 1);
  EXPECT_TRUE(contains(schema.err, ".3.3.probe does not exist")) << schema.err;
}

TEST(InspectErrors, WrongUseExitsTwo) {
  test::ScopedNamespace ns;
  ProbeBoard board(ns);
  const auto unknown = inspect(ns, {"frobnicate"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(contains(unknown.err, "unknown subcommand 'frobnicate'")) << unknown.err;
  EXPECT_EQ(inspect(ns, {}).code, 2);
  const auto missing = inspect(ns, {"get"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(contains(missing.err, "required")) << missing.err;
  const auto syntax = inspect(ns, {"get", "1.x.probe"});
  EXPECT_EQ(syntax.code, 2);
  EXPECT_TRUE(contains(syntax.err, "bad board '1.x.probe'")) << syntax.err;
  const auto no_entry = inspect(ns, {"echo", "1.1.probe"});
  EXPECT_EQ(no_entry.code, 2);
  EXPECT_TRUE(contains(no_entry.err, "expected BOARD/ENTRY")) << no_entry.err;
  EXPECT_EQ(inspect(ns, {"schema", "1.1.probe/status"}).code, 2);
  EXPECT_EQ(inspect(ns, {"get", "1.1.probe/status.path[x]"}).code, 2);
  EXPECT_EQ(inspect(ns, {"hz", "1.1.probe/tick.count", "--duration", "0.1"}).code, 2);
  EXPECT_EQ(inspect({"--ns", "bad ns", "list"}).code, 2);
  EXPECT_EQ(inspect(ns, {"echo", "--once", "-n", "2", "1.1.probe/tick"}).code, 2);
}

TEST(InspectHelp, ExitsZero) {
  const auto run = inspect({"--help"});
  EXPECT_EQ(run.code, 0);
  EXPECT_TRUE(contains(run.out, "clean")) << run.out;
}

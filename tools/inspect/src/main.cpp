// slat-inspect: look at the blackboards of a namespace, like `ros2 topic`.
//
//   slat-inspect list                      boards, writers and entries
//   slat-inspect get BOARD[/ENTRY[.field]] the latest value
//   slat-inspect echo BOARD/ENTRY[.field]  every new version as it arrives
//   slat-inspect hz BOARD/ENTRY            the rate of new versions
//   slat-inspect schema BOARD              the layout stored in the segment
//   slat-inspect clean                     remove boards whose writer is gone
//
// Exit codes: 0 success, 1 a board, entry or field is missing (or another
// error), 2 wrong use.
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <iostream>

#include "commands.hpp"

namespace {

using namespace slat::inspect;

void add_common_options(CLI::App& app, CommonOptions& common) {
  app.add_option("--ns", common.ns, "board namespace")->capture_default_str();
  app.add_flag("--json", common.json, "JSON output (JSON Lines for echo and hz)");
  app.add_option("--stale-after", common.stale_after_s,
                 "seconds without a heartbeat after which a live writer counts as stale")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

struct Options {
  CommonOptions common;
  std::string target;
  EchoOptions echo;
  HzOptions hz;
  CleanOptions clean;
};

std::function<int()> add_list(CLI::App& app, Options& o) {
  app.add_subcommand("list", "boards of the namespace: writer, liveness, entries");
  return [&o] { return run_list(o.common); };
}

std::function<int()> add_get(CLI::App& app, Options& o) {
  auto* sub = app.add_subcommand("get", "the latest value of a board, entry or field");
  sub->add_option("target", o.target, "BOARD[/ENTRY[.field]], BOARD as 1.3.motion or ns.1.3.motion")
      ->required();
  return [&o] { return run_get(o.common, o.target); };
}

std::function<int()> add_echo(CLI::App& app, Options& o) {
  auto* sub = app.add_subcommand("echo", "print every new version of an entry");
  sub->add_option("target", o.echo.target, "BOARD/ENTRY[.field]")->required();
  auto* once = sub->add_flag_function(
      "--once", [&o](std::int64_t) { o.echo.count = 1; }, "print one version and stop");
  sub->add_option("-n,--count", o.echo.count, "stop after this many versions")->excludes(once);
  sub->add_flag("--new", o.echo.new_only, "skip the version present at start");
  sub->add_option("--timeout", o.echo.timeout_s,
                  "give up (exit 1) when no new version came for this many seconds")
      ->check(CLI::PositiveNumber);
  return [&o] { return run_echo(o.common, o.echo); };
}

std::function<int()> add_hz(CLI::App& app, Options& o) {
  auto* sub = app.add_subcommand("hz", "rate of new versions of an entry");
  sub->add_option("target", o.hz.target, "BOARD/ENTRY")->required();
  sub->add_option("-w,--window", o.hz.window, "samples the statistics cover")
      ->capture_default_str();
  sub->add_option("--duration", o.hz.duration_s, "stop after this many seconds")
      ->check(CLI::PositiveNumber);
  sub->add_option("--period", o.hz.period_s, "seconds between reports")->capture_default_str();
  return [&o] { return run_hz(o.common, o.hz); };
}

std::function<int()> add_schema(CLI::App& app, Options& o) {
  auto* sub = app.add_subcommand("schema", "the layout stored in a board's segment");
  sub->add_option("board", o.target, "BOARD")->required();
  return [&o] { return run_schema(o.common, o.target); };
}

std::function<int()> add_clean(CLI::App& app, Options& o) {
  auto* sub = app.add_subcommand("clean", "remove boards whose writer is dead or gone");
  sub->add_flag("--all", o.clean.all, "remove boards with a live writer too");
  sub->add_flag("--dry-run", o.clean.dry_run, "only print what would be removed");
  return [&o] { return run_clean(o.common, o.clean); };
}

int fail(int code, const std::string& message) {
  std::cerr << "slat-inspect: " << message << '\n';
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slat-inspect: look at the shared-memory blackboards of a namespace"};
  Options options;
  add_common_options(app, options.common);
  app.fallthrough();  // common options may also follow the subcommand
  app.require_subcommand(1);
  std::map<const CLI::App*, std::function<int()>> runs;
  for (auto add : {add_list, add_get, add_echo, add_hz, add_schema, add_clean}) {
    auto run = add(app, options);
    runs[app.get_subcommands({}).back()] = std::move(run);
  }
  try {
    app.parse(argc, argv);
    if (!slat::shm::is_valid_name_part(options.common.ns)) {
      throw UsageError("bad namespace '" + options.common.ns +
                       "': use letters, digits, '_' or '-' (at most 32)");
    }
    return runs.at(app.get_subcommands().front())();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && !app.remaining().empty()) {
      return fail(kExitUsage, "unknown subcommand '" + app.remaining().front() +
                                  "' (expected list, get, echo, hz, schema or clean)");
    }
    app.exit(e);
    return kExitUsage;
  } catch (const UsageError& e) {
    return fail(kExitUsage, e.what());
  } catch (const NotFound& e) {
    return fail(kExitNotFound, e.what());
  } catch (const std::exception& e) {
    return fail(kExitNotFound, e.what());
  }
}

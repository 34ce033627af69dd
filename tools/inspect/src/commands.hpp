#pragma once
// The subcommands of slat-inspect. Each returns the process exit code and
// throws UsageError / NotFound for the errors main() maps to exit codes.
#include <cstddef>
#include <optional>
#include <string>

#include "common.hpp"

namespace slat::inspect {

int run_list(const CommonOptions& common);

int run_get(const CommonOptions& common, const std::string& target);

struct EchoOptions {
  std::string target;
  std::size_t count = 0;  // 0: until interrupted
  bool new_only = false;  // skip the version present at start
  std::optional<double> timeout_s;  // give up when no new version came for this long
};
int run_echo(const CommonOptions& common, const EchoOptions& options);

struct HzOptions {
  std::string target;
  std::size_t window = 10000;       // samples the statistics cover, as ros2 topic hz -w
  std::optional<double> duration_s;  // stop after this long (default: until interrupted)
  double period_s = 1.0;            // seconds between reports
};
int run_hz(const CommonOptions& common, const HzOptions& options);

int run_schema(const CommonOptions& common, const std::string& board);

struct CleanOptions {
  bool all = false;      // live boards too
  bool dry_run = false;  // only tell what would go
};
int run_clean(const CommonOptions& common, const CleanOptions& options);

}  // namespace slat::inspect

#pragma once
// What the process tests of slat-team share: a fresh run folder, the
// command line of a team run of a scenario in config/scenarios, reading files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "slat/testing/child_process.hpp"

namespace slat::test {

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("slat-test-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::vector<std::string> team_args(const std::string& scenario, const std::string& ns,
                                          const std::filesystem::path& out, std::vector<std::string> extra) {
  const std::string source = SLAT_SOURCE_DIR;
  std::vector<std::string> argv{program("slat-team"),
                                "--scenario", source + "/config/scenarios/" + scenario,
                                "--config-dir", source + "/config",
                                "--ns", ns,
                                "--out", out.string(),
                                "--log-level", "warn"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace slat::test

#pragma once
// slat-eval report: the results page of `make experiments` (docs/results.md):
// Table 5.2 on the three-robot run per gate setting and seed, the trade-off
// between keyframe share and ATE, what the gate saves, the stand-and-go
// runs, and the keyframe event experiments, with plainly stated verdicts
// on the thesis's claims.
#include <filesystem>
#include <string>
#include <vector>

namespace slat::tools::eval {

struct ReportRun {
  std::string setting;  // all, tau0.6, adaptive, tau0.7, tau0.8, fixed, alone
  std::string seed;
  std::filesystem::path folder;
};

/// Parses SETTING/SEED=FOLDER; throws std::invalid_argument.
ReportRun parse_report_run(const std::string& text);

/// Writes the page and its figures (next to it, in a folder of its name).
/// runs: of the three-robot run; uneven_runs: of the stand-and-go scenario
/// (may be empty); keyframe_results: slat-keyframe experiments'
/// results.json, or empty.
void write_report(const std::vector<ReportRun>& runs, const std::vector<ReportRun>& uneven_runs,
                  const std::filesystem::path& page, const std::filesystem::path& keyframe_results,
                  const std::filesystem::path& config_dir);

}  // namespace slat::tools::eval

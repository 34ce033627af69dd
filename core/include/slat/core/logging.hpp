#pragma once
// One logging set-up for every process: spdlog to stderr, with the process
// name and robot in each line so that a team's interleaved logs stay readable.
#include <string>

namespace slat::core {

/// Configures spdlog's default logger. level is one of trace, debug, info,
/// warn, error, critical, off; an unknown level throws std::invalid_argument.
void setup_logging(const std::string& process_name, const std::string& level);

}  // namespace slat::core

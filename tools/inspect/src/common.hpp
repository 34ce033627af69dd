#pragma once
// What every slat-inspect subcommand shares: the common options, the errors
// that choose the exit code, and small output helpers.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/core/time.hpp"
#include "slat/shm/board.hpp"

namespace slat::inspect {

/// How long a waiting subcommand (echo, hz) sleeps between looks at the
/// board: short enough that Ctrl-C and --duration end it promptly.
constexpr core::Nanoseconds kWaitSlice = 100 * core::kNanosPerMilli;

/// Output JSON keeps the order of the schema (fields as declared).
using Json = nlohmann::ordered_json;

struct CommonOptions {
  std::string ns{shm::kDefaultNamespace};
  bool json = false;
  double stale_after_s = 1.0;

  core::Nanoseconds stale_after_ns() const { return core::from_seconds(stale_after_s); }
};

/// Wrong use of the program (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// A board, entry or field that does not exist (exit code 1).
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitNotFound = 1;
inline constexpr int kExitUsage = 2;

/// Opens a board for reading; BoardNotFound becomes NotFound.
shm::BoardReader open_board(const shm::BoardName& name);

/// The description of one entry; NotFound names board and entry.
shm::EntryDescription find_entry(const shm::BoardReader& reader, const std::string& entry);

/// Seconds since a sample was written; nullopt for version 0 (never written).
std::optional<double> age_s(const shm::SampleInfo& info);
Json age_json(const shm::SampleInfo& info);

/// "alive", "stale", "dead" (pid gone) or "stopped" (writer left cleanly).
std::string writer_state(const shm::WriterStatus& status);

/// "0.012 s" style, or "-" when there is no value.
std::string format_seconds(std::optional<double> seconds);
std::string hex64(std::uint64_t value);

/// Prints rows as aligned columns, two spaces apart; the last column is not padded.
void print_table(const std::vector<std::vector<std::string>>& rows, const std::string& indent = "");

/// Installs SIGINT/SIGTERM handlers that only set a flag (streams poll it).
void install_stop_handlers();
bool stop_requested();

}  // namespace slat::inspect

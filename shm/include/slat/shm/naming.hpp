#pragma once
// Board names: <ns>.<team>.<player>.<board>, one shared-memory segment each.
// The namespace keeps parallel runs and tests apart; the simulator's own
// boards use team 0, player 0.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace slat::shm {

inline constexpr std::string_view kDefaultNamespace = "slat";

struct BoardName {
  std::string ns{kDefaultNamespace};
  int team = 0;
  int player = 0;
  std::string board;

  /// "<ns>.<team>.<player>.<board>"; throws std::invalid_argument on a bad part.
  [[nodiscard]] std::string segment() const;
  /// Parses a segment name; nullopt when it is not one of ours.
  static std::optional<BoardName> parse(std::string_view segment);

  friend bool operator==(const BoardName&, const BoardName&) = default;
};

/// Namespaces and board kinds: letters, digits, '_' and '-', at most 32 characters.
bool is_valid_name_part(std::string_view part);

/// Every board segment of namespace ns that exists on this host, sorted.
std::vector<BoardName> list_boards(std::string_view ns);

}  // namespace slat::shm

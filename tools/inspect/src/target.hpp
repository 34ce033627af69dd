#pragma once
// What a subcommand points at: BOARD[/ENTRY[.field...]].
//
//   BOARD  team.player.board within --ns (1.3.motion), or the full segment
//          name ns.team.player.board (slat.1.3.motion)
//   ENTRY  an entry of that board
//   field  a path into the entry's value: names joined by '.', array
//          elements as [i] (or .i): pose.x, points[1].y, xyz.2
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "slat/shm/naming.hpp"

namespace slat::inspect {

struct PathStep {
  std::string key;                   // a field name, or digits that may index an array
  std::optional<std::size_t> index;  // set for [i]
};

struct Target {
  shm::BoardName board;
  std::string entry;             // empty: the whole board
  std::string field;             // the path as written, empty: the whole entry
  std::vector<PathStep> path;
};

/// Parses BOARD alone (no '/'); UsageError on bad syntax.
shm::BoardName parse_board(std::string_view text, const std::string& ns);

enum class EntryPart { optional, required, forbidden };

/// Parses BOARD[/ENTRY[.field]]; UsageError on bad syntax.
Target parse_target(std::string_view text, const std::string& ns, EntryPart entry);

/// A readable form of a path ("points[1].x").
std::string path_text(const std::vector<PathStep>& path);

}  // namespace slat::inspect

// slat-inspect get BOARD[/ENTRY[.field]]: the latest value, once.
#include <iostream>

#include "commands.hpp"
#include "target.hpp"
#include "value.hpp"

namespace slat::inspect {

namespace {

int get_board(const CommonOptions& common, const shm::BoardReader& reader, const Target& target) {
  Json entries = Json::array();
  bool first = true;
  for (const auto& entry : reader.entries()) {
    const auto reading = read_latest(reader, entry, target);
    if (common.json) {
      entries.push_back(to_json(reading));
    } else {
      if (!first) std::cout << '\n';
      print_text(std::cout, reading);
    }
    first = false;
  }
  if (common.json) {
    std::cout << Json{{"board", reader.name().segment()}, {"entries", entries}}.dump() << '\n';
  }
  return 0;
}

}  // namespace

int run_get(const CommonOptions& common, const std::string& text) {
  const auto target = parse_target(text, common.ns, EntryPart::optional);
  const auto reader = open_board(target.board);
  if (target.entry.empty()) return get_board(common, reader, target);
  const auto reading = read_latest(reader, find_entry(reader, target.entry), target);
  if (common.json) {
    std::cout << to_json(reading).dump() << '\n';
  } else {
    print_text(std::cout, reading);
  }
  return 0;
}

}  // namespace slat::inspect

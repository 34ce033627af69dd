// slat-inspect list: the boards of a namespace, their writer and entries.
#include <iostream>

#include "commands.hpp"

namespace slat::inspect {

namespace {

Json entry_json(const shm::EntryDescription& e) {
  // One write makes one version, so the count of writes equals the version.
  return Json{{"name", e.name},
              {"type", e.type.name},
              {"version", e.version},
              {"sequence", e.version},
              {"age_s", age_json(e.last)}};
}

Json board_json(const shm::BoardName& name, const shm::BoardReader* reader,
                const CommonOptions& common) {
  Json j{{"name", name.segment()}, {"team", name.team}, {"player", name.player},
         {"board", name.board},    {"writer_pid", nullptr}, {"alive", false},
         {"heartbeat_age_s", nullptr}, {"entries", Json::array()}};
  if (!reader) return j;
  const auto status = reader->writer_status(common.stale_after_ns());
  if (status.pid != 0) j["writer_pid"] = status.pid;
  j["alive"] = status.alive;
  j["heartbeat_age_s"] = status.heartbeat_age_s;
  for (const auto& e : reader->entries()) j["entries"].push_back(entry_json(e));
  return j;
}

std::string entry_state(const shm::EntryDescription& e) {
  if (e.version == 0) return "never written";
  return "written " + format_seconds(age_s(e.last)) + " ago";
}

void print_board(const shm::BoardName& name, const shm::BoardReader* reader,
                 const CommonOptions& common) {
  if (!reader) {
    std::cout << name.segment() << "  unreadable\n";
    return;
  }
  const auto status = reader->writer_status(common.stale_after_ns());
  std::cout << name.segment() << "  writer " << status.pid << "  " << writer_state(status)
            << "  heartbeat " << format_seconds(status.heartbeat_age_s) << " ago  generation "
            << status.generation << '\n';
  std::vector<std::vector<std::string>> rows;
  for (const auto& e : reader->entries()) {
    rows.push_back({e.name, e.type.name, "v" + std::to_string(e.version), entry_state(e)});
  }
  print_table(rows, "  ");
}

// nullopt when the board vanished since it was listed; a null reader when
// its segment cannot be read (the reason goes to stderr).
std::optional<std::optional<shm::BoardReader>> try_open(const shm::BoardName& name) {
  try {
    return std::optional<shm::BoardReader>(shm::BoardReader::open_any(name));
  } catch (const shm::BoardNotFound&) {
    return std::nullopt;
  } catch (const shm::BoardError& e) {
    std::cerr << "slat-inspect: " << e.what() << '\n';
    return std::optional<shm::BoardReader>();
  }
}

}  // namespace

int run_list(const CommonOptions& common) {
  Json boards = Json::array();
  std::size_t shown = 0;
  for (const auto& name : shm::list_boards(common.ns)) {
    const auto opened = try_open(name);
    if (!opened) continue;
    const shm::BoardReader* reader = opened->has_value() ? &**opened : nullptr;
    if (common.json) {
      boards.push_back(board_json(name, reader, common));
    } else {
      print_board(name, reader, common);
    }
    ++shown;
  }
  if (common.json) {
    std::cout << Json{{"boards", boards}}.dump() << '\n';
  } else if (shown == 0) {
    std::cout << "no boards in namespace '" << common.ns << "'\n";
  }
  return 0;
}

}  // namespace slat::inspect

// slat-inspect clean: removes the boards of a namespace whose writer is gone.
//
// A board goes when its writer is dead or stopped (pid 0); with --all, live
// ones go too. Also removes the temporary segments "<board>.new.<pid>" that
// a writer killed while creating its board leaves behind (pid dead, or any
// with --all). A segment that cannot be read as a board is kept unless --all.
#include <charconv>
#include <filesystem>
#include <iostream>

#include "commands.hpp"

namespace slat::inspect {

namespace {

constexpr const char* kShmDirectory = "/dev/shm";
constexpr std::string_view kTempMarker = ".new.";

struct Verdict {
  std::string name;
  std::string reason;
  bool remove = false;
  std::optional<shm::BoardName> board;  // unset for a temporary segment
};

Verdict judge_board(const shm::BoardName& name, const CommonOptions& common, bool all) {
  Verdict v{name.segment(), "", all, name};
  try {
    const auto status = shm::BoardReader::open_any(name).writer_status(common.stale_after_ns());
    v.reason = writer_state(status);
    if (status.pid != 0) v.reason += " writer " + std::to_string(status.pid);
    v.remove = all || !status.alive;
  } catch (const shm::BoardError& e) {
    v.reason = std::string("unreadable: ") + e.what();
  }
  return v;
}

std::optional<std::int32_t> temp_pid(std::string_view file, const std::string& ns) {
  const auto marker = file.rfind(kTempMarker);
  if (marker == std::string_view::npos) return std::nullopt;
  const auto board = shm::BoardName::parse(file.substr(0, marker));
  if (!board || board->ns != ns) return std::nullopt;
  const auto digits = file.substr(marker + kTempMarker.size());
  std::int32_t pid = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
    return std::nullopt;
  }
  return pid;
}

std::vector<Verdict> judge_temporaries(const CommonOptions& common, bool all) {
  std::vector<Verdict> out;
  std::error_code ec;
  for (const auto& file : std::filesystem::directory_iterator(kShmDirectory, ec)) {
    const auto name = file.path().filename().string();
    const auto pid = temp_pid(name, common.ns);
    if (!pid) continue;
    const bool alive = shm::process_alive(*pid, 0);
    out.push_back({name, std::string("temporary of ") + (alive ? "live" : "dead") + " pid " +
                             std::to_string(*pid),
                   all || !alive, std::nullopt});
  }
  return out;
}

bool remove_segment(const Verdict& v) {
  if (v.board) return shm::remove_board(*v.board);
  std::error_code ec;
  return std::filesystem::remove(std::filesystem::path(kShmDirectory) / v.name, ec);
}

void print_verdicts(const std::vector<Verdict>& verdicts, bool dry_run) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& v : verdicts) {
    rows.push_back({v.remove ? (dry_run ? "would remove" : "removed") : "kept", v.name, v.reason});
  }
  if (rows.empty()) std::cout << "nothing to clean\n";
  print_table(rows);
}

Json verdicts_json(const std::vector<Verdict>& verdicts, bool dry_run) {
  Json removed = Json::array();
  Json kept = Json::array();
  for (const auto& v : verdicts) {
    (v.remove ? removed : kept).push_back(Json{{"name", v.name}, {"reason", v.reason}});
  }
  return Json{{"dry_run", dry_run}, {"removed", removed}, {"kept", kept}};
}

}  // namespace

int run_clean(const CommonOptions& common, const CleanOptions& options) {
  std::vector<Verdict> verdicts;
  for (const auto& name : shm::list_boards(common.ns)) {
    verdicts.push_back(judge_board(name, common, options.all));
  }
  for (auto& v : judge_temporaries(common, options.all)) verdicts.push_back(std::move(v));
  int failures = 0;
  for (auto& v : verdicts) {
    if (!v.remove || options.dry_run || remove_segment(v)) continue;
    std::cerr << "slat-inspect: could not remove " << v.name << '\n';
    v.remove = false;
    ++failures;
  }
  if (common.json) {
    std::cout << verdicts_json(verdicts, options.dry_run).dump() << '\n';
  } else {
    print_verdicts(verdicts, options.dry_run);
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace slat::inspect

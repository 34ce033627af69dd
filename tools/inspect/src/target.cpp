#include "target.hpp"

#include <charconv>

#include "common.hpp"

namespace slat::inspect {

namespace {

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto pos = text.find(sep, start);
    parts.push_back(text.substr(start, pos == std::string_view::npos ? pos : pos - start));
    if (pos == std::string_view::npos) return parts;
    start = pos + 1;
  }
}

std::size_t parse_index(std::string_view digits, std::string_view whole) {
  std::size_t value = 0;
  const auto* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (digits.empty() || ec != std::errc() || ptr != end) {
    throw UsageError("bad array index '[" + std::string(digits) + "]' in '" + std::string(whole) +
                     "'");
  }
  return value;
}

// "points[1]" -> points, [1]; "[2][3]" -> [2], [3].
void parse_path_part(std::string_view part, std::string_view whole, std::vector<PathStep>& out) {
  const auto bracket = part.find('[');
  const auto name = part.substr(0, bracket);
  if (!name.empty()) out.push_back(PathStep{std::string(name), std::nullopt});
  if (name.empty() && bracket != 0) {
    throw UsageError("empty field name in '" + std::string(whole) + "'");
  }
  auto rest = bracket == std::string_view::npos ? std::string_view{} : part.substr(bracket);
  while (!rest.empty()) {
    const auto close = rest.find(']');
    if (rest.front() != '[' || close == std::string_view::npos) {
      throw UsageError("bad field path '" + std::string(whole) + "': unbalanced '['");
    }
    out.push_back(PathStep{{}, parse_index(rest.substr(1, close - 1), whole)});
    rest = rest.substr(close + 1);
  }
}

std::vector<PathStep> parse_path(std::string_view path, std::string_view whole) {
  std::vector<PathStep> steps;
  if (path.empty()) return steps;
  for (const auto part : split(path, '.')) parse_path_part(part, whole, steps);
  return steps;
}

}  // namespace

shm::BoardName parse_board(std::string_view text, const std::string& ns) {
  if (!shm::is_valid_name_part(ns)) {
    throw UsageError("bad namespace '" + ns + "': use letters, digits, '_' or '-' (at most 32)");
  }
  const auto dots = split(text, '.').size();
  const std::string full = dots == 3 ? ns + "." + std::string(text) : std::string(text);
  const auto name = shm::BoardName::parse(full);
  if (!name) {
    throw UsageError("bad board '" + std::string(text) +
                     "': expected TEAM.PLAYER.BOARD (e.g. 1.3.motion) or NS.TEAM.PLAYER.BOARD");
  }
  return *name;
}

Target parse_target(std::string_view text, const std::string& ns, EntryPart entry) {
  const auto slash = text.find('/');
  Target target;
  target.board = parse_board(text.substr(0, slash), ns);
  if (slash == std::string_view::npos) {
    if (entry == EntryPart::required) {
      throw UsageError("'" + std::string(text) + "' names no entry: expected BOARD/ENTRY");
    }
    return target;
  }
  if (entry == EntryPart::forbidden) {
    throw UsageError("'" + std::string(text) + "': expected a board only, without /ENTRY");
  }
  const auto rest = text.substr(slash + 1);
  const auto end = rest.find_first_of(".[");
  target.entry = std::string(rest.substr(0, end));
  if (target.entry.empty()) throw UsageError("'" + std::string(text) + "' names an empty entry");
  if (end != std::string_view::npos) {
    target.field = std::string(rest.substr(rest[end] == '.' ? end + 1 : end));
    target.path = parse_path(target.field, text);
    if (target.path.empty()) throw UsageError("'" + std::string(text) + "' has an empty field path");
  }
  return target;
}

std::string path_text(const std::vector<PathStep>& path) {
  std::string out;
  for (const auto& step : path) {
    if (step.index) {
      out += "[" + std::to_string(*step.index) + "]";
    } else {
      out += (out.empty() ? "" : ".") + step.key;
    }
  }
  return out;
}

}  // namespace slat::inspect

#include "slat/shm/naming.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <stdexcept>

namespace slat::shm {

namespace {

constexpr std::size_t kMaxPartLength = 32;
// Where Linux keeps POSIX shared memory (Boost.Interprocess uses shm_open).
constexpr const char* kShmDirectory = "/dev/shm";

std::optional<int> parse_number(std::string_view text) {
  int value = 0;
  const auto* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value < 0 || value > 255) return std::nullopt;
  return value;
}

}  // namespace

bool is_valid_name_part(std::string_view part) {
  if (part.empty() || part.size() > kMaxPartLength) return false;
  return std::all_of(part.begin(), part.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
}

std::string BoardName::segment() const {
  if (!is_valid_name_part(ns)) {
    throw std::invalid_argument("bad namespace '" + ns +
                                "': use letters, digits, '_' or '-' (at most 32)");
  }
  if (!is_valid_name_part(board)) {
    throw std::invalid_argument("bad board name '" + board +
                                "': use letters, digits, '_' or '-' (at most 32)");
  }
  if (team < 0 || team > 255 || player < 0 || player > 255) {
    throw std::invalid_argument("team and player must be in 0..255, got " +
                                std::to_string(team) + " and " + std::to_string(player));
  }
  return ns + "." + std::to_string(team) + "." + std::to_string(player) + "." + board;
}

std::optional<BoardName> BoardName::parse(std::string_view segment) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = segment.find('.', start);
    parts.push_back(segment.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  if (parts.size() != 4 || !is_valid_name_part(parts[0]) || !is_valid_name_part(parts[3])) {
    return std::nullopt;
  }
  const auto team = parse_number(parts[1]);
  const auto player = parse_number(parts[2]);
  if (!team || !player) return std::nullopt;
  return BoardName{std::string(parts[0]), *team, *player, std::string(parts[3])};
}

std::vector<BoardName> list_boards(std::string_view ns) {
  std::vector<BoardName> boards;
  std::error_code ec;
  for (const auto& file : std::filesystem::directory_iterator(kShmDirectory, ec)) {
    const auto name = BoardName::parse(file.path().filename().string());
    if (name && name->ns == ns) boards.push_back(*name);
  }
  std::sort(boards.begin(), boards.end(), [](const BoardName& a, const BoardName& b) {
    return std::tie(a.team, a.player, a.board) < std::tie(b.team, b.player, b.board);
  });
  return boards;
}

}  // namespace slat::shm

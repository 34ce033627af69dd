#include "common.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>

namespace slat::inspect {

shm::BoardReader open_board(const shm::BoardName& name) {
  try {
    return shm::BoardReader::open_any(name);
  } catch (const shm::BoardNotFound&) {
    throw NotFound("board " + name.segment() + " does not exist");
  }
}

shm::EntryDescription find_entry(const shm::BoardReader& reader, const std::string& entry) {
  auto entries = reader.entries();
  for (auto& d : entries) {
    if (d.name == entry) return d;
  }
  std::string known;
  for (const auto& d : entries) known += (known.empty() ? "" : ", ") + d.name;
  throw NotFound("board " + reader.name().segment() + " has no entry '" + entry +
                 "' (it has: " + known + ")");
}

std::optional<double> age_s(const shm::SampleInfo& info) {
  if (info.version == 0) return std::nullopt;
  return core::to_seconds(core::monotonic_ns() - info.written_ns);
}

Json age_json(const shm::SampleInfo& info) {
  const auto age = age_s(info);
  return age ? Json(*age) : Json(nullptr);
}

std::string writer_state(const shm::WriterStatus& status) {
  if (status.pid == 0) return "stopped";
  if (!status.alive) return "dead";
  return status.stale ? "stale" : "alive";
}

std::string format_seconds(std::optional<double> seconds) {
  if (!seconds) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", *seconds);
  return buf;
}

std::string hex64(std::uint64_t value) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(value));
  return buf;
}

void print_table(const std::vector<std::vector<std::string>>& rows, const std::string& indent) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()), 0);
    for (std::size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
  }
  for (const auto& row : rows) {
    std::string line = indent;
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(widths[i] - row[i].size() + 2, ' ');
    }
    std::cout << line << '\n';
  }
}

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }
}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a futex wait returns early on SIGINT
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() { return g_stop != 0; }

}  // namespace slat::inspect

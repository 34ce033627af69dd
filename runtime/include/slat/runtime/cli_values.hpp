#pragma once
// Command-line values the tools share: "x,y,heading" style number lists.
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace slat::runtime {

/// The comma-separated numbers of option `what`, between min and max of them;
/// anything else is a CLI::ValidationError that names the option and the text.
inline std::vector<double> parse_numbers(const std::string& text, std::size_t min, std::size_t max,
                                         const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  auto bad = [&] {
    return CLI::ValidationError(what, "expected " + std::to_string(min) + ".." + std::to_string(max) +
                                          " comma-separated numbers, got '" + text + "'");
  };
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    try {
      out.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      throw bad();
    }
    if (used != item.size()) throw bad();
  }
  if (out.size() < min || out.size() > max) throw bad();
  return out;
}

}  // namespace slat::runtime

#pragma once
// Where tests find the project's own files: the shipped config, read as the
// programs read it.
#include <filesystem>

namespace slat::test {

inline std::filesystem::path config_dir() { return std::filesystem::path(SLAT_SOURCE_DIR) / "config"; }

}  // namespace slat::test

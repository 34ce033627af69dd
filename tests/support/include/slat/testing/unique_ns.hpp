#pragma once
// A namespace of boards of its own for each test, so that tests running in
// parallel (ctest -j) never share a segment.
#include <unistd.h>

#include <atomic>
#include <string>

#include "slat/shm/naming.hpp"
#include "slat/shm/board.hpp"

namespace slat::test {

inline std::string unique_ns(const std::string& prefix = "t") {
  static std::atomic<int> counter{0};
  return prefix + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

/// Removes every board of a namespace when it goes out of scope.
class ScopedNamespace {
 public:
  explicit ScopedNamespace(std::string prefix = "t") : ns_(unique_ns(prefix)) {}
  ~ScopedNamespace() {
    for (const auto& b : shm::list_boards(ns_)) shm::remove_board(b);
  }
  ScopedNamespace(const ScopedNamespace&) = delete;
  ScopedNamespace& operator=(const ScopedNamespace&) = delete;
  const std::string& name() const { return ns_; }
  shm::BoardName board(const std::string& kind, int team = 1, int player = 1) const {
    return shm::BoardName{ns_, team, player, kind};
  }

 private:
  std::string ns_;
};

}  // namespace slat::test

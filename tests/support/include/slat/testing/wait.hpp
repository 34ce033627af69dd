#pragma once
// Waiting in process-level tests for something another process does: poll a
// condition with a generous deadline (a condition, never a timing assertion).
#include <chrono>
#include <functional>
#include <thread>

namespace slat::test {

inline bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

}  // namespace slat::test

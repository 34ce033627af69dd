#include "slat/net/transport.hpp"

namespace slat::net {

void IncomingQueue::push(Incoming item) {
  {
    std::lock_guard lock(mutex_);
    constexpr std::size_t kMaxQueued = 1024;  // a loop that stalls loses the oldest
    if (items_.size() >= kMaxQueued) items_.pop_front();
    items_.push_back(std::move(item));
  }
  ready_.notify_one();
}

void IncomingQueue::drain(std::vector<Incoming>& out) {
  std::lock_guard lock(mutex_);
  for (auto& item : items_) out.push_back(std::move(item));
  items_.clear();
}

bool IncomingQueue::wait(std::int64_t timeout_ns) {
  std::unique_lock lock(mutex_);
  return ready_.wait_for(lock, std::chrono::nanoseconds(timeout_ns), [&] { return !items_.empty(); });
}

}  // namespace slat::net

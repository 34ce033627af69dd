#include "slat/motion/lola_bridge.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>

namespace slat::motion::lola {

SafeSit::SafeSit(const KeyframeMotion& sit) : motion_(sit) {
  // The sit's poses, ending limp.
  motion_.name = "safe_sit";
  for (auto& k : motion_.keyframes) k.stiffness = std::min(k.stiffness, 0.5);
  Keyframe limp;
  limp.duration_s = 0.3;
  limp.stiffness = 0.0;
  motion_.keyframes.push_back(limp);
}

void SafeSit::start(const JointArray& from, double from_stiffness) {
  player_.start(motion_, from, from_stiffness);
}

void SafeSit::step(double dt_s, JointArray& joints, JointArray& stiffness) {
  player_.step(dt_s);
  joints = player_.joints();
  stiffness.fill(limp() ? 0.0 : player_.stiffness());
}

Bridge::Bridge(std::string socket_path, const KeyframeMotion& sit, int missed_cycles_for_safe_sit)
    : path_(std::move(socket_path)), missed_limit_(missed_cycles_for_safe_sit), safe_(sit) {
  thread_ = std::thread([this] { run(); });
}

Bridge::~Bridge() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::optional<Sensors> Bridge::wait_for_sensors(core::Nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  fresh_.wait_for(lock, std::chrono::nanoseconds(timeout), [&] { return sensors_.has_value(); });
  auto out = std::move(sensors_);
  sensors_.reset();
  return out;
}

void Bridge::set_targets(const JointArray& position, const JointArray& stiffness) {
  std::lock_guard lock(mutex_);
  targets_.position = position;
  targets_.stiffness = stiffness;
  have_targets_ = true;
  missed_ = 0;
  if (stats_.safe_sit) spdlog::warn("LoLA bridge: motion's cycle is back, safe sit ends");
  stats_.safe_sit = false;
}

BridgeStats Bridge::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void Bridge::run() {
  while (!stop_) {
    const int fd = connect_unix(path_);
    if (fd < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    {
      std::lock_guard lock(mutex_);
      stats_.connected = true;
    }
    spdlog::info("LoLA bridge: connected to {}", path_);
    serve(fd);
    ::close(fd);
    {
      std::lock_guard lock(mutex_);
      stats_.connected = false;
    }
    if (!stop_) spdlog::warn("LoLA bridge: {} closed, reconnecting", path_);
  }
}

Actuators Bridge::answer() {
  // Called with the lock held, once per sensor packet.
  ++missed_;
  if (!have_targets_) {
    // Nothing from the cycle yet: hold still, limp (the robot is not ours yet).
    Actuators a;
    if (sensors_) a.position = sensors_->position;
    return a;
  }
  if (missed_ > missed_limit_) {
    if (!stats_.safe_sit) {
      stats_.safe_sit = true;
      ++stats_.safe_sits;
      double stiffness = 0;
      for (double s : targets_.stiffness) stiffness = std::max(stiffness, s);
      safe_.start(targets_.position, stiffness);
      spdlog::error("LoLA bridge: motion's cycle missed {} packets: sitting down, then limp",
                    missed_limit_);
    }
    Actuators a = targets_;
    safe_.step(1.0 / kCycleHz, a.position, a.stiffness);
    return a;
  }
  return targets_;
}

void Bridge::serve(int fd) {
  PacketStream stream;
  char buffer[4096];
  while (!stop_) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready < 0) return;
    if (ready == 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) return;
    stream.feed(buffer, static_cast<std::size_t>(n));
    while (true) {
      bool garbage = false;
      const auto packet = stream.next(garbage);
      std::unique_lock lock(mutex_);
      if (garbage) {
        ++stats_.malformed;
        stats_.last_error = "bytes that are no msgpack";
      }
      if (!packet) break;
      auto parsed = parse_sensors(*packet);
      if (!parsed.value) {
        ++stats_.malformed;
        if (stats_.last_error != parsed.error) spdlog::warn("LoLA packet refused: {}", parsed.error);
        stats_.last_error = parsed.error;
        continue;
      }
      ++stats_.packets;
      stats_.last_packet_ns = core::monotonic_ns();
      sensors_ = std::move(parsed.value);
      const std::string reply = pack(answer());
      lock.unlock();
      fresh_.notify_one();
      if (::send(fd, reply.data(), reply.size(), MSG_NOSIGNAL) < 0) return;
    }
  }
}

}  // namespace slat::motion::lola

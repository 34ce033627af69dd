#pragma once
// The LoLA bridge: a thread of slat-motion that owns the LoLA socket. It
// answers every LoLA packet at once with the newest joint targets that
// motion's cycle handed over, so LoLA's 12 ms rhythm never depends on how
// long a cycle takes.
//
// Safety lives here, not in the cycle: when the cycle has handed over no
// new targets for `missed_cycles_for_safe_sit` packets (it hangs, threw, or
// is starved), the bridge itself sits the robot down (the sit keyframes,
// from the last targets) and then takes the stiffness to zero, as NaoTH's
// LoLA adaptor does when "the core is dead". So that this holds when the
// whole motion process dies too, the bridge runs on a NAO as a process of
// its own, slat-lola-bridge, and motion reaches it through its board
// (lola_board.hpp); `slat-motion --lola` keeps it in-process (tests, PCs).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "slat/core/time.hpp"
#include "slat/motion/keyframes.hpp"
#include "slat/motion/lola.hpp"

namespace slat::motion::lola {

/// What the bridge falls back to: the sit motion's poses from the last
/// targets, then limp.
class SafeSit {
 public:
  explicit SafeSit(const KeyframeMotion& sit);
  void start(const JointArray& from, double from_stiffness);
  /// One LoLA cycle; returns the joints and stiffness to send.
  void step(double dt_s, JointArray& joints, JointArray& stiffness);
  bool limp() const { return !player_.playing(); }

 private:
  KeyframeMotion motion_;
  KeyframePlayer player_;
};

struct BridgeStats {
  bool connected = false;
  std::uint64_t packets = 0;
  std::uint64_t malformed = 0;
  core::Nanoseconds last_packet_ns = 0;
  bool safe_sit = false;
  std::uint64_t safe_sits = 0;
  std::string last_error;
};

/// What motion's LoLA cycle needs of a bridge, in the process or beside it.
class Link {
 public:
  virtual ~Link() = default;
  /// Waits up to timeout for a sensor packet newer than the last one taken.
  virtual std::optional<Sensors> wait_for_sensors(core::Nanoseconds timeout) = 0;
  /// The cycle's answer: what to send from the next packet on.
  virtual void set_targets(const JointArray& position, const JointArray& stiffness) = 0;
  virtual BridgeStats stats() const = 0;
};

class Bridge final : public Link {
 public:
  Bridge(std::string socket_path, const KeyframeMotion& sit, int missed_cycles_for_safe_sit = 3);
  ~Bridge() override;
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  std::optional<Sensors> wait_for_sensors(core::Nanoseconds timeout) override;
  void set_targets(const JointArray& position, const JointArray& stiffness) override;
  BridgeStats stats() const override;

 private:
  void run();
  void serve(int fd);
  Actuators answer();

  std::string path_;
  int missed_limit_;
  SafeSit safe_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::condition_variable fresh_;
  std::optional<Sensors> sensors_;  // newest, not yet taken
  Actuators targets_;
  bool have_targets_ = false;
  int missed_ = 0;                  // packets since the last set_targets
  BridgeStats stats_;
  std::thread thread_;
};

}  // namespace slat::motion::lola

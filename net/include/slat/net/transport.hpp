#pragma once
// What carries team messages: Fast DDS, or the SPL-legal compact UDP mode.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include "slat/net/board.hpp"

namespace slat::net {

struct Received {
  TeamMeasurement message;
  std::int64_t receive_ns = 0;  // monotonic clock at arrival
};

/// Either a decoded message or the reason it could not be decoded.
struct Incoming {
  Received received;
  bool malformed = false;
};

/// A thread-safe queue from a transport's receive thread to the process loop.
class IncomingQueue {
 public:
  void push(Incoming item);
  /// Moves everything queued into `out` (appending).
  void drain(std::vector<Incoming>& out);
  /// Waits until something is queued or the timeout passed.
  bool wait(std::int64_t timeout_ns);

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Incoming> items_;
};

class TeamTransport {
 public:
  virtual ~TeamTransport() = default;
  /// Sends one message; false when it was not sent.
  virtual bool send(const TeamMeasurement& m) = 0;
  /// Moves what arrived since the last call into `out`.
  virtual void receive(std::vector<Incoming>& out) = 0;
  /// Waits for something to receive, at most timeout_ns.
  virtual bool wait(std::int64_t timeout_ns) = 0;
  /// Bytes the last sent message took on the wire (payload).
  virtual std::size_t last_message_bytes() const = 0;
  /// Measurements of the last sent message that did not fit its encoding.
  virtual std::uint32_t last_measurements_dropped() const { return 0; }
  /// Readers (own included) a message sent now reaches; none when the
  /// transport cannot tell (UDP broadcast).
  virtual std::optional<int> matched_readers() const { return std::nullopt; }
};

}  // namespace slat::net

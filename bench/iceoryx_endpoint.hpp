#pragma once
// iceoryx for bench_transport, in a translation unit of its own: iceoryx's
// headers trip -Wnull-dereference in their own inline code.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace slat::bench {

/// Registers this process with the running RouDi.
void iceoryx_init_runtime(const std::string& name);

/// One publisher and one subscriber of untyped chunks.
class IceoryxEndpoint {
 public:
  virtual ~IceoryxEndpoint() = default;
  /// Loans a chunk of n bytes, copies data into it and publishes it.
  virtual bool send(const void* data, std::size_t n) = 0;
  /// Waits up to timeout_ns for a chunk, copies its first n bytes to out and releases it.
  virtual bool take(void* out, std::size_t n, std::int64_t timeout_ns) = 0;
};

std::unique_ptr<IceoryxEndpoint> make_iceoryx_endpoint(const std::string& service,
                                                       const std::string& out_topic,
                                                       const std::string& in_topic);

}  // namespace slat::bench

#include "iceoryx_endpoint.hpp"

#include <cstdlib>
#include <cstring>

#include <iceoryx_hoofs/log/logmanager.hpp>
#include <iceoryx_posh/popo/untyped_publisher.hpp>
#include <iceoryx_posh/popo/untyped_subscriber.hpp>
#include <iceoryx_posh/popo/wait_set.hpp>
#include <iceoryx_posh/runtime/posh_runtime.hpp>

namespace slat::bench {

namespace {

iox::capro::IdString_t id(const std::string& s) {
  return iox::capro::IdString_t(iox::cxx::TruncateToCapacity, s.c_str());
}

iox::popo::SubscriberOptions subscriber_options() {
  iox::popo::SubscriberOptions o;
  o.queueCapacity = 1;  // keep last 1, as the board and DDS
  return o;
}

class Endpoint final : public IceoryxEndpoint {
 public:
  Endpoint(const std::string& service, const std::string& out_topic, const std::string& in_topic)
      : pub_({id(service), id("bench"), id(out_topic)}),
        sub_({id(service), id("bench"), id(in_topic)}, subscriber_options()) {
    waitset_.attachState(sub_, iox::popo::SubscriberState::HAS_DATA).or_else([](auto) {
      std::abort();
    });
  }
  ~Endpoint() override { waitset_.detachState(sub_, iox::popo::SubscriberState::HAS_DATA); }

  bool send(const void* data, std::size_t n) override {
    bool ok = false;
    pub_.loan(static_cast<std::uint32_t>(n)).and_then([&](void* chunk) {
      std::memcpy(chunk, data, n);
      pub_.publish(chunk);
      ok = true;
    });
    return ok;
  }

  bool take(void* out, std::size_t n, std::int64_t timeout_ns) override {
    for (int round = 0; round < 2; ++round) {
      auto taken = sub_.take();
      if (!taken.has_error()) {
        const void* chunk = taken.value();
        if (chunk == nullptr) return false;
        std::memcpy(out, chunk, n);
        sub_.release(chunk);
        return true;
      }
      if (round == 0)
        waitset_.timedWait(
            iox::units::Duration::fromNanoseconds(static_cast<unsigned long long>(timeout_ns)));
    }
    return false;
  }

 private:
  iox::popo::UntypedPublisher pub_;
  iox::popo::UntypedSubscriber sub_;
  iox::popo::WaitSet<> waitset_;
};

}  // namespace

void iceoryx_init_runtime(const std::string& name) {
  iox::log::LogManager::GetLogManager().SetDefaultLogLevel(iox::log::LogLevel::kWarn);
  iox::runtime::PoshRuntime::initRuntime(
      iox::RuntimeName_t(iox::cxx::TruncateToCapacity, name.c_str()));
}

std::unique_ptr<IceoryxEndpoint> make_iceoryx_endpoint(const std::string& service,
                                                       const std::string& out_topic,
                                                       const std::string& in_topic) {
  return std::make_unique<Endpoint>(service, out_topic, in_topic);
}

}  // namespace slat::bench

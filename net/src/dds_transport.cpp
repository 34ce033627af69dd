#include "slat/net/dds_transport.hpp"

#include <atomic>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "TeamMessagePubSubTypes.h"
#include "slat/core/time.hpp"
#include "slat/net/convert.hpp"

namespace slat::net {

namespace dds = eprosima::fastdds::dds;

std::string team_partition(const std::string& ns, int team) { return ns + ".team" + std::to_string(team); }

// DdsTransport::Impl holds it, so it is not in the anonymous namespace (a
// class of external linkage may not have members of internal-linkage types:
// -Wsubobject-linkage in the unity build).
namespace detail {

class ReaderListener : public dds::DataReaderListener {
 public:
  explicit ReaderListener(IncomingQueue& queue) : queue_(queue) {}
  void on_data_available(dds::DataReader* reader) override {
    idl::TeamMessage msg;
    dds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Incoming item;
      item.received.receive_ns = core::monotonic_ns();
      item.malformed = !from_idl(msg, item.received.message);
      queue_.push(std::move(item));
    }
  }
  void on_requested_deadline_missed(dds::DataReader*, const dds::RequestedDeadlineMissedStatus&) override {
    ++deadlines_missed;
  }
  std::atomic<std::uint64_t> deadlines_missed{0};

 private:
  IncomingQueue& queue_;
};

}  // namespace detail

using detail::ReaderListener;

namespace {

/// The builtin DDS-Security plugins with the team's files: PKI-DH
/// authentication against the team CA, access control by the CA-signed
/// governance and permissions, AES-GCM-GMAC encryption.
void add_security(const std::filesystem::path& dir, int player, dds::DomainParticipantQos& qos) {
  const auto file = [&](const std::string& name) {
    const auto path = std::filesystem::absolute(dir / name);
    if (!std::filesystem::exists(path)) {
      throw std::runtime_error("DDS-Security: " + path.string() + " not found (scripts/make-team-certs makes it)");
    }
    return "file://" + path.string();
  };
  const std::string robot = "robot" + std::to_string(player);
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca.pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(robot + ".pem"));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(robot + ".key"));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca.pem"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file("permissions.p7s"));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

void load_profiles(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw std::runtime_error("DDS profiles not found: " + file.string());
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file.string()) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load the DDS profiles " + file.string());
  }
}

}  // namespace

struct DdsTransport::Impl {
  IncomingQueue queue;
  ReaderListener listener{queue};
  dds::DomainParticipant* participant = nullptr;
  dds::TypeSupport type{new idl::TeamMessagePubSubType()};
  dds::DataWriter* writer = nullptr;
  dds::DataReader* reader = nullptr;

  void create(const DdsSettings& s) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(s.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS: no participant profile " + s.participant_profile);
    }
    if (!s.security_dir.empty()) add_security(s.security_dir, s.player, qos);
    participant = factory->create_participant(static_cast<dds::DomainId_t>(s.domain_id), qos);
    if (!participant) {
      throw std::runtime_error("Fast DDS: no participant for profile " + s.participant_profile +
                               (s.security_dir.empty() ? "" : " with the security files of " + s.security_dir.string()));
    }
    type.register_type(participant);
    auto* topic = participant->create_topic(kTeamTopic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::PublisherQos pub_qos;
    pub_qos.partition().push_back(team_partition(s.ns, s.team).c_str());
    dds::SubscriberQos sub_qos;
    sub_qos.partition().push_back(team_partition(s.ns, s.team).c_str());
    auto* publisher = participant->create_publisher(pub_qos);
    auto* subscriber = participant->create_subscriber(sub_qos);
    if (!topic || !publisher || !subscriber) throw std::runtime_error("Fast DDS: no topic or publisher");
    writer = publisher->create_datawriter_with_profile(topic, s.writer_profile);
    reader = subscriber->create_datareader_with_profile(topic, s.reader_profile, &listener);
    if (!writer || !reader) {
      throw std::runtime_error("Fast DDS: no writer/reader for profiles " + s.writer_profile + ", " +
                               s.reader_profile);
    }
  }

  ~Impl() {
    if (!participant) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

DdsTransport::DdsTransport(const DdsSettings& settings) : impl_(std::make_unique<Impl>()) {
  load_profiles(settings.profiles_file);
  impl_->create(settings);
}

DdsTransport::~DdsTransport() = default;

bool DdsTransport::send(const TeamMeasurement& m) {
  auto msg = to_idl(m);
  last_bytes_ = idl::TeamMessage::getCdrSerializedSize(msg) + 4;
  return impl_->writer->write(&msg);
}

void DdsTransport::receive(std::vector<Incoming>& out) { impl_->queue.drain(out); }

bool DdsTransport::wait(std::int64_t timeout_ns) { return impl_->queue.wait(timeout_ns); }

int DdsTransport::matched_writers() const {
  dds::SubscriptionMatchedStatus status;
  impl_->reader->get_subscription_matched_status(status);
  return status.current_count;
}

std::optional<int> DdsTransport::matched_readers() const {
  dds::PublicationMatchedStatus status;
  impl_->writer->get_publication_matched_status(status);
  return status.current_count;
}

std::uint64_t DdsTransport::deadlines_missed() const { return impl_->listener.deadlines_missed.load(); }

}  // namespace slat::net

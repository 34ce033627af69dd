#pragma once
// Team messages over Fast DDS: one participant per robot from the XML
// profiles in config/dds/, the topic "slat_team" in the partition of the
// team ("team<N>"), best effort, keep last.
#include <filesystem>
#include <memory>
#include <string>

#include "slat/net/transport.hpp"

namespace slat::net {

struct DdsSettings {
  std::filesystem::path profiles_file;  // Fast DDS XML profiles
  std::string participant_profile = "slat_multicast";
  std::string writer_profile = "slat_team_writer";
  std::string reader_profile = "slat_team_reader";
  int domain_id = 0;
  int team = 1;
  /// The board namespace: runs in other namespaces (parallel tests, two
  /// simulated teams on one host) never hear each other.
  std::string ns = "slat";
  std::string participant_name = "slat-net";
  /// DDS-Security (scripts/make-team-certs): empty for none; else the folder
  /// with ca.pem, robot<player>.pem/.key, governance.p7s and permissions.p7s.
  std::filesystem::path security_dir;
  int player = 1;
};

inline constexpr const char* kTeamTopic = "slat_team";
/// One partition per team and board namespace: "<ns>.team<N>".
std::string team_partition(const std::string& ns, int team);

class DdsTransport final : public TeamTransport {
 public:
  explicit DdsTransport(const DdsSettings& settings);
  ~DdsTransport() override;
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  bool send(const TeamMeasurement& m) override;
  void receive(std::vector<Incoming>& out) override;
  bool wait(std::int64_t timeout_ns) override;
  std::size_t last_message_bytes() const override { return last_bytes_; }
  /// Number of writers (own included) the reader matched.
  int matched_writers() const;
  std::optional<int> matched_readers() const override;
  std::uint64_t deadlines_missed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t last_bytes_ = 0;
};

}  // namespace slat::net

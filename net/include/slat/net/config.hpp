#pragma once
// config/team.yaml: how slat-net talks to its team and the GameController.
#include <filesystem>
#include <string>

#include "slat/core/config.hpp"

namespace slat::net {

enum class TransportKind { dds, spl };

struct NetConfig {
  int domain_id = 0;
  int players = 5;                  // teammates are players 1..players
  TransportKind transport = TransportKind::dds;
  double send_period_s = 0.4;       // expected period of keyframe messages
  double max_age_s = 2.0;           // older stamps are rejected
  double max_future_s = 0.2;        // stamps further ahead than this are rejected
  std::filesystem::path dds_profiles = "dds/profiles.xml";  // relative to the config dir
  std::string participant_profile = "slat_multicast";
  std::string writer_profile = "slat_team_writer";
  std::string reader_profile = "slat_team_reader";
  std::filesystem::path dds_security_dir;  // empty: no DDS-Security; relative to the config dir
  int gc_port = 3838;
  int gc_return_port = 3939;
  double gc_return_period_s = 1.0;
  int spl_port_base = 10000;
  std::string spl_address = "255.255.255.255";  // where compact messages go (broadcast)
  int spl_budget_reserve = 10;      // messages kept back from the GameController's budget
  double spl_half_duration_s = 600; // the second half the budget must last for while in the first
  double spl_burst = 3;             // keyframes that may go at once after a quiet spell
  bool spl_require_gamecontroller = false;  // without one: true holds every message, false sends all
};

/// Reads <config_dir>/team.yaml; throws core::ConfigError naming file and line.
NetConfig load_net_config(const std::filesystem::path& config_dir);
NetConfig parse_net_config(const core::ConfigNode& root);

}  // namespace slat::net

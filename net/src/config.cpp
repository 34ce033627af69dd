#include "slat/net/config.hpp"

namespace slat::net {

namespace {

TransportKind parse_transport(const core::ConfigNode& root) {
  const auto name = root.get<std::string>(
      "transport", "dds",
      core::satisfies<std::string>([](const std::string& s) { return s == "dds" || s == "spl"; },
                                   "'dds' or 'spl'"));
  return name == "spl" ? TransportKind::spl : TransportKind::dds;
}

void parse_dds(const core::ConfigNode& dds, NetConfig& c) {
  c.dds_profiles = dds.get<std::string>("profiles", c.dds_profiles.string());
  c.participant_profile = dds.get<std::string>("participant_profile", c.participant_profile);
  c.writer_profile = dds.get<std::string>("writer_profile", c.writer_profile);
  c.reader_profile = dds.get<std::string>("reader_profile", c.reader_profile);
  c.dds_security_dir = dds.get<std::string>("security_dir", c.dds_security_dir.string());
}

void parse_gamecontroller(const core::ConfigNode& gc, NetConfig& c) {
  c.gc_port = gc.get<int>("port", c.gc_port, core::in_closed(1, 65535));
  c.gc_return_port = gc.get<int>("return_port", c.gc_return_port, core::in_closed(1, 65535));
  c.gc_return_period_s = gc.get<double>("return_period_s", c.gc_return_period_s, core::in_closed(0.1, 10.0));
}

void parse_spl(const core::ConfigNode& spl, NetConfig& c) {
  c.spl_port_base = spl.get<int>("port_base", c.spl_port_base, core::in_closed(1024, 65000));
  c.spl_address = spl.get<std::string>("address", c.spl_address);
  c.spl_budget_reserve = spl.get<int>("budget_reserve", c.spl_budget_reserve, core::in_closed(0, 1200));
  c.spl_half_duration_s = spl.get<double>("half_duration_s", c.spl_half_duration_s, core::in_closed(1.0, 3600.0));
  c.spl_burst = spl.get<double>("burst", c.spl_burst, core::in_closed(1.0, 100.0));
  c.spl_require_gamecontroller = spl.get<bool>("require_gamecontroller", c.spl_require_gamecontroller);
}

}  // namespace

NetConfig parse_net_config(const core::ConfigNode& root) {
  NetConfig c;
  c.domain_id = root.get<int>("domain_id", c.domain_id, core::in_closed(0, 232));
  c.players = root.get<int>("players", c.players, core::in_closed(1, 7));
  c.transport = parse_transport(root);
  c.send_period_s = root.get<double>("send_period_s", c.send_period_s, core::in_closed(0.01, 10.0));
  c.max_age_s = root.get<double>("max_age_s", c.max_age_s, core::in_closed(0.01, 60.0));
  c.max_future_s = root.get<double>("max_future_s", c.max_future_s, core::in_closed(0.0, 10.0));
  if (const auto dds = root.optional_child("dds")) parse_dds(*dds, c);
  if (const auto gc = root.optional_child("gamecontroller")) parse_gamecontroller(*gc, c);
  if (const auto spl = root.optional_child("spl")) parse_spl(*spl, c);
  root.check_no_unknown_keys();
  return c;
}

NetConfig load_net_config(const std::filesystem::path& config_dir) {
  return parse_net_config(core::load_config(config_dir, "team.yaml"));
}

}  // namespace slat::net

# Team communication (slat-net). Team and player numbers come from --team and
# --player; the DDS profiles are in dds/.
domain_id: 0
players: 5               # teammates are players 1..players
transport: dds           # dds | spl (SPL-legal compact UDP messages)
send_period_s: 0.4       # expected period of keyframe messages
max_age_s: 2.0           # older stamps are rejected
max_future_s: 0.2        # stamps further ahead are rejected
dds:
  profiles: dds/profiles.xml
  participant_profile: slat_multicast   # slat_multicast_udp, slat_unicast, slat_discovery_client
  writer_profile: slat_team_writer
  reader_profile: slat_team_reader
  security_dir: ""       # DDS-Security files (scripts/make-team-certs DIR TEAM); "": off
gamecontroller:
  port: 3838
  return_port: 3939
  return_period_s: 1.0
spl:
  port_base: 10000       # compact messages on port_base + team
  address: 255.255.255.255
  budget_reserve: 10     # messages kept back from the GameController's budget
  half_duration_s: 600   # in the first half the budget must last for the second too
  burst: 3               # keyframes that may go at once after a quiet spell
  require_gamecontroller: false  # true: send nothing until the GameController states the budget

slat_test(test_net SOURCES test_net_unit.cpp test_gamecontroller.cpp test_compact.cpp DEPS slat::net)

# Real slat-net processes over real DDS.
slat_test(test_net_processes
  SOURCES test_net_processes.cpp
  DEPS slat::net
  LABELS process
  TIMEOUT 300)
add_dependencies(test_net_processes slat-net)

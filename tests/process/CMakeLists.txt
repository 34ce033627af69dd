# Process-level tests: they start the real programs.
add_executable(shm-probe shm_probe.cpp)
target_link_libraries(shm-probe PRIVATE slat::runtime)
slat_warnings(shm-probe)

slat_test(test_blackboard_processes
  SOURCES test_blackboard_processes.cpp
  DEPS slat::runtime
  LABELS process
  TIMEOUT 600)
add_dependencies(test_blackboard_processes shm-probe)

slat_test(test_team
  SOURCES test_team.cpp test_game.cpp
  DEPS slat::motion slat::net slat::behavior slat::sim slat::eval nlohmann_json::nlohmann_json
  LABELS process
  TIMEOUT 600)
add_dependencies(test_team slat-team slat-sim slat-motion slat-behavior slat-perception slat-net)

slat_test(test_lola_motion
  SOURCES test_lola_motion.cpp
  DEPS slat::motion slat::behavior nlohmann_json::nlohmann_json
  LABELS process
  TIMEOUT 300)
add_dependencies(test_lola_motion slat-motion slat-lola-emulator slat-lola-bridge slat-behavior)

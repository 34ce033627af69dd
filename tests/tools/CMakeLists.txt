# slat-inspect, run as a real program against boards this test writes.
slat_test(test_tools
  SOURCES test_inspect.cpp
  DEPS slat::shm nlohmann_json::nlohmann_json
  LABELS process)
add_dependencies(test_tools slat-inspect)

# slat-keyframe score, run as a real program on JSON files this test writes.
slat_test(test_keyframe_tool
  SOURCES test_keyframe_tool.cpp
  DEPS nlohmann_json::nlohmann_json
  LABELS process)
add_dependencies(test_keyframe_tool slat-keyframe)

# slat-eval: the trajectory metrics against hand-computed values, and the program.
slat_test(test_eval
  SOURCES test_eval.cpp
  DEPS slat::eval nlohmann_json::nlohmann_json
  LABELS process)
add_dependencies(test_eval slat-eval)

# scripts/deploy --dry-run with this build's binaries (a shell test: the script is one).
add_test(NAME Deploy.DryRunBuildsACompleteSelfContainedBundle
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_deploy.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(Deploy.DryRunBuildsACompleteSelfContainedBundle PROPERTIES LABELS process TIMEOUT 300)
# ctest does not build: the programs the bundle takes must exist when it runs.

# The keyframe experiments' event scores (a library of the tool's).
slat_test(test_event_scores
  SOURCES test_event_scores.cpp
  DEPS slat_keyframe_runs)

# Benchmarks: Google Benchmark programs, run together by bench/run-all.
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)

slat_executable(bench_transport
  SOURCES bench_transport.cpp
  DEPS slat::shm benchmark::benchmark fastrtps fastcdr)

# iceoryx (Debian's libiceoryx-posh-dev) is optional: its row appears when it is installed.
find_package(iceoryx_posh QUIET)
if(iceoryx_posh_FOUND)
  target_sources(bench_transport PRIVATE iceoryx_endpoint.cpp)
  target_link_libraries(bench_transport PRIVATE iceoryx_posh::iceoryx_posh)
  target_compile_definitions(bench_transport PRIVATE SLAT_BENCH_ICEORYX)
  message(STATUS "bench_transport: with iceoryx ${iceoryx_posh_VERSION}")
else()
  message(STATUS "bench_transport: without iceoryx (libiceoryx-posh-dev not found)")
endif()

# bench_render: one synthetic camera frame (sim/render).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE slat::sim_render benchmark::benchmark)
slat_warnings(bench_render)

# bench_preprocessing: image preprocessing per frame, stage by stage (perception/preprocessing).
add_executable(bench_preprocessing bench_preprocessing.cpp)
target_link_libraries(bench_preprocessing PRIVATE slat::perception_preprocessing slat::sim_render opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(bench_preprocessing PRIVATE SLAT_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
slat_warnings(bench_preprocessing)

# bench_detection: object detection per frame (perception/detection) on rendered
# frames, with truth candidates and, when built, the preprocessing's.
add_executable(bench_detection bench_detection.cpp ${PROJECT_SOURCE_DIR}/tests/perception/detection/harness.cpp)
target_link_libraries(bench_detection PRIVATE slat::perception_detection slat::sim_render benchmark::benchmark)
target_compile_definitions(bench_detection PRIVATE SLAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The harness finds the config as the tests do (header only).
target_include_directories(bench_detection PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/include)
if(TARGET slat::perception_preprocessing)
  target_link_libraries(bench_detection PRIVATE slat::perception_preprocessing)
  target_compile_definitions(bench_detection PRIVATE SLAT_BENCH_WITH_PREPROCESSING)
endif()
slat_warnings(bench_detection)

# bench_localization: MR-SLAT prediction and keyframe update (perception/localization)
# on the localization tests' synthetic world, with its growth in tracks and hypotheses.
add_executable(bench_localization bench_localization.cpp)
target_link_libraries(bench_localization PRIVATE slat::perception_localization slat::perception_team benchmark::benchmark)
slat_warnings(bench_localization)

# bench_net: team message bytes (DDS, SPL compact) and end to end through two slat-net processes.
slat_executable(bench_net SOURCES bench_net.cpp DEPS slat::net slat_test_support benchmark::benchmark)
target_include_directories(bench_net PRIVATE ${PROJECT_SOURCE_DIR}/tests/net)  # netns_lab.hpp
target_compile_definitions(bench_net PRIVATE SLAT_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# bench_keyframe: the keyframe gate against its ORB and histogram baselines on
# the same rendered frames (perception/keyframe).
add_executable(bench_keyframe bench_keyframe.cpp)
target_link_libraries(bench_keyframe PRIVATE slat::perception_keyframe slat::perception_preprocessing slat::sim_render
                      benchmark::benchmark)
target_compile_definitions(bench_keyframe PRIVATE SLAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
slat_warnings(bench_keyframe)

# bench_motion: leg IK, one walk cycle and LoLA packets (motion/), each with its baseline.
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE slat::motion slat::motion_lola benchmark::benchmark)
slat_warnings(bench_motion)

# bench_team_timing: motion's cycle jitter with the whole team running on this
# host against motion alone, and the time from a walk request to steps.
slat_executable(bench_team_timing SOURCES bench_team_timing.cpp
  DEPS slat::motion slat::behavior slat_test_support benchmark::benchmark)
target_compile_definitions(bench_team_timing PRIVATE SLAT_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_team_timing slat-motion slat-team slat-sim slat-perception slat-behavior slat-net)

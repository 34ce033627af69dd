# The motion board's types (and Action), for its readers without the walk engine.
slat_library(motion_types SOURCES src/board.cpp DEPS slat::core slat::shm slat::runtime)

slat_library(motion
  SOURCES src/walk.cpp src/joints.cpp src/leg_kinematics.cpp src/lipm_walk.cpp
    src/keyframes.cpp src/fall_detector.cpp src/engine.cpp
  DEPS slat::core slat::shm slat::runtime slat::motion_types)


# The LoLA bridge's protocol (msgpack over a Unix socket).
find_package(msgpack REQUIRED CONFIG)
slat_library(motion_lola
  SOURCES src/lola.cpp src/lola_bridge.cpp src/lola_board_link.cpp
  DEPS slat::motion msgpackc-cxx spdlog::spdlog Threads::Threads)

slat_executable(slat-motion SOURCES src/main.cpp DEPS slat::motion slat::motion_lola slat::runtime)
slat_executable(slat-lola-bridge SOURCES src/lola_bridge_main.cpp DEPS slat::motion slat::motion_lola slat::runtime)

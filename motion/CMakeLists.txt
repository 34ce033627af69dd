slat_library(motion
  SOURCES src/walk.cpp src/joints.cpp src/leg_kinematics.cpp src/lipm_walk.cpp
  DEPS slat::core slat::shm slat::runtime)

slat_executable(slat-motion SOURCES src/main.cpp DEPS slat::motion slat::runtime)

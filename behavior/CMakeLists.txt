slat_library(behavior
  SOURCES src/script.cpp src/scenario_role.cpp
  DEPS slat::core slat::motion)

slat_executable(slat-behavior SOURCES src/main.cpp DEPS slat::behavior slat::runtime slat::perception_representations)

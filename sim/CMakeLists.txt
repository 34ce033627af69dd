add_subdirectory(render)

slat_library(sim
  SOURCES src/scenario.cpp src/game_controller.cpp src/truth_board.cpp src/world.cpp src/run_output.cpp
  DEPS slat::core slat::shm slat::runtime slat::motion slat::behavior slat::sim_render slat::net_types)

slat_executable(slat-sim SOURCES src/main.cpp DEPS slat::sim slat::runtime slat::perception_representations slat::net_gamecontroller opencv_imgcodecs)

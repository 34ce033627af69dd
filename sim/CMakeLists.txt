add_subdirectory(render)

slat_library(sim
  SOURCES src/scenario.cpp src/game_controller.cpp src/truth_board.cpp src/world.cpp src/run_output.cpp
  DEPS slat::core slat::shm slat::runtime slat::motion slat::behavior slat::sim_render slat::net_types)

# The process: the world loop and its parts (world stepping, the cameras'
# hand-off, the referee's packets, lockstep, the run folder's record).
slat_executable(slat-sim
  SOURCES src/main.cpp src/simulation.cpp src/camera_feed.cpp src/game_controller_sender.cpp
          src/lockstep_driver.cpp src/robot_recorder.cpp src/robot_records.cpp
  DEPS slat::sim slat::runtime slat::perception_representations slat::net_gamecontroller opencv_imgcodecs)

slat_library(behavior
  SOURCES src/board.cpp src/script.cpp src/scenario_role.cpp src/game_situation.cpp src/team_view.cpp src/walk_to.cpp
          src/roles.cpp src/role_behaviors.cpp src/game_behavior.cpp
  DEPS slat::core slat::motion_types slat::net_types slat::perception_representations)

slat_executable(slat-behavior SOURCES src/main.cpp DEPS slat::behavior slat::runtime slat::perception_representations)

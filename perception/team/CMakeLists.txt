slat_library(perception_team
  SOURCES src/team_message.cpp
  DEPS slat::perception_representations slat::net_types slat::perception_localization)

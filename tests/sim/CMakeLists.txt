slat_test(test_sim_render
  SOURCES
    test_render.cpp
  DEPS slat::sim_render
  LABELS unit)

slat_test(test_sim_world
  SOURCES test_world.cpp
  DEPS slat::sim slat::perception_localization
  LABELS unit)

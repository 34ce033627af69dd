slat_test(test_motion_kinematics
  SOURCES test_leg_kinematics.cpp test_lipm_walk.cpp
  DEPS slat::motion)

slat_test(test_motion_engine
  SOURCES test_engine.cpp test_lola.cpp
  DEPS slat::motion slat::motion_lola)

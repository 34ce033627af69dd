slat_test(test_motion_kinematics
  SOURCES test_leg_kinematics.cpp test_lipm_walk.cpp
  DEPS slat::motion)

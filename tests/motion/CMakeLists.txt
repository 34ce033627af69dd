slat_test(test_motion_kinematics
  SOURCES test_leg_kinematics.cpp
  DEPS slat::motion)

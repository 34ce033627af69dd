slat_test(test_keyframe_gate SOURCES test_moving_objects.cpp test_stationary_objects.cpp test_gate.cpp
  DEPS slat::perception_keyframe)

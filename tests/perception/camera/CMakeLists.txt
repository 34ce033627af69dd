slat_test(test_perception_camera SOURCES test_camera_at_frame.cpp
  DEPS slat::perception_camera slat::perception_preprocessing)

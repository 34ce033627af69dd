# Object detection: unit tests and accuracy on rendered frames (sim/render).
slat_test(test_perception_detection
  SOURCES
    test_detection.cpp
    harness.cpp
  DEPS slat::perception_detection slat::sim_render opencv_imgcodecs
  LABELS unit
  TIMEOUT 600)

# End to end: the preprocessing's candidates from the rendered image (once
# perception/preprocessing is there).
if(TARGET slat::perception_preprocessing)
  slat_test(test_perception_detection_e2e
    SOURCES
      test_detection_e2e.cpp
      harness.cpp
    DEPS slat::perception_detection slat::perception_preprocessing slat::sim_render opencv_imgcodecs
    LABELS unit
    TIMEOUT 600)
endif()

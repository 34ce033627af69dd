find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
slat_test(test_perception_preprocessing
  SOURCES test_preprocessing.cpp test_preprocessing_renders.cpp test_preprocessing_real.cpp
  DEPS slat::perception_preprocessing slat::sim_render opencv_imgcodecs opencv_imgproc
  LABELS unit)
target_include_directories(test_perception_preprocessing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The tools' command lines (they start the real programs).
slat_test(test_perception_tools
  SOURCES test_tools.cpp
  DEPS slat::perception_preprocessing
  LABELS process
  TIMEOUT 120)
add_dependencies(test_perception_tools slat-colortable slat-perception-debug)

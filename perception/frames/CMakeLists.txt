find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
slat_library(perception_frames
  SOURCES src/camera_board_source.cpp src/image_folder_source.cpp src/v4l2_source.cpp
  DEPS slat::core slat::core_image slat::shm opencv_imgcodecs)

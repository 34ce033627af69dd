# Synthetic NAO camera images (YUYV) with their ground truth.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

slat_library(sim_render
  SOURCES
    src/renderer.cpp
  DEPS slat::core slat::core_image opencv_core opencv_imgproc)
target_include_directories(slat_sim_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# slat-render: one view to PNG (docs/renders/ is made with it).
slat_executable(slat-render
  SOURCES tools/slat_render.cpp
  DEPS slat::sim_render slat::runtime opencv_imgcodecs CLI11::CLI11)

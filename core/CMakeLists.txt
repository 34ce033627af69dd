slat_library(core
  SOURCES
    src/time.cpp
    src/logging.cpp
    src/config.cpp
    src/field.cpp
    src/camera.cpp
    src/nao_kinematics.cpp
  DEPS Eigen3::Eigen spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json)

# YUYV images and their OpenCV conversions: for the processes and tools that
# handle camera frames (motion and behavior do not link OpenCV).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(slat_core_image src/yuyv.cpp)
add_library(slat::core_image ALIAS slat_core_image)
target_link_libraries(slat_core_image PUBLIC slat_core opencv_core opencv_imgproc)
target_include_directories(slat_core_image SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
slat_warnings(slat_core_image)

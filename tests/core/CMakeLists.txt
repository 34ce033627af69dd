slat_test(test_core
  SOURCES
    test_geometry.cpp
    test_config.cpp
    test_field.cpp
    test_camera.cpp
  DEPS slat::core
  LABELS unit)

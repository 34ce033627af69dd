slat_test(test_perception_process
  SOURCES test_perception_process.cpp
  DEPS slat::perception_representations slat::runtime slat::eval nlohmann_json::nlohmann_json
  LABELS process
  TIMEOUT 300)
add_dependencies(test_perception_process slat-team slat-sim slat-motion slat-behavior slat-perception slat-net)

slat_test(test_localization_process
  SOURCES test_localization_process.cpp
  DEPS slat::eval slat::runtime nlohmann_json::nlohmann_json
  LABELS process
  TIMEOUT 400)
add_dependencies(test_localization_process slat-team slat-sim slat-motion slat-behavior slat-perception slat-net
                 slat-eval)

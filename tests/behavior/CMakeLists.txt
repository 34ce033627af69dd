slat_test(test_game_behavior
  SOURCES test_game_behavior.cpp
  DEPS slat::behavior
  LABELS unit)

slat_test(test_perception_team SOURCES test_team_message.cpp DEPS slat::perception_team)

slat_test(test_shm SOURCES test_schema.cpp test_board.cpp DEPS slat::shm)

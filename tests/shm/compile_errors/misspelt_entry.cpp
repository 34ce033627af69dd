// Must not compile: the board declares no entry "pont" (tests/shm/CMakeLists.txt).
#include "slat/shm/board_spec.hpp"
#include "../test_types.hpp"

using Board = slat::shm::BoardSpec<"spec", slat::shm::Latest<"point", slat::test::Point>>;

void write(slat::shm::Writer<Board>& board) { board.write<"pont">({1.0f, 2.0f}, 0); }

slat_test(test_shm SOURCES test_schema.cpp test_board.cpp test_board_spec.cpp DEPS slat::shm)

# Mistakes that must be compile errors, not string mismatches at run time:
# each snippet is compiled as the library's users are, and the test passes
# when the compiler stops with the library's own message.
function(slat_compile_error name source message)
  add_test(NAME ${name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
      -I${PROJECT_SOURCE_DIR}/core/include -I${PROJECT_SOURCE_DIR}/shm/include -I${CMAKE_CURRENT_SOURCE_DIR}
      -isystem /usr/include/eigen3 ${CMAKE_CURRENT_SOURCE_DIR}/compile_errors/${source})
  set_tests_properties(${name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${message}")
endfunction()
slat_compile_error(BoardSpec.MisspeltEntryIsACompileError misspelt_entry.cpp "declares no entry of that name")
slat_compile_error(Representation.MemberLeftOutOfTheListIsACompileError member_left_out.cpp
  "must name every member")

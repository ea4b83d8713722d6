# tests/worlds/maze_tests.cmake: the maze loader's tests (worlds/maze.*).
sbb_add_test(maze_tests SOURCES ${CMAKE_CURRENT_LIST_DIR}/maze_test.cpp LIBS sbb_worlds)

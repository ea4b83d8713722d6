# tests/worlds/truck_world_tests.cmake: the truck world loader's tests
# (included by tests/worlds/CMakeLists.txt).
sbb_add_test(truck_world_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/truck_world_test.cpp
  LIBS sbb_worlds)

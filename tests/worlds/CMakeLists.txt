# tests/worlds/: one test file per world loader; each loader's tests are
# declared in its own .cmake fragment beside this file.
include(${CMAKE_CURRENT_SOURCE_DIR}/maze_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/truck_world_tests.cmake OPTIONAL)

# tests/experiments: run files (runfile/) and the sbb program (cli/).
add_subdirectory(runfile)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

# worlds/: loading and validating world files (pinball mazes, truck worlds).
add_library(sbb_worlds
  world_error.h
  maze.cpp maze.h
  truck_world.cpp truck_world.h
)
sbb_target_defaults(sbb_worlds)
target_include_directories(sbb_worlds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_worlds PUBLIC sbb_base)

# physics/corridor/: a small built-in grid domain with a known optimum, for
# testing the learner without an engine. Used by tests and examples only.
add_library(sbb_corridor corridor_domain.cpp corridor_domain.h)
sbb_target_defaults(sbb_corridor)
target_include_directories(sbb_corridor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_corridor PUBLIC sbb_core)

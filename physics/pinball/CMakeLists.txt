# physics/pinball/: the pinball domain.
add_library(sbb_pinball pinball_domain.cpp)
sbb_target_defaults(sbb_pinball)
target_include_directories(sbb_pinball PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_pinball PUBLIC sbb_core sbb_worlds)

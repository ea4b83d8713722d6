# physics/truck/: the truck domain.
add_library(sbb_truck truck_domain.cpp)
sbb_target_defaults(sbb_truck)
target_include_directories(sbb_truck PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_truck PUBLIC sbb_core sbb_worlds)

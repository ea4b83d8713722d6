# physics/: one folder per task domain (the engine-backed plants and their
# adaptors), and the registry that names them. Only this folder includes
# Box2D or Bullet headers.
# The domains' shared cairo helpers (drawing.h).
add_library(sbb_drawing drawing.cpp drawing.h)
sbb_target_defaults(sbb_drawing)
target_include_directories(sbb_drawing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_drawing PUBLIC PkgConfig::CAIRO)

add_subdirectory(corridor)
add_subdirectory(pinball)
add_subdirectory(truck)

add_library(sbb_physics registry.cpp registry.h)
sbb_target_defaults(sbb_physics)
target_include_directories(sbb_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_physics PUBLIC sbb_core PRIVATE sbb_corridor sbb_pinball sbb_truck)

# physics/pinball/: the pinball domain: the reference plant (the original's
# dynamics), the Box2D plant, the task adaptor (Eq. 4.1, point routines),
# drawing with cairo, `sbb step`, and the registry entry.
add_library(sbb_pinball
  pinball_constants.h
  plant.cpp plant.h
  reference_plant.cpp reference_plant.h
  box2d_plant.cpp box2d_plant.h
  pinball_task.cpp pinball_task.h
  step_csv.cpp step_csv.h
  maze_drawing.cpp maze_drawing.h
  pinball_domain.cpp pinball_domain.h
)
sbb_target_defaults(sbb_pinball)
target_include_directories(sbb_pinball PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_pinball PUBLIC sbb_core sbb_worlds PRIVATE box2d::box2d sbb_drawing)

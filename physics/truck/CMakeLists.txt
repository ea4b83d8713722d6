# physics/truck/: the truck reversal domain (thesis 4.2, 5.3): the kinematic
# and dynamic (Bullet, double precision) plants, the adaptor task, drawing
# and the registry entry.
add_library(sbb_truck
  truck_constants.h
  truck_rules.h
  kinematic_plant.h
  truck_bullet.h
  truck_collision.cpp truck_collision.h
  dynamic_plant.cpp dynamic_plant.h
  truck_task.cpp truck_task.h
  truck_draw.cpp truck_draw.h
  truck_domain.cpp truck_domain.h
)
sbb_target_defaults(sbb_truck)
target_include_directories(sbb_truck PUBLIC ${PROJECT_SOURCE_DIR})
# Bullet's double build: its pkg-config flags define BT_USE_DOUBLE_PRECISION,
# which must reach every file that includes a Bullet header (all in here).
target_link_libraries(sbb_truck PUBLIC sbb_core sbb_worlds PRIVATE PkgConfig::BULLET64 sbb_drawing)

# tests/physics/truck: the truck domain's tests, one file per source file.
sbb_add_test(truck_kinematic_plant_test SOURCES kinematic_plant_test.cpp LIBS sbb_truck)
sbb_add_test(truck_rules_test SOURCES truck_rules_test.cpp LIBS sbb_truck)
sbb_add_test(truck_collision_test SOURCES truck_collision_test.cpp LIBS sbb_truck)
# The dynamic plant's test counts Bullet's allocations, so it sees Bullet's
# headers (and BT_USE_DOUBLE_PRECISION) too.
sbb_add_test(truck_dynamic_plant_test SOURCES dynamic_plant_test.cpp LIBS sbb_truck PkgConfig::BULLET64)
sbb_add_test(truck_task_test SOURCES truck_task_test.cpp LIBS sbb_truck)
sbb_add_test(truck_domain_test SOURCES truck_domain_test.cpp LIBS sbb_truck sbb_core)
sbb_add_test(truck_learning_test SOURCES truck_learning_test.cpp LIBS sbb_physics sbb_core)

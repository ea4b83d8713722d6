# tests/soak/: the physics soak (docs/reliability.md). The default suite runs
# it briefly (physics_soak_short, a few 10^4 steps per world and plant, so
# that it can fail); the full soak (10^7 pinball and kinematic steps, 10^6
# dynamic) is the program run by hand, or `ctest -L soak_long` when
# configured with -DSBB_SOAK_LONG=ON.
add_executable(physics_soak physics_soak.cpp)
sbb_target_defaults(physics_soak)
target_link_libraries(physics_soak PRIVATE sbb_pinball sbb_truck)
target_compile_definitions(physics_soak PRIVATE SBB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME physics_soak_short
         COMMAND physics_soak --pinball-steps 20000 --kinematic-steps 20000 --dynamic-steps 2000)
set_tests_properties(physics_soak_short PROPERTIES LABELS soak TIMEOUT 300)

option(SBB_SOAK_LONG "Register the full physics soak as a ctest (label soak_long)" OFF)
if(SBB_SOAK_LONG)
  add_test(NAME physics_soak_long COMMAND physics_soak)
  set_tests_properties(physics_soak_long PROPERTIES LABELS soak_long TIMEOUT 36000)
endif()

# baselines/: the thesis's baseline learners beside sbb/, each its own
# library consuming only the adaptor (sbb/environment.h): Sarsa(lambda)
# (baselines/sarsa/) and tree GP with ADFs (baselines/treegp/).
add_library(sbb_baselines policy.cpp policy.h)
sbb_target_defaults(sbb_baselines)
target_include_directories(sbb_baselines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_baselines PUBLIC sbb_core PRIVATE OpenMP::OpenMP_CXX)

add_subdirectory(sarsa)
add_subdirectory(treegp)
add_subdirectory(run)

# sbb/: the learner (programs, symbionts, hosts, points, selection, variation,
# hierarchy, the run schedule) and the contracts everything else builds on
# (the environment adaptor, the random generator, configuration reading).
add_library(sbb_core
  config.cpp config.h
  environment.h
  evaluate.cpp evaluate.h
  format.h
  params.cpp params.h
  policy.cpp policy.h
  population.cpp population.h
  program.cpp program.h
  rng.h
  run.cpp run.h
  selection.cpp selection.h
  variation.cpp variation.h
)
sbb_target_defaults(sbb_core)
target_include_directories(sbb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_core PUBLIC OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)

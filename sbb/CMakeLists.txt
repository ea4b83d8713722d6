# sbb/: the learner (programs, symbionts, hosts, points, selection, variation,
# hierarchy, the run schedule) and the contracts everything else builds on
# (the environment adaptor).
add_library(sbb_core
  bid_jit.cpp bid_jit.h
  environment.h
  estimate.cpp estimate.h
  evaluate.cpp evaluate.h
  params.cpp params.h
  policy.cpp policy.h
  population.cpp population.h
  program.cpp program.h
  run.cpp run.h
  run_config.cpp run_config.h
  selection.cpp selection.h
  variation.cpp variation.h
)
sbb_target_defaults(sbb_core)
target_include_directories(sbb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_core PUBLIC sbb_base OpenMP::OpenMP_CXX)

# Bids: no contraction of a*b+c into an FMA in the interpreter, the graph or
# the compiled code, so that every bid is the same IEEE operations in the
# same order everywhere (docs/learner.md, "Bids").
set_source_files_properties(program.cpp policy.cpp bid_jit.cpp PROPERTIES
                            COMPILE_OPTIONS "-ffp-contract=off")

# Compiled bids (sbb/bid_jit.h): x86-64 with xbyak, a header-only library
# (libxbyak-dev). Elsewhere, or with -DSBB_JIT=OFF, bids are interpreted.
if(SBB_JIT AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  find_package(xbyak CONFIG QUIET)
  if(xbyak_FOUND)
    target_link_libraries(sbb_core PRIVATE xbyak::xbyak)
    target_compile_definitions(sbb_core PRIVATE SBB_HAVE_JIT=1)
    set(SBB_JIT_BUILT ON PARENT_SCOPE)  # tests expect the JIT
    message(STATUS "sbb: compiled bids (xbyak ${xbyak_VERSION})")
  else()
    message(STATUS "sbb: xbyak not found, bids are interpreted")
  endif()
else()
  message(STATUS "sbb: bids are interpreted (SBB_JIT=${SBB_JIT}, ${CMAKE_SYSTEM_PROCESSOR})")
endif()

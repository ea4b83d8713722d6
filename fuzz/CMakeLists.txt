# fuzz/: libFuzzer targets, one per entry point that reads user input (maze
# files, truck worlds, experiment TOML with --set, run files, the action
# stream of `sbb step`). With -DSBB_FUZZ=ON (clang; the "fuzz" preset) they
# are libFuzzer programs, every target instrumented with ASan + UBSan; in
# other builds (tests on) each becomes NAME_replay, which runs the harness
# once on every file of its corpus (ctest -R fuzz_corpus, default suite).
# Seed corpora live in fuzz/corpus/TARGET/; docs/reliability.md says how to
# run them and what they found.
function(sbb_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SEED_SCRIPT;EXTRA" "SOURCES;LIBS" ${ARGN})
  if(NOT SBB_FUZZ)
    if(NOT ARG_SEED_SCRIPT)  # corpora made at run time are left to ctest -L fuzz
      add_executable(${name}_replay ${ARG_SOURCES} replay_main.cpp)
      sbb_target_defaults(${name}_replay)
      target_link_libraries(${name}_replay PRIVATE ${ARG_LIBS})
      target_compile_definitions(${name}_replay PRIVATE SBB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      add_test(NAME fuzz_corpus_${name}
               COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz_corpus TIMEOUT 300)
    endif()
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  sbb_target_defaults(${name})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE SBB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # `ctest -L fuzz`: each target for SBB_FUZZ_SECONDS on its seed corpus
  # (a copy, so that the repository's corpus is not rewritten).
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}>
                   -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name}
                   -DSECONDS=${SBB_FUZZ_SECONDS}
                   -DSEED_SCRIPT=${ARG_SEED_SCRIPT} -DSBB=$<TARGET_FILE:sbb>
                   "-DEXTRA=${ARG_EXTRA}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

set(SBB_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under ctest -L fuzz")

sbb_add_fuzzer(maze_fuzz SOURCES maze_fuzz.cpp LIBS sbb_worlds sbb_pinball)
sbb_add_fuzzer(truck_world_fuzz SOURCES truck_world_fuzz.cpp LIBS sbb_worlds sbb_physics)
sbb_add_fuzzer(config_fuzz SOURCES config_fuzz.cpp LIBS sbb_core sbb_physics)
# Run files are ~400 KB: -max_len keeps the seeds whole.
sbb_add_fuzzer(runfile_fuzz SOURCES runfile_fuzz.cpp LIBS sbb_runfile sbb_cli
  SEED_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/make_runfile_seeds.sh EXTRA -max_len=524288)
sbb_add_fuzzer(step_fuzz SOURCES step_fuzz.cpp LIBS sbb_physics)

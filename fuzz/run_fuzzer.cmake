# fuzz/run_fuzzer.cmake: runs one fuzz target for SECONDS on a copy of its
# seed corpus (cmake -DFUZZER=... -DCORPUS=... -DWORK=... -DSECONDS=...
# [-DSEED_SCRIPT=... -DSBB=...] [-DEXTRA=...] -P).
# Fails if the fuzzer reports a crash, leak, timeout or sanitizer error.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
file(GLOB seeds ${CORPUS}/*)
if(seeds)
  file(COPY ${seeds} DESTINATION ${WORK}/corpus)
endif()
# Seeds made at run time (runfile_fuzz: real run files, too big to store).
if(SEED_SCRIPT)
  execute_process(COMMAND bash ${SEED_SCRIPT} ${SBB} ${WORK}/corpus OUTPUT_QUIET
                  RESULT_VARIABLE seeded)
  if(NOT seeded EQUAL 0)
    message(FATAL_ERROR "${SEED_SCRIPT} failed (exit ${seeded})")
  endif()
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/lsan.supp
          ${FUZZER} -max_total_time=${SECONDS} -timeout=60 -rss_limit_mb=2048 ${EXTRA}
          -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/ ${WORK}/corpus
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (exit ${rc}); the input is in ${WORK}/artifacts/")
endif()

# tests/experiments/scripts/: the analysis scripts (experiments/scripts/),
# run with Debian's python3 on batches the tests make with the built `sbb`.
# One entry per test class, so that ctest -j runs them side by side.
foreach(suite ReportTest RecordsTest BaselinesTest TransferTest ClaimsTest)
  add_test(NAME report_test.${suite}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py
            --sbb $<TARGET_FILE:sbb> --source ${PROJECT_SOURCE_DIR} ${suite})
  set_tests_properties(report_test.${suite} PROPERTIES TIMEOUT 600 ENVIRONMENT "MPLBACKEND=Agg")
endforeach()

# experiments/scripts/plot_run.py: its figures' content on tiny pinball and truck runs.
add_test(NAME plot_run_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_test.py
          --sbb $<TARGET_FILE:sbb> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_run_test PROPERTIES TIMEOUT 300 ENVIRONMENT "MPLBACKEND=Agg")

# The experiment files (experiments/pinball/, experiments/truck/): the
# thesis's plant and logging, and every family file against its twin.
add_test(NAME experiment_files_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiment_files_test.py
          --sbb $<TARGET_FILE:sbb> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(experiment_files_test PROPERTIES TIMEOUT 300)

# tests/runfile: run files, episode logs, checkpoints and interruption, the
# records, the Minari export; the layout read back with h5py
# (experiments/scripts/check_layout.py). The evaluate and replay commands'
# tests are experiments/cli's (tests/experiments/cli/).

# The child process the SIGKILL test kills and restarts.
add_executable(runfile_worker runfile_worker.cpp)
sbb_target_defaults(runfile_worker)
target_link_libraries(runfile_worker PRIVATE run_support)

sbb_add_test(runfile_tests
  SOURCES
    episode_log_test.cpp
    headers_test.cpp
    layout_test.cpp
    minari_test.cpp
    recorder_test.cpp
    recording_class_test.cpp
    records_test.cpp
    run_file_test.cpp
    state_io_test.cpp
    summary_test.cpp
    write_log_test.cpp
  LIBS run_support)
target_compile_definitions(runfile_tests PRIVATE RUNFILE_WORKER="$<TARGET_FILE:runfile_worker>")
add_dependencies(runfile_tests runfile_worker)

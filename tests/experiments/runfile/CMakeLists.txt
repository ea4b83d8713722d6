# tests/experiments/runfile: run files, episode logs, checkpoints and
# interruption, replay, evaluate and the Minari export; the layout read back
# with h5py (experiments/scripts/check_layout.py).
add_library(runfile_test_support STATIC test_support.cpp test_support.h)
sbb_target_defaults(runfile_test_support)
target_link_libraries(runfile_test_support PUBLIC sbb_runfile GTest::gtest)

# The child process the SIGKILL test kills and restarts.
add_executable(runfile_worker runfile_worker.cpp)
sbb_target_defaults(runfile_worker)
target_link_libraries(runfile_worker PRIVATE runfile_test_support)

sbb_add_test(runfile_tests
  SOURCES
    commands_test.cpp
    episode_log_test.cpp
    layout_test.cpp
    minari_test.cpp
    recorder_test.cpp
    recording_class_test.cpp
    records_test.cpp
    run_file_test.cpp
    state_io_test.cpp
    video_test.cpp
    write_log_test.cpp
  LIBS runfile_test_support)
target_compile_definitions(runfile_tests PRIVATE RUNFILE_WORKER="$<TARGET_FILE:runfile_worker>")
add_dependencies(runfile_tests runfile_worker)

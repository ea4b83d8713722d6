# experiments/runfile/: run files (HDF5): the run file itself, episode logs,
# checkpoints, and the evaluate, replay and export commands over them.
# docs/hdf5-layout.md documents the layout.
add_library(sbb_runfile
  commands.cpp commands.h
  end_of_run.h
  episode_log.cpp episode_log.h
  h5.cpp h5.h
  layout.h
  minari.cpp minari.h
  recorder.cpp recorder.h
  records.cpp records.h
  run_file.cpp run_file.h
  run_setup.cpp run_setup.h
  state_io.cpp state_io.h
  table.cpp table.h
  video.cpp video.h
  write_log.cpp write_log.h
)
sbb_target_defaults(sbb_runfile)
target_include_directories(sbb_runfile PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(sbb_runfile SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(sbb_runfile PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(sbb_runfile
  PUBLIC sbb_core sbb_physics ${HDF5_LIBRARIES}
  PRIVATE sbb_drawing)

if(SBB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

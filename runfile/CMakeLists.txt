# runfile/: the storage layer: run files (HDF5) of SBB and of the baselines,
# episode logs, checkpoints, the recorder and the Minari export. It includes
# neither physics/ nor experiments/ (docs/design.md, "Arrows"); what needs the
# domain registry (rebuilding a run, evaluate, replay) is experiments/cli/'s.
# docs/hdf5-layout.md documents the layout.
add_library(sbb_runfile
  baseline_file.cpp baseline_file.h
  end_of_run.h
  episode_log.cpp episode_log.h
  attributes.h
  h5.cpp h5.h h5_id.h
  layout.h
  minari.cpp minari.h
  recorder.cpp recorder.h
  recording_class.h
  records.cpp records.h
  run_file.cpp run_file.h
  state_io.cpp state_io.h
  summary.cpp summary.h
  table.cpp table.h
  write_log.cpp write_log.h
)
sbb_target_defaults(sbb_runfile)
target_include_directories(sbb_runfile PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(sbb_runfile SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(sbb_runfile PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(sbb_runfile PUBLIC sbb_base sbb_core sbb_baselines ${HDF5_LIBRARIES})

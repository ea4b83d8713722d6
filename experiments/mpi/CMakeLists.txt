# experiments/mpi/: everything of the project that speaks MPI (sbb/ and
# experiments/batch/ do not): the session, the batch's transport over ranks,
# and the distributed evaluation of one trial's episodes.
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(sbb_mpi
  batch_transport.cpp batch_transport.h
  evaluation.cpp evaluation.h
  session.cpp session.h
)
sbb_target_defaults(sbb_mpi)
target_include_directories(sbb_mpi PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbb_mpi PUBLIC sbb_core sbb_batch MPI::MPI_CXX)

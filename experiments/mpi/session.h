// experiments/mpi/session.h: MPI for the `sbb` program, only when an MPI
// launcher started it (mpirun, srun). Without one, `sbb` never initialises
// MPI and runs as one process, exactly as a build without MPI would. With
// one, the session initialises MPI (threads: funneled, only the main thread
// calls MPI), duplicates MPI_COMM_WORLD into the program's communicator and
// sets MPI_ERRORS_RETURN on it, so that a failed call (a rank that died)
// comes back as an error the program reports, not as MPI's silent abort.
#pragma once

#include <mpi.h>

#include <string>

namespace mpi {

// True if an MPI launcher started this process (OpenMPI's mpirun, PMIx or
// PMI, as srun sets them).
bool launched_by_mpi();

class Session {
 public:
  // Initialises MPI if launched_by_mpi(); otherwise does nothing.
  Session(int* argc, char*** argv);
  ~Session();  // MPI_Finalize (if initialised)
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
  MPI_Comm comm_ = MPI_COMM_NULL;
};

// Throws std::runtime_error("what: MPI's message") unless `code` is MPI_SUCCESS.
void check(int code, const std::string& what);

}  // namespace mpi

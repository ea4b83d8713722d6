// experiments/batch/coordinator.h: the coordinator of `sbb batch` (rank 0 of
// an MPI batch, or the whole batch alone). It refuses bad input before
// anything in DIR is touched, plans every trial from its run file (not
// trusting the manifest: trial_check.h), runs the trials, longest expected
// first, here (local_runner.h) and on the other ranks, alone writes
// DIR/batch.toml, and prints the progress line and the summary.
#pragma once

#include <iosfwd>

#include "experiments/batch/batch.h"
#include "experiments/batch/transport.h"

namespace batch {

// The batch of `options`, with `transport` (nullptr: alone) to the other
// ranks. Throws std::runtime_error on bad input; returns the exit code of
// batch_command().
int coordinate(const BatchOptions& options, Transport* transport, std::ostream& out,
               std::ostream& err);

}  // namespace batch

// experiments/batch/batch.h: `sbb batch`, many trials of one or more
// experiments, every (config, seed) pair one trial, resumable. Each trial is a
// child process, `sbb run --config FILE --seed S ...` (or `sbb run --resume`),
// so a trial gives exactly what `sbb run` gives, a crashing trial takes only
// itself down, and a batch killed with SIGKILL takes its trials with it (they
// die with their parent) and leaves their run files at their last checkpoint.
// The batch keeps DIR/batch.toml (manifest.h) and each trial's output in
// DIR/logs/. docs/batch.md is the user's guide.
//
// Over MPI (experiments/mpi/), rank 0 coordinates: it checks the batch, hands
// trials out as ranks come free (longest expected first) and alone writes the
// manifest; every rank, rank 0 included, runs its trials as child processes.
//
// The parts: coordinator.h (checking, planning, handing out), local_runner.h
// (trials as child processes, the messages between ranks), trial_check.h
// (what a trial's run file holds), manifest.h (DIR/batch.toml).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "experiments/batch/manifest.h"
#include "experiments/batch/transport.h"

namespace batch {

struct BatchOptions {
  std::vector<std::string> configs;  // --config FILE (repeatable)
  std::string seeds;                 // --seeds "1-60", "1,3,9", "5"
  std::string dir;                   // --dir DIR
  int jobs = -1;                     // --jobs N trials at once per process (-1: the default)
  int threads = -1;                  // --threads per trial (-1: cores / jobs)
  std::vector<std::string> sets;     // --set KEY=VALUE
  int64_t generations = -1;          // --generations N cap (-1: none)
  bool dry_run = false;              // print the plan, touch nothing
  bool quiet = false;                // no progress line
  std::string command;               // the command line, for the manifest
  std::string program;               // the sbb executable the trials run
};

// The default --jobs on this machine: one trial per core, one thread each
// (measured in docs/performance.md, "Batches").
int default_jobs();

// `sbb batch`. Without a transport (or with one of size 1) the batch runs in
// this process's children; with one it is rank 0 of an MPI batch and the
// other ranks run batch_worker(). Refuses bad input (std::runtime_error)
// before anything in DIR is touched. Returns the exit code: 0 all trials
// done, 1 some failed, 130 interrupted.
int batch_command(const BatchOptions& options, Transport* transport, std::ostream& out,
                  std::ostream& err);

// Ranks > 0 of an MPI batch: run what rank 0 assigns, `jobs` at a time
// (-1: the default), until rank 0 says finish. Returns the exit code.
int batch_worker(Transport& transport, int jobs, std::ostream& err);

// `sbb batch --status DIR [--json]`.
int status_command(const std::string& dir, bool json, std::ostream& out);

}  // namespace batch

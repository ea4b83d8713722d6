// experiments/batch/trial_check.h: the batch's check of a trial's run file.
// A batch trusts the files, not its manifest: before it plans a trial it reads
// the trial's run file (SBB's or a baseline learner's), and when a trial's
// process ends it reads the file again for the champion's results.
#pragma once

#include <cstdint>
#include <string>

#include "experiments/batch/manifest.h"

namespace batch {

// What a run file holds, as the batch checks it (not trusting the manifest).
struct FileCheck {
  enum class Kind {
    missing,     // no file: the trial starts afresh
    damaged,     // not a readable run file: it is removed and the trial restarts
    incomplete,  // readable, not finished: the trial resumes from its checkpoint
    complete,    // finished, champion readable: the trial is done
    foreign,     // a run file of another configuration or seed: left alone, the trial fails
  };
  Kind kind = Kind::missing;
  std::string message;        // what was wrong (damaged, foreign)
  int64_t generations = 0;    // generations done (at the checkpoint, for incomplete)
  Trial results;              // champion results (complete)
};
// Checks `path` as the run file of config `name`, seed `seed`. When
// `effective` is given, the file's configuration must equal it (keys a batch
// sets per trial aside).
FileCheck check_run_file(const std::string& path, const std::string& name, uint64_t seed,
                         const std::string& effective);

// Waits (up to `seconds`) until no process holds the run file's writer lock:
// a trial of a batch that was just killed may still be exiting.
void wait_for_writer(const std::string& path, double seconds);

}  // namespace batch

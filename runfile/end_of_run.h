// runfile/end_of_run.h: how finish_run (recorder.h) tells its
// progress: the steps of the end-of-run work, each with the episodes it
// plays. A header of its own, without HDF5, for the CLI's progress printer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace runfile {

// One step of the end-of-run work: what it does and how many episodes it
// plays (0: none, e.g. writing the file).
struct EndOfRunStep {
  std::string what;
  int64_t episodes = 0;
};

// Told before each step starts: the whole plan and the index of the step
// about to start (plan.size() once the work is done).
using EndOfRunProgress = std::function<void(const std::vector<EndOfRunStep>& plan, size_t next)>;

}  // namespace runfile

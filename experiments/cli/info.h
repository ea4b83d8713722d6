// experiments/cli/info.h: `sbb info RUN.h5`, a one-screen summary of a run
// file: what ran (experiment, domain, world, seed, phases), how far it got
// (generations, checkpoint), the champion and its results, what is logged,
// and the file's size. Uses only the run-file library's public API. A
// baseline learner's run file is printed by baselines::info_command (what
// both kinds say about their trial alike is runfile::summarize's).
#pragma once

#include <iosfwd>
#include <string>

namespace cli {

// Prints the summary of run file `path` (SBB's or a baseline's) to `out`. Returns the exit code
// (0); throws std::runtime_error if the file cannot be read as a run file.
int info_command(const std::string& path, std::ostream& out);

}  // namespace cli

// experiments/cli/evaluate_points.h: `sbb evaluate RUN.h5 --points FILE.csv`
// (the user's own points) and `--points N [--seed S]` (N fresh points), the
// run's validation and test sets being runfile::evaluate_command's. Uses the
// run-file library's public API only.
//
// Fresh points are the one place that makes new valid starts for a stored
// run: the domain's evaluation-set routine (Task::evaluation_set, with the
// rules of the thesis's validation and test sets, e.g. the truck's
// straight-line rule) under another seed. The analyses (transfer to new
// starts) are to call fresh_points too.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "experiments/runfile/commands.h"
#include "sbb/environment.h"

namespace cli {

// N valid starts drawn by the domain's evaluation-set routine from `seed`
// (ids 0..n-1). The same (task, n, seed) give the same points; seed S is
// the run's own test set only if S is its [evaluation] seed.
std::vector<sbb::Point> fresh_points(const sbb::Task& task, int n, uint64_t seed);

// Points from a CSV file: a header naming the task's point values
// (Task::point_names(), any order, an optional `point` id column first and
// other columns ignored), then one point a line ('#' lines are comments).
// Missing values are 0. Errors name FILE:LINE.
std::vector<sbb::Point> read_points_csv(const std::string& path, const sbb::Task& task);

// True if `points` names a count or a file rather than a stored set.
bool custom_points(const std::string& points);

// Evaluates the host of `o` (default: the champion) on the points of
// `o.points` (a count, with `seed`, or a CSV file) and prints the rows and
// the summary of runfile::evaluate_command. Returns the exit code.
int evaluate_points_command(const runfile::EvaluateOptions& o, uint64_t seed, std::ostream& out,
                            std::ostream& err);

}  // namespace cli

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

#include "experiments/cli/commands.h"
#include "sbb/environment.h"

namespace cli {

// N valid starts drawn by the domain's evaluation-set routine from `seed`
// (ids 0..n-1). The same (task, n, seed) give the same points; seed S is
// the run's own test set only if S is its [evaluation] seed.
std::vector<sbb::Point> fresh_points(const sbb::Task& task, int n, uint64_t seed);

// The most fresh points --points N makes.
inline constexpr int64_t kMaxFreshPoints = 10000000;

// Points from a CSV file: a header naming every one of the task's point
// values once (Task::point_names(), any order), optionally a `point` id
// column, and sbb evaluate's own result columns (solved, G, steps,
// raw_return, reason: ignored, so its output rows can be given back); then
// one point a line, a value in every column ('#' lines are comments). Every
// value must be a finite number and every point a valid evaluation start of
// the task (Task::carry_evaluation_point's rule; the point is kept as
// given). Errors name FILE:LINE, and the column by number and name.
std::vector<sbb::Point> read_points_csv(const std::string& path, const sbb::Task& task);

// The points of `--points N` (N fresh starts from `seed`) or `--points
// FILE.csv`, made from the task the run is rebuilt into; for SBB run files
// (runfile::evaluate_command) and the baselines' alike.
runfile::PointSource point_source(const std::string& points, uint64_t seed);

// The one point of `--start V1,V2[,...]`: the task's point values in
// Task::point_names() order; values left out take the domain's rule for an
// evaluation start (Task::carry_evaluation_point: pinball's exit is the
// maze's exit), or 0. Refused, naming the value, if a value is not a finite
// number or the start is not a valid one.
runfile::PointSource start_point_source(const std::string& start);

// True if `points` names a count or a file rather than a stored set.
bool custom_points(const std::string& points);

// Evaluates the host of `o` (default: the champion) on the points of
// `o.points` (a count, with `seed`, or a CSV file) and prints the rows and
// the summary of runfile::evaluate_command. Returns the exit code.
int evaluate_points_command(const runfile::EvaluateOptions& o, uint64_t seed, std::ostream& out,
                            std::ostream& err);

}  // namespace cli

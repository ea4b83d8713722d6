// baselines/treegp/treegp.h: generational tree GP with ADFs for the truck
// (thesis Appendix A, after Koza 1992's truck backer-upper), consuming only
// the adaptor (sbb/environment.h) and its continuous action: the program's
// value, saturated to [-1, 1], is the steering angle in radians.
//
//   TreeGpParams p = ...;                      // read_treegp_params (experiments/cli)
//   TreeGpResult r = evolve(task, p, threads); // deterministic for a seed, any threads
//
// Fitness (A.0.1): standardized fitness s = the sum over the fitness cases of
// x^2 + y^2 + theta_s^2 + 1 at the end of each case (lower is better);
// adjusted fitness 1 / (1 + s) (Koza). 120 cases drawn by the task's point
// routine; every generation `pgap` of them, drawn uniformly, are replaced by
// new draws. docs/baselines.md states every choice.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "baselines/policy.h"
#include "baselines/treegp/tree.h"
#include "sbb/environment.h"

namespace baselines::treegp {

enum class Selection {
  koza,          // fitness-proportionate; with greedy over-selection when the
                 // population is >= 1000 (Koza 1992, 6.9: 80 % of draws from
                 // the best 320 individuals, 20 % from the rest)
  proportionate, // fitness-proportionate on adjusted fitness
  tournament,    // tournament of `tournament_size`
};

struct TreeGpParams {
  int population = 2000;        // thesis A.0.1
  int generations = 75;         // thesis A.0.1, generation 0 included
  double crossover = 0.9;       // fraction of each new generation made by crossover
                                // (the rest by reproduction; no mutation)
  double internal = 0.9;        // crossover point on a function (Koza)
  int adfs = 0;                 // 0..4 ADFs of 2 arguments
  int init_min_depth = 2;       // ramped half-and-half depths (Koza: 2..6)
  int init_max_depth = 6;
  int max_depth = 17;           // deepest offspring (Koza)
  Selection selection = Selection::koza;
  int tournament_size = 7;
  int cases = 120;              // fitness cases (Psize)
  int pgap = 20;                // replaced every generation (Pgap, Table 4.2)
  int point_routine = 0;        // the task's routine for fitness cases
  double saturation = 1.0;      // |steering| <= this, rad (thesis A.0.1)
  // The ephemeral random constant R among the terminals (Koza's truck);
  // off, the default, is the thesis's terminal set T = (x, y, theta_c,
  // theta_s) of A.0.1.
  bool ephemeral_constant = false;
  // Added to a case's error when it ends by a jackknife (ours; 0, the
  // default, is the thesis's fitness taken literally, under which stopping
  // at once by a jackknife scores about the start's squared distance).
  double jackknife_error = 0.0;
  int champion_candidates = 0;  // final individuals (best training fitness
                                // first) played on the test set (0: all)
  uint64_t seed = 1;
};

// Throws std::invalid_argument naming the first parameter out of range, or
// if the task has no continuous action or fewer than 4 state variables.
void check_params(const TreeGpParams& p, const sbb::Task& task);

// The error of one fitness case: x^2 + y^2 + theta_s^2 + 1 on the final
// observation (variables 0, 1, 3; theta_s as the observation gives it).
double case_error(std::span<const double> final_observation);

// The program as a policy: steering = clamp(value, -saturation, saturation),
// 0 when the value is not a number.
class TreePolicy final : public Policy {
 public:
  TreePolicy(Program program, double saturation)
      : program_(std::move(program)), saturation_(saturation) {}
  std::unique_ptr<Actor> actor() const override;
  std::string describe() const override { return to_string(program_); }
  const Program& program() const { return program_; }
  double steering(std::span<const double> obs) const;

 private:
  Program program_;
  double saturation_;
};

// One generation's figures (the training curve, thesis Figure A.2).
struct GenerationFigures {
  int64_t generation = 0;
  double best_adjusted = 0.0;    // 1 / (1 + s) of the best individual
  double median_adjusted = 0.0;  // median over the population
  double best_standardized = 0.0;
  double mean_size = 0.0;        // nodes per individual, all branches
  int64_t steps = 0;             // plant steps this generation
  double seconds = 0.0;
};

struct TreeGpResult {
  std::vector<GenerationFigures> curve;
  std::vector<Program> final_population;
  std::vector<double> final_standardized;  // per individual, on the last cases
};

using TreeGpProgress = std::function<bool(const GenerationFigures&)>;

// Everything evolution needs to continue bit for bit after `generations`
// generations (a checkpoint, baselines/run): the population and its
// fitness on the current cases, the cases, both generators, the curve.
struct TreeGpState {
  int generations = 0;                 // generations completed (>= 1)
  std::vector<Program> population;
  std::vector<double> standardized;    // per individual, on `cases`
  std::vector<sbb::Point> cases;
  int64_t next_case = 0;               // id of the next case drawn
  uint64_t case_rng_state = 0, case_rng_increment = 0;
  uint64_t rng_state = 0, rng_increment = 0;  // creation, selection, crossover
  std::vector<GenerationFigures> curve;
};
using TreeGpCheckpoint = std::function<void(const TreeGpState&)>;

// Runs the generations. Fitness evaluation is parallel over individuals on
// `threads` threads (<= 0: all cores), results in their slots; all
// randomness is drawn on the calling thread, so the result is the same for
// any thread count. With `from`, continues that state (of the same
// parameters); `checkpoint` is called after every generation but the last.
// A run continued from a checkpoint ends exactly as the uninterrupted run
// (but for the curve's `seconds`).
TreeGpResult evolve(const sbb::Task& task, const TreeGpParams& params, int threads,
                    const TreeGpProgress& progress = {}, const TreeGpState* from = nullptr,
                    const TreeGpCheckpoint& checkpoint = {});

// Standardized fitness of every program on `cases` (parallel, into slots).
// `jackknife_error` is added for every case ending by the task's
// "jackknife" end reason (if it has one).
std::vector<double> fitness(const std::vector<Program>& programs, const sbb::Task& task,
                            const std::vector<sbb::Point>& cases, double saturation, int threads,
                            int64_t* steps, double jackknife_error = 0.0);

// The champion of A.0.2: of the candidates (the final population ordered by
// standardized fitness, the first params.champion_candidates of them), the
// one solving most of `test`; ties: the better training fitness. Returns its
// index into result.final_population and its results on `test`.
struct TreeChampion {
  size_t index = 0;
  SetOutcomes test;
  std::vector<int> candidate_solved;  // per candidate, in candidate order
  std::vector<size_t> candidates;     // indices into final_population
};
TreeChampion select_champion(const TreeGpResult& result, const sbb::Task& task,
                             const std::vector<sbb::Point>& test, const TreeGpParams& params,
                             int threads);

}  // namespace baselines::treegp

// experiments/mpi/evaluation.h: one trial over MPI ranks. Rank 0 runs the
// learner as always (variation, selection, the run file); each generation
// its (host, point) training jobs are spread over all ranks, rank 0
// included, and the results merged back into the jobs, so the run is bit
// for bit the one-process run for any number of ranks and threads per rank.
//
// Every rank loads the task once (from the same command line). Per
// generation one broadcast carries only what the other ranks lack: the new
// hosts (ids and members), the new symbionts (their programs), the new
// points, the ids of those still alive, a frozen level once when it
// freezes, and the jobs (host id, point ids, the host's context).
// Jobs are indivisible (a host's context runs through its episodes) and
// differ in length by orders of magnitude (a host that never reaches the
// goal plays every episode to its budget), so rank 0 hands them out as the
// ranks come free, longest expected first (TrainingJob::expected_steps):
// the broadcast carries each rank's first grant; a rank returns its results
// with a request for more as soon as no more than one job per thread
// waits, and rank 0's talker thread answers within 2 ms. Grants
// shrink as the work left shrinks (guided self-scheduling), so the ranks
// finish together. Which rank plays a job changes no result.
// Generations that record training episodes for the run file's log run on
// rank 0 alone (traces are large and logged rarely).
//
// A rank that dies: mpirun's default is to end every rank at once (its
// message names the dead rank). Where the job goes on (mpirun
// --enable-recovery), rank 0 waits for the dead rank's results at most
// SBB_MPI_RANK_TIMEOUT seconds (default 60 + 20 x its own share's time),
// then stops with a message naming the rank and the generation. MPI calls
// return errors (MPI_ERRORS_RETURN), reported the same way. Either way the
// run file keeps its last checkpoint (`sbb run --resume` continues it).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <set>
#include <vector>

#include "experiments/mpi/session.h"
#include "sbb/evaluate.h"
#include "sbb/run.h"

namespace mpi {

// Rank 0's backend.
class DistributedEvaluation final : public sbb::EvaluationBackend {
 public:
  // `stop` (optional) is the program's SIGINT/SIGTERM flag: while waiting for
  // the other ranks, rank 0 gives up when it is set.
  DistributedEvaluation(const Session& session, sbb::ProgramShape shape,
                        const std::atomic<bool>* stop);
  ~DistributedEvaluation() override;  // tells the other ranks to end (unless broken)

  void run_training_jobs(const sbb::RunState& state, const sbb::PolicyGraph& graph, int level,
                         std::vector<sbb::TrainingJob>& jobs, sbb::Mode mode, sbb::EpisodePool& pool,
                         bool record, int64_t& episodes, int64_t& steps) override;

  // Bytes rank 0 sent (broadcasts, counted once) and received, and the
  // distributed generations, so far.
  uint64_t bytes_sent() const { return bytes_sent_; }
  uint64_t bytes_received() const { return bytes_received_; }
  uint64_t grant_bytes() const { return grant_bytes_; }  // rank 0's later grants, all ranks
  int64_t generations() const { return generations_; }
  // Per rank, over the distributed generations: the jobs played, and the
  // seconds spent playing them (per thread); and those generations' wall
  // time. busy_seconds(r) / wall_seconds() is rank r's share of the time it
  // had work: 1 when the hand-out kept it busy to the end.
  int64_t jobs_played(int rank) const { return jobs_played_.empty() ? 0 : jobs_played_[static_cast<size_t>(rank)]; }
  double busy_seconds(int rank) const { return busy_seconds_.empty() ? 0 : busy_seconds_[static_cast<size_t>(rank)]; }
  double wall_seconds() const { return wall_seconds_; }
  // True once another rank failed; the other ranks are not told to end.
  bool broken() const { return broken_; }

 private:
  struct HandOut;  // one generation's jobs as they are handed out (evaluation.cpp)
  // Rank 0's talker: the results that have come, and more grants.
  void receive_results(HandOut& hand_out, std::vector<sbb::TrainingJob>& jobs, int64_t generation);
  // The generation's message to the other ranks.
  void send_generation(HandOut& hand_out, const sbb::RunState& state, int level, sbb::Mode mode,
                       const std::vector<sbb::TrainingJob>& jobs);
  bool others_still_playing(HandOut& hand_out, int64_t generation);

  const Session& session_;
  sbb::ProgramShape shape_;
  const std::atomic<bool>* stop_;
  // What the other ranks hold (the same on every rank).
  std::vector<uint64_t> frozen_signature_;  // per frozen level they have
  std::set<int64_t> hosts_, symbionts_, points_;
  uint64_t bytes_sent_ = 0, bytes_received_ = 0, grant_bytes_ = 0;
  int64_t generations_ = 0;
  std::vector<int> threads_;  // per rank, as it last said (rank 0's own until then)
  std::vector<int64_t> jobs_played_;
  std::vector<double> busy_seconds_;
  double wall_seconds_ = 0;
  bool broken_ = false;
  double rank_timeout_ = 0;  // seconds; 0: 60 + 20 x rank 0's own share (SBB_MPI_RANK_TIMEOUT)
};

// Ranks > 0: mirror the run and play the jobs rank 0 hands out, on `threads`
// threads, until rank 0 ends. Returns the exit code.
int serve_evaluation(const Session& session, const sbb::Task& task, const sbb::RunConfig& rc);

// `sbb run` under an MPI launcher: the session, and for rank 0 the backend.
// Without a launcher (or with one rank) it does nothing and backend() is
// nullptr: `sbb run` is the one-process run.
class TrialRanks {
 public:
  TrialRanks(int* argc, char*** argv);
  ~TrialRanks();
  bool worker() const { return session_.active() && session_.rank() > 0; }
  // True under a launcher with more than one rank.
  bool several() const { return session_.active() && session_.size() > 1; }
  // Ranks > 0: serve_evaluation.
  int serve(const sbb::Task& task, const sbb::RunConfig& rc);
  // Rank 0: the backend for `learner` (nullptr without other ranks); `stop`
  // is the program's signal flag; unless `quiet`, the bytes sent per
  // generation are reported at the end.
  sbb::EvaluationBackend* backend(const sbb::Learner& learner, const std::atomic<bool>* stop,
                                  bool quiet);

 private:
  Session session_;
  std::unique_ptr<DistributedEvaluation> backend_;
  bool quiet_ = false;
};

}  // namespace mpi

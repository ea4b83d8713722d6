// experiments/batch/local_runner.h: trials run as child processes of this
// process (LocalRunner), what a process needs to run one (Job) and how it
// ended (JobEnd), with their wire forms for the messages between ranks, and
// the batch's stop signal. The coordinator (coordinator.h) and the ranks'
// worker loop (batch.cpp) both run their trials through a LocalRunner.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/batch/manifest.h"
#include "experiments/batch/transport.h"

namespace batch {

using Clock = std::chrono::steady_clock;

// SIGINT/SIGTERM set the batch's stop flag (its one global: a signal handler
// can reach nothing else): stop starting trials, interrupt the running ones
// (they checkpoint), record them and exit. catch_stop_signals() clears the
// flag and installs the handler, restore_signals() the defaults.
void catch_stop_signals();
bool stop_requested();
void restore_signals();

// This host's name, and its rank when `t` has more than one.
std::string where_label(const Transport* t);

// The phase and generation of an `sbb run` progress line
// ("phase 2 level 1 gen 13/40 ..."); false if `line` is not one.
bool parse_progress(const std::string& line, int& phase, int64_t& generation);

// What a process needs to run one trial.
struct Job {
  int id = -1;                    // index into the coordinator's manifest trials
  std::vector<std::string> argv;  // the `sbb run` command (argv[0] = the program)
  std::string run_file;           // its run file
  std::string log_file;           // where its output goes (appended)
  std::string config;             // the trial's config name and seed (to check the file)
  uint64_t seed = 0;
};

// How a trial's process ended, checked against its run file.
struct JobEnd {
  int id = -1;
  TrialState state = TrialState::failed;  // done, failed, or pending (interrupted)
  std::string reason;
  double seconds = 0;
  std::string where;
  Trial results;  // champion results when done
};

// Something that happened to a running trial.
struct Event {
  int id = -1;
  bool ended = false;
  int phase = 0;            // progress (not ended)
  int64_t generation = 0;
  JobEnd end;               // ended
};

// The messages between ranks (Tag::assign, Tag::result).
nlohmann::json to_json(const Job& j);
Job job_from_json(const nlohmann::json& v);
nlohmann::json to_json(const JobEnd& e);
JobEnd job_end_from_json(const nlohmann::json& v);

// Runs trials as child processes, collecting their output into their logs
// and reading their progress lines. A trial's process dies with this one (a
// SIGKILLed batch leaves no trial writing behind it) and gets this
// process's environment without what an MPI launcher sets.
class LocalRunner {
 public:
  explicit LocalRunner(std::string where);  // `where`: where_label(), for logs and results
  LocalRunner(const LocalRunner&) = delete;
  LocalRunner& operator=(const LocalRunner&) = delete;

  int running() const { return static_cast<int>(children_.size()); }

  // Starts `job` (once no process writes its run file any more).
  void start(const Job& job);

  // SIGTERM to every running trial: each writes a checkpoint and exits.
  void interrupt_all();

  // Waits up to `timeout_ms` for output or ends; returns what happened.
  std::vector<Event> poll(int timeout_ms);

 private:
  struct Child {
    Job job;
    pid_t pid = -1;
    int fd = -1;
    bool eof = false;
    std::string partial;     // output after the last newline
    std::string last_error;  // the last "sbb: error:" line
    std::ofstream log;
    Clock::time_point started;
  };

  // How the child ended, checked against its run file.
  JobEnd finish(const Child& c, int status);

  std::string where_;
  std::vector<std::string> env_;
  std::vector<std::unique_ptr<Child>> children_;
};

}  // namespace batch

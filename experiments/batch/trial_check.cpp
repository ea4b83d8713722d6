// experiments/batch/trial_check.cpp: what a trial's run file holds, read
// from the file itself (SBB's or a baseline learner's), and waiting for its
// writer to exit.
#include "experiments/batch/trial_check.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "baselines/run/commands.h"
#include "runfile/baseline_file.h"
#include "runfile/run_file.h"

namespace batch {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// check_run_file for a baseline learner's file (baselines/run/): the same
// checks; tree GP has no validation set.
FileCheck check_baseline_run_file(const std::string& path, const std::string& name, uint64_t seed,
                                  const std::string& effective) {
  FileCheck c;
  const baselines::RunFileSummary f = baselines::summarize_run_file(path);
  if (f.run_name != name || f.seed != seed) {
    c.kind = FileCheck::Kind::foreign;
    c.message = path + " is the run file of \"" + f.run_name + "\" seed " + std::to_string(f.seed) +
                ", not of this trial; move it away to run the trial";
    return c;
  }
  if (!effective.empty()) {
    std::vector<std::string> d = config_differences(effective, f.config_toml);
    if (!d.empty()) {
      c.kind = FileCheck::Kind::foreign;
      c.message = path + " was run with another configuration (" + d.front() + "); move it away to run the trial";
      return c;
    }
  }
  c.generations = f.done;
  if (!f.complete) {
    c.kind = FileCheck::Kind::incomplete;
    return c;
  }
  c.kind = FileCheck::Kind::complete;
  c.results.champion_host = -1;
  c.results.validation_solved = f.validation.solved;
  c.results.validation_points = static_cast<int>(f.validation.outcomes.size());
  c.results.validation_mean_G = f.validation.mean_G;
  c.results.test_solved = f.test.solved;
  c.results.test_points = static_cast<int>(f.test.outcomes.size());
  c.results.test_mean_G = f.test.mean_G;
  if (c.results.test_points == 0) throw std::runtime_error("the champion has no test results");
  return c;
}

}  // namespace

FileCheck check_run_file(const std::string& path, const std::string& name, uint64_t seed,
                         const std::string& effective) {
  FileCheck c;
  if (!fs::exists(path)) return c;
  try {
    if (baselines::is_baseline_file(path)) return check_baseline_run_file(path, name, seed, effective);
    runfile::RunFile file = runfile::RunFile::open(path);
    const runfile::RunInfo& info = file.info();
    if (info.run_name != name || info.seed != seed) {
      c.kind = FileCheck::Kind::foreign;
      c.message = path + " is the run file of \"" + info.run_name + "\" seed " +
                  std::to_string(info.seed) + ", not of this trial; move it away to run the trial";
      return c;
    }
    if (!effective.empty()) {
      std::vector<std::string> d = config_differences(effective, file.config_text());
      if (!d.empty()) {
        c.kind = FileCheck::Kind::foreign;
        c.message = path + " was run with another configuration (" + d.front() +
                    (d.size() > 1 ? ", and " + std::to_string(d.size() - 1) + " more" : "") +
                    "); move it away to run the trial";
        return c;
      }
    }
    if (!info.complete) {
      c.kind = FileCheck::Kind::incomplete;
      c.generations = std::max<int64_t>(0, info.checkpoint_generation);
      return c;
    }
    runfile::ChampionRecord ch = file.champion();
    c.kind = FileCheck::Kind::complete;
    c.generations = info.generations;
    c.results.champion_host = ch.host_id;
    c.results.validation_solved = ch.validation.solved;
    c.results.validation_points = static_cast<int>(ch.validation.outcomes.size());
    c.results.validation_mean_G = ch.validation.mean_G;
    c.results.test_solved = ch.test.solved;
    c.results.test_points = static_cast<int>(ch.test.outcomes.size());
    c.results.test_mean_G = ch.test.mean_G;
    if (c.results.validation_points == 0 || c.results.test_points == 0)
      throw std::runtime_error("the champion has no validation or test results");
  } catch (const std::exception& e) {
    c = FileCheck{};
    c.kind = FileCheck::Kind::damaged;
    c.message = e.what();
  }
  return c;
}

// Waits (up to `seconds`) until no process holds the run file's writer lock:
// a trial of a batch that was just killed may still be exiting.
void wait_for_writer(const std::string& path, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (runfile::writer_active(path) && Clock::now() <= end)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

}  // namespace batch

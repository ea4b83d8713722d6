// experiments/batch/trial_check.cpp: what a trial's run file holds, read
// from the file itself (runfile::summarize, SBB's or a baseline learner's),
// and waiting for its writer to exit.
#include "experiments/batch/trial_check.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "runfile/run_file.h"
#include "runfile/summary.h"

namespace batch {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

FileCheck check_run_file(const std::string& path, const std::string& name, uint64_t seed,
                         const std::string& effective) {
  FileCheck c;
  if (!fs::exists(path)) return c;
  try {
    const runfile::RunSummary s = runfile::summarize(path);  // SBB's or a baseline's
    if (s.run_name != name || s.seed != seed) {
      c.kind = FileCheck::Kind::foreign;
      c.message = path + " is the run file of \"" + s.run_name + "\" seed " +
                  std::to_string(s.seed) + ", not of this trial; move it away to run the trial";
      return c;
    }
    if (!effective.empty()) {
      std::vector<std::string> d = config_differences(effective, s.config_toml);
      if (!d.empty()) {
        c.kind = FileCheck::Kind::foreign;
        c.message = path + " was run with another configuration (" + d.front() +
                    (d.size() > 1 ? ", and " + std::to_string(d.size() - 1) + " more" : "") +
                    "); move it away to run the trial";
        return c;
      }
    }
    c.generations = s.done;
    if (!s.complete) {
      c.kind = FileCheck::Kind::incomplete;
      return c;
    }
    if (!s.champion_problem.empty()) throw std::runtime_error(s.champion_problem);
    c.kind = FileCheck::Kind::complete;
    c.results.champion_host = s.champion_host;
    c.results.validation_solved = s.validation.solved;
    c.results.validation_points = s.validation.points;
    c.results.validation_mean_G = s.validation.mean_G;
    c.results.test_solved = s.test.solved;
    c.results.test_points = s.test.points;
    c.results.test_mean_G = s.test.mean_G;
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

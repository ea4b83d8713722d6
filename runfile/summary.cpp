// runfile/summary.cpp: one summary of both kinds of run file.
#include "runfile/summary.h"

#include <algorithm>
#include <stdexcept>

#include "runfile/baseline_file.h"
#include "runfile/run_file.h"

namespace runfile {
namespace {

template <class Set>
SetSummary set_summary(const Set& s) {
  return {s.solved, static_cast<int>(s.outcomes.size()), s.mean_G};
}

RunSummary summarize_baseline(const std::string& path) {
  const baselines::BaselineFile f = baselines::read_baseline_file(path);
  RunSummary s;
  s.learner = f.learner;
  s.run_name = f.run_name;
  s.domain = f.domain;
  s.seed = f.seed;
  s.config_toml = f.config_toml;
  s.complete = f.complete;
  s.done = f.complete ? f.trained : (f.checkpoint ? f.checkpoint->done : 0);
  if (!f.complete) return s;
  s.validation = set_summary(f.validation);
  s.test = set_summary(f.test);
  if (s.test.points == 0) s.champion_problem = "the champion has no test results";
  return s;
}

RunSummary summarize_sbb(const std::string& path) {
  RunFile file = RunFile::open(path);
  const RunInfo& info = file.info();
  RunSummary s;
  s.learner = "sbb";
  s.run_name = info.run_name;
  s.domain = info.domain;
  s.seed = info.seed;
  s.config_toml = file.config_text();
  s.complete = info.complete;
  if (!info.complete) {
    s.done = std::max<int64_t>(0, info.checkpoint_generation);
    return s;
  }
  s.done = info.generations;
  try {
    const ChampionRecord ch = file.champion();
    s.champion_host = ch.host_id;
    s.validation = set_summary(ch.validation);
    s.test = set_summary(ch.test);
  } catch (const std::exception& e) {
    s.champion_problem = e.what();
    return s;
  }
  if (s.validation.points == 0 || s.test.points == 0)
    s.champion_problem = "the champion has no validation or test results";
  return s;
}

}  // namespace

RunSummary summarize(const std::string& path) {
  return baselines::is_baseline_file(path) ? summarize_baseline(path) : summarize_sbb(path);
}

}  // namespace runfile

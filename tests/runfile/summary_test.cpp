// tests/runfile/summary_test.cpp: runfile::summarize on SBB's run files, as
// the file says (RunFile's own reading), finished or stopped at a checkpoint;
// anything else refused. The baselines' files: tests/baselines/run/
// commands_test.cpp (BaselineRun.SarsaRunFileEvaluateAndReplay).
#include "runfile/summary.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "runfile/run_file.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

using testing::Experiment;
using testing::TempDir;

TEST(Summary, AFinishedSbbRunAsItsFileSaysIt) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path);
  const RunSummary s = summarize(path);
  RunFile f = RunFile::open(path);
  const ChampionRecord c = f.champion();
  EXPECT_EQ(s.learner, "sbb");
  EXPECT_EQ(s.run_name, "runfile-test");
  EXPECT_EQ(s.domain, "corridor");
  EXPECT_EQ(s.seed, 11u);
  EXPECT_EQ(s.config_toml, e.toml);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.done, f.info().generations);
  EXPECT_GT(s.done, 0);
  EXPECT_EQ(s.champion_host, c.host_id);
  EXPECT_EQ(s.validation.points, static_cast<int>(c.validation.outcomes.size()));
  EXPECT_EQ(s.validation.solved, c.validation.solved);
  EXPECT_EQ(s.validation.mean_G, c.validation.mean_G);
  EXPECT_EQ(s.test.points, 20);
  EXPECT_EQ(s.test.solved, c.test.solved);
  EXPECT_EQ(s.test.mean_G, c.test.mean_G);
  EXPECT_EQ(s.champion_problem, "");
}

TEST(Summary, AStoppedSbbRunIsIncompleteAtItsCheckpoint) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path, 3);
  const RunSummary s = summarize(path);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.done, 3);
  EXPECT_EQ(s.done, RunFile::open(path).info().checkpoint_generation);
  EXPECT_EQ(s.champion_host, -1);
  EXPECT_EQ(s.test.points, 0);
}

TEST(Summary, AnythingElseIsRefused) {
  TempDir dir;
  const std::string path = dir.file("notes.h5");
  std::ofstream(path) << "not a run file";
  EXPECT_THROW(summarize(path), std::runtime_error);
  EXPECT_THROW(summarize(dir.file("missing.h5")), std::runtime_error);
}

}  // namespace
}  // namespace runfile

// tests/runfile/recorder_test.cpp: interrupted runs. A run
// stopped and resumed from its run file ends bit-identical to one that was
// never stopped (state, champion, generation table, episode log), whether it
// stopped after a checkpoint or after generations the checkpoint does not
// cover; and SIGKILL at random moments of a run never leaves an unreadable
// file, and the run resumes to the uninterrupted result.
#include "runfile/recorder.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "runfile/h5.h"
#include "base/rng.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

namespace fs = std::filesystem;
using testing::Experiment;
using testing::TempDir;

void expect_same_runs(const testing::Finished& a, const std::string& path_a,
                      const testing::Finished& b, const std::string& path_b) {
  testing::expect_same_state(a.state, b.state);
  testing::expect_same_report(a.report, b.report);
  RunFile fa = RunFile::open(path_a), fb = RunFile::open(path_b);
  testing::expect_same_stats(fa.generations(), fb.generations(), false);
  testing::expect_same_episodes(fa, fb);
  testing::expect_same_state(*fa.load_checkpoint(), *fb.load_checkpoint());
  testing::expect_same_final_records(path_a, path_b, 2);
}

TEST(Recorder, CommitsOncePerGenerationAndCheckpointsWhenDue) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig, {"run.checkpoint_every=3"});
  const std::string path = dir.file("run.h5");
  RunFile file = RunFile::create(path, e.toml, e.rc, *e.task, "test");
  sbb::Learner learner(*e.task, e.rc);
  RunRecorder recorder(file, e.rc);
  for (int g = 0; g < 4; ++g) {
    // As Learner::run does: record when generation % log_training_every == 0.
    const bool record = learner.state().generation % 2 == 0;
    std::vector<sbb::TrainingRecord> records;
    sbb::GenerationStats st = learner.run_generation(record ? &records : nullptr);
    recorder.on_generation(learner.state(), st);
    if (record) recorder.on_training_records(learner.state(), records);
  }
  EXPECT_EQ(recorder.commits(), 4);
  EXPECT_EQ(file.info().generations, 4);
  EXPECT_EQ(file.info().checkpoint_generation, 3);  // after generations 3 (and not 4)
  RunFile again = RunFile::open(path);
  EXPECT_EQ(again.info().generations, 4);
  EXPECT_EQ(again.load_checkpoint()->generation, 3);
}

TEST(Recorder, ResumeAfterTheLatestCheckpointEqualsUninterrupted) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig, {"run.checkpoint_every=2"});
  const std::string whole = dir.file("whole.h5"), cut = dir.file("cut.h5");
  testing::Finished a = testing::run_recorded(e, whole);
  // Stop after 3 generations without a checkpoint on stopping: the latest
  // checkpoint is after generation 2, so generation 3's row and its training
  // episodes (generation index 2) are in the file but not in the checkpoint.
  testing::run_recorded(e, cut, 3, false);
  {
    RunFile f = RunFile::open(cut);
    EXPECT_EQ(f.info().generations, 3);
    EXPECT_EQ(f.info().checkpoint_generation, 2);
  }
  testing::Finished b = testing::resume_recorded(cut);
  expect_same_runs(a, whole, b, cut);
}

TEST(Recorder, ResumeAfterAStopCheckpointEqualsUninterrupted) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig, {"run.checkpoint_every=0"});
  const std::string whole = dir.file("whole.h5"), cut = dir.file("cut.h5");
  testing::Finished a = testing::run_recorded(e, whole);
  // checkpoint_every = 0: only the checkpoint on stopping (SIGINT), here
  // across the phase boundary (after 5 of 4 + 3 generations).
  testing::run_recorded(e, cut, 5, true);
  testing::Finished b = testing::resume_recorded(cut);
  expect_same_runs(a, whole, b, cut);
}

TEST(Recorder, ResumeAroundTheLevelBoundaryWritesTheSameTrainingPoints) {
  // Level 0's last training points are written as phase 1 starts. Cut (a)
  // right after level 0, before they are written; (b) after they are
  // written but with the latest checkpoint before them (they are written
  // again on resuming).
  TempDir dir;
  Experiment e(testing::kCorridorConfig, {"run.checkpoint_every=3"});
  const std::string whole = dir.file("whole.h5"), a = dir.file("a.h5"), b = dir.file("b.h5");
  testing::Finished w = testing::run_recorded(e, whole);
  testing::run_recorded(e, a, 4, true);
  {
    h5::Handle f = h5::open_file(a, false);
    EXPECT_FALSE(h5::exists(f.id(), "training_points/level_0"));
  }
  testing::Finished ra = testing::resume_recorded(a);
  expect_same_runs(w, whole, ra, a);
  testing::run_recorded(e, b, 5, false);
  {
    h5::Handle f = h5::open_file(b, false);
    EXPECT_TRUE(h5::exists(f.id(), "training_points/level_0"));
    EXPECT_EQ(RunFile::open(b).info().checkpoint_generation, 3);
  }
  testing::Finished rb = testing::resume_recorded(b);
  expect_same_runs(w, whole, rb, b);
}

TEST(Recorder, ResumeWithoutACheckpointStartsAfresh) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig, {"run.checkpoint_every=0"});
  const std::string whole = dir.file("whole.h5"), cut = dir.file("cut.h5");
  testing::Finished a = testing::run_recorded(e, whole);
  testing::run_recorded(e, cut, 2, false);
  EXPECT_EQ(RunFile::open(cut).info().generations, 2);
  testing::Finished b = testing::resume_recorded(cut);
  expect_same_runs(a, whole, b, cut);
}

// --- SIGKILL ----------------------------------------------------------------

// Starts the worker (runfile_worker CONFIG RUN) and returns its pid.
pid_t spawn_worker(const std::string& config, const std::string& run) {
  pid_t pid = fork();
  if (pid == 0) {
    int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(RUNFILE_WORKER, RUNFILE_WORKER, config.c_str(), run.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST(Recorder, SigkillAtRandomMomentsNeverLeavesAnUnreadableFile) {
  TempDir dir;
  // A longer run, checkpointed every generation, with training episodes:
  // most of its time is spent in transactions, where a kill hurts most.
  const std::string text = std::string(testing::kCorridorConfig) +
                           "[[phase]]\nlevel = \"continue\"\ngenerations = 20\npoints = \"start\"\n";
  const std::string config = dir.file("run.toml");
  std::ofstream(config) << text;

  // The uninterrupted result, and how long the worker takes for it.
  const std::string whole = dir.file("whole.h5");
  auto t0 = std::chrono::steady_clock::now();
  pid_t pid = spawn_worker(config, whole);
  int status = wait_for(pid);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "worker failed: " << status;

  // Kill the worker at random moments, restarting it each time on the same
  // file (it resumes), until it finishes on its own.
  const std::string run = dir.file("killed.h5");
  sbb::Rng rng(20240607, 1);
  int kills = 0, readable = 0;
  std::string seen;  // generation rows found after each kill
  for (int attempt = 0; attempt < 60; ++attempt) {
    pid = spawn_worker(config, run);
    // Each attempt lives up to a sixth of an uninterrupted run (it resumes
    // from the latest checkpoint, so the run advances); from the 30th attempt
    // the worker runs to the end.
    const double fraction = attempt < 30 ? rng.uniform(0.0, 1.0 / 6.0) : 10.0;
    std::this_thread::sleep_for(std::chrono::duration<double>(fraction * seconds));
    const bool killed = kill(pid, SIGKILL) == 0;
    status = wait_for(pid);
    if (fs::exists(run)) {
      // Never unreadable: it opens, and its checkpoint (if any) loads.
      RunFile f = RunFile::open(run);
      f.load_checkpoint();
      ++readable;
      seen.push_back(' ');
      seen.append(std::to_string(f.info().generations));
    }
    if (WIFEXITED(status)) {
      ASSERT_EQ(WEXITSTATUS(status), 0) << "the worker failed on attempt " << attempt;
      if (RunFile::open(run).info().complete) break;
    } else if (killed) {
      ++kills;
    }
  }
  std::cout << "[   INFO   ] " << kills << " kills; generation rows in the file after each:" << seen
            << "\n";
  EXPECT_GE(kills, 15);
  EXPECT_GE(readable, 3);
  RunFile a = RunFile::open(whole), b = RunFile::open(run);
  ASSERT_TRUE(b.info().complete);
  testing::expect_same_state(*a.load_checkpoint(), *b.load_checkpoint());
  testing::expect_same_stats(a.generations(), b.generations(), false);
  testing::expect_same_episodes(a, b);
  const ChampionRecord ca = a.champion(), cb = b.champion();
  EXPECT_EQ(ca.host_id, cb.host_id);
  EXPECT_EQ(ca.test.outcomes, cb.test.outcomes);
  EXPECT_EQ(ca.validation.outcomes, cb.validation.outcomes);
  testing::expect_same_final_records(whole, run, 2);
}

}  // namespace
}  // namespace runfile

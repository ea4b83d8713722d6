// tests/baselines/run/commands_test.cpp: `sbb run`, `sbb evaluate` and
// `sbb replay` for the baselines: [learner] kind, the learners' tables and
// --set overrides, a run file read back with its champion records and
// curve, and evaluate / replay reproducing the stored results.
#include "baselines/run/commands.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "baselines/run/learner.h"
#include "physics/registry.h"
#include "runfile/baseline_file.h"
#include "runfile/episode_log.h"
#include "runfile/h5.h"
#include "runfile/layout.h"
#include "runfile/summary.h"
#include "base/rng.h"
#include "tests/support/scratch.h"

namespace baselines {
namespace {

// A fresh scratch folder for one test, removed at exit.
std::filesystem::path temp_dir(const std::string& name) {
  static std::vector<std::unique_ptr<sbb::testing::ScratchDir>> dirs;
  dirs.push_back(std::make_unique<sbb::testing::ScratchDir>("sbb-baselines-test-" + name));
  return dirs.back()->path();
}

void no_remove(const std::string&) { FAIL() << "nothing to overwrite"; }

const char* kSarsaCorridor = R"(
[run]
name = "corridor-sarsa"
seed = 5
threads = 2
[learner]
kind = "sarsa"
[domain]
name = "corridor"
width = 5
height = 5
max_steps = 30
[sarsa]
basis = "tiles"
tilings = 1
tiles = [5, 5, 1, 1]
lo = [-0.5, -0.5, -5.0, -5.0]
hi = [4.5, 4.5, 5.0, 5.0]
memory = 4096
alpha = 0.5
epsilon = 0.1
reward = "step_cost"
episodes = 20
[evaluation]
validation = 30
test = 40
seed = 9
)";

TEST(LearnerKind, DefaultsToSbbWithoutTouchingTheDocument) {
  sbb::Config cfg = sbb::Config::from_string("[run]\nname = \"x\"\n", "t");
  const std::string before = cfg.to_toml();
  EXPECT_EQ(learner_kind(cfg), "sbb");
  EXPECT_EQ(cfg.to_toml(), before);
  sbb::Config bad = sbb::Config::from_string("[learner]\nkind = \"neat\"\n", "t");
  EXPECT_THROW(learner_kind(bad), sbb::ConfigError);
  sbb::Config extra = sbb::Config::from_string("[learner]\nkind = \"sarsa\"\nfoo = 1\n", "t");
  EXPECT_THROW(learner_kind(extra), sbb::ConfigError);
}

TEST(BaselineRun, SarsaRunFileEvaluateAndReplay) {
  const auto dir = temp_dir("sarsa");
  const std::string out = (dir / "run.h5").string();
  sbb::Config cfg = sbb::Config::from_string(kSarsaCorridor, "corridor-sarsa");
  cfg.set("sarsa.episodes=1000");  // the size is a --set like any key
  cfg.set("run.out=\"" + out + "\"");
  ASSERT_EQ(learner_kind(cfg), "sarsa");
  std::ostringstream o, e;
  ASSERT_EQ(run_command(std::move(cfg), "sarsa", {-1, true, false, false, "t", "test"}, no_remove, o, e), 0)
      << e.str();
  ASSERT_TRUE(is_baseline_file(out));
  BaselineFile f = read_baseline_file(out);
  EXPECT_EQ(f.learner, "sarsa");
  EXPECT_EQ(f.domain, "corridor");
  EXPECT_EQ(f.seed, 5u);
  ASSERT_EQ(f.curve.names.at(1), "return");
  EXPECT_EQ(f.curve.columns.at(1).size(), 1000u);  // one row per training episode
  EXPECT_EQ(f.validation.outcomes.size(), 30u);
  EXPECT_EQ(f.test.outcomes.size(), 40u);
  EXPECT_EQ(f.test.solved, 40);  // the corridor is learnt (sarsa_test.cpp)
  EXPECT_EQ(f.weights.size(), 4u * 4096u);
  EXPECT_NE(f.config_toml.find("episodes = 1000"), std::string::npos);
  // The one summary of both kinds of run file (runfile/summary.h) reads it.
  const runfile::RunSummary sum = runfile::summarize(out);
  EXPECT_EQ(sum.learner, "sarsa");
  EXPECT_EQ(sum.seed, 5u);
  EXPECT_EQ(sum.config_toml, f.config_toml);
  EXPECT_TRUE(sum.complete);
  EXPECT_EQ(sum.done, 1000);
  EXPECT_EQ(sum.champion_host, -1);
  EXPECT_EQ(sum.validation.points, 30);
  EXPECT_EQ(sum.test.points, 40);
  EXPECT_EQ(sum.test.solved, 40);
  EXPECT_EQ(sum.test.mean_G, f.test.mean_G);
  EXPECT_EQ(sum.champion_problem, "");
  // evaluate and replay reproduce the stored results, for 1 and 2 threads.
  for (int threads : {1, 2}) {
    std::ostringstream eo, ee;
    EXPECT_EQ(evaluate_command(out, "test", threads, {}, eo, ee), 0) << ee.str();
    EXPECT_NE(ee.str().find("reproduced"), std::string::npos);
  }
  std::ostringstream ro, re;
  EXPECT_EQ(replay_command(out, 7, "", ro, re), 0) << re.str();
  EXPECT_THROW(replay_command(out, 40, "", ro, re), std::out_of_range);
  // A run file is never overwritten without --overwrite.
  sbb::Config again = sbb::Config::from_string(kSarsaCorridor, "again");
  again.set("run.out=\"" + out + "\"");
  EXPECT_THROW(run_command(std::move(again), "sarsa", {-1, true, false, false, "t", "test"},
                           no_remove, o, e),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(BaselineRun, UnknownKeysAndMissingRangesAreRefused) {
  sbb::Config cfg = sbb::Config::from_string(std::string(kSarsaCorridor) + "\n[sbb]\nomega = 3\n", "t");
  std::ostringstream o, e;
  EXPECT_THROW(run_command(std::move(cfg), "sarsa", {-1, true, true, false, "t", "test"}, no_remove, o, e),
               sbb::ConfigError);
  std::string text = kSarsaCorridor;
  text.erase(text.find("lo = "), text.find("hi = ") - text.find("lo = "));
  sbb::Config nolo = sbb::Config::from_string(text, "t");
  EXPECT_THROW(run_command(std::move(nolo), "sarsa", {-1, true, true, false, "t", "test"}, no_remove, o, e),
               sbb::ConfigError);
  // Sarsa has no generations to cap.
  sbb::Config capped = sbb::Config::from_string(kSarsaCorridor, "t");
  EXPECT_THROW(run_command(std::move(capped), "sarsa", {5, true, true, false, "t", "test"}, no_remove, o, e),
               sbb::ConfigError);
}

TEST(BaselineRun, TreeGpRunFileWithTheChampionProgram) {
  const auto dir = temp_dir("treegp");
  const std::string out = (dir / "run.h5").string();
  sbb::Config cfg = sbb::Config::from_string(
      "[run]\nseed = 2\nthreads = 2\n[learner]\nkind = \"treegp\"\n[domain]\nname = \"truck\"\n"
      "world = \"" + std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck\"\n"
      "[treegp]\nadfs = 2\ncases = 6\npgap = 2\n[evaluation]\nvalidation = 1\ntest = 12\n",
      "treegp");
  cfg.set("treegp.population=30");
  cfg.set("treegp.generations=9");
  cfg.set("run.out=\"" + out + "\"");
  std::ostringstream o, e;
  // --generations caps tree GP's generations.
  ASSERT_EQ(run_command(std::move(cfg), "treegp", {3, true, false, false, "t", "test"}, no_remove, o, e), 0)
      << e.str();
  BaselineFile f = read_baseline_file(out);
  EXPECT_EQ(f.learner, "treegp");
  EXPECT_EQ(f.curve.columns.at(0).size(), 3u);  // generations 0, 1, 2
  EXPECT_EQ(f.curve.names.at(2), "median_adjusted");
  EXPECT_TRUE(f.validation.outcomes.empty());  // A.0.2: no validation set
  EXPECT_EQ(f.test.outcomes.size(), 12u);
  EXPECT_NE(f.policy_text.find("ADF1(ARG0, ARG1): "), std::string::npos);
  std::ostringstream eo, ee;
  EXPECT_EQ(evaluate_command(out, "test", 1, {}, eo, ee), 0) << ee.str();
  std::ostringstream ro, re;
  EXPECT_EQ(replay_command(out, 11, "", ro, re), 0) << re.str();
  std::filesystem::remove_all(dir);
}

// --- the episode log -----------------------------------------------------

const char* kTreeGpTruck = R"(
[run]
name = "truck-treegp"
seed = 2
threads = 2
test_episodes = -1
[learner]
kind = "treegp"
[domain]
name = "truck"
world = "@SRC@/data/worlds/thesis.truck"
[treegp]
adfs = 1
cases = 6
pgap = 2
population = 30
generations = 4
[evaluation]
validation = 1
test = 12
)";

std::string tree_gp_truck() {
  std::string t = kTreeGpTruck;
  t.replace(t.find("@SRC@"), 5, SBB_SOURCE_DIR);
  return t;
}

// The champion of a stored run, rebuilt from its file's configuration and
// policy, with its task.
struct Stored {
  std::unique_ptr<sbb::Task> task;
  std::shared_ptr<const Policy> champion;
  BaselineFile file;
};

Stored stored(const std::string& path) {
  Stored s;
  s.file = read_baseline_file(path);
  sbb::Config cfg = sbb::Config::from_string(s.file.config_toml, path);
  s.task = physics::make_task(cfg);
  sbb::RunConfig rc;
  sbb::read_run_and_evaluation(cfg, *s.task, rc);
  learner_kind(cfg);
  s.champion = make_learner(s.file.learner, cfg, *s.task, s.file.seed)->restore(s.file.policy_text, s.file.weights);
  return s;
}

// Every logged test episode equals the champion played afresh on that test
// point, step by step, and its result equals a fresh evaluation's; `sbb
// replay` reproduces each; a changed reward in the log is found.
void expect_log_is_the_champion(const std::string& out, size_t logged) {
  Stored s = stored(out);
  {
    runfile::h5::Handle f = runfile::h5::open_file(out, false);
    EXPECT_EQ(runfile::h5::attr_int(f.id(), "layout_version"), runfile::kLayoutVersion);
  }
  const SetOutcomes fresh = evaluate(*s.champion, *s.task, s.file.test_points, s.task->evaluation_mode(), 1);
  ASSERT_EQ(fresh.outcomes, s.file.test.outcomes);
  {
    runfile::EpisodeReader log(out);
    ASSERT_EQ(log.episodes(), static_cast<int64_t>(logged));
    std::unique_ptr<sbb::Episode> ep = s.task->make_episode();
    std::unique_ptr<Actor> actor = s.champion->actor();
    for (int64_t n = 0; n < log.episodes(); ++n) {
      const runfile::LoggedEpisode e = log.read(n);
      const auto i = static_cast<size_t>(n);
      EXPECT_EQ(e.info.set, runfile::EpisodeSet::test);
      EXPECT_EQ(e.info.point.id, s.file.test_points[i].id);
      EXPECT_EQ(e.info.outcome, fresh.outcomes[i]);
      std::vector<PlayedStep> trace;
      const sbb::Outcome o = play(*actor, *ep, s.file.test_points[i], s.task->evaluation_mode(), &trace);
      EXPECT_EQ(o, fresh.outcomes[i]);
      ASSERT_EQ(static_cast<int64_t>(trace.size()), e.info.length);
      const size_t rd = static_cast<size_t>(e.raw_dim);
      for (size_t t = 0; t < trace.size(); ++t) {
        EXPECT_EQ(e.actions[t], trace[t].action.continuous ? -1 : trace[t].action.index);
        EXPECT_EQ(e.rewards[t], trace[t].step.reward);
        for (size_t j = 0; j < rd; ++j) EXPECT_EQ(e.raw_states[t * rd + j], trace[t].raw_state[j]);
      }
      std::ostringstream ro, re;
      EXPECT_EQ(replay_command(out, n, "", ro, re), 0) << re.str();
    }
  }  // the reader closes the file
  // A log that is not the champion's: replay says so (exit 1).
  {
    runfile::h5::Handle f = runfile::h5::open_file(out, true);
    runfile::h5::Handle st = runfile::h5::open_group(f.id(), "steps");
    std::vector<double> r = runfile::h5::read_rows<double>(st.id(), "reward", 0, 1);
    r[0] += 1.0;
    runfile::h5::write_rows(st.id(), "reward", runfile::h5::native<double>(), 0, 1, r.data());
  }
  std::ostringstream ro, re;
  EXPECT_EQ(replay_command(out, 0, "", ro, re), 1);
  EXPECT_NE(re.str().find("step 0: reward"), std::string::npos) << re.str();
}

TEST(BaselineLog, SarsaTestEpisodesReplayAsAFreshEvaluation) {
  const auto dir = temp_dir("log-sarsa");
  const std::string out = (dir / "run.h5").string();
  sbb::Config cfg = sbb::Config::from_string(kSarsaCorridor, "corridor-sarsa");
  cfg.set("sarsa.episodes=300");
  cfg.set("run.out=\"" + out + "\"");
  std::ostringstream o, e;
  ASSERT_EQ(run_command(std::move(cfg), "sarsa", {-1, true, false, false, "t", "test"}, no_remove, o, e), 0)
      << e.str();
  expect_log_is_the_champion(out, 20);  // [run] test_episodes = 20 (default) of 40
  std::ostringstream info;
  EXPECT_EQ(info_command(out, info), 0);
  EXPECT_NE(info.str().find("seed 5, sarsa on corridor"), std::string::npos) << info.str();
  EXPECT_NE(info.str().find(", complete\n"), std::string::npos) << info.str();
  EXPECT_NE(info.str().find("training: 300 episodes"), std::string::npos) << info.str();
  EXPECT_NE(info.str().find("logged: 20 test episodes"), std::string::npos) << info.str();
  std::filesystem::remove_all(dir);
}

TEST(BaselineLog, TreeGpTestEpisodesReplayAsAFreshEvaluation) {
  const auto dir = temp_dir("log-treegp");
  const std::string out = (dir / "run.h5").string();
  sbb::Config cfg = sbb::Config::from_string(tree_gp_truck(), "treegp");
  cfg.set("run.out=\"" + out + "\"");
  std::ostringstream o, e;
  ASSERT_EQ(run_command(std::move(cfg), "treegp", {-1, true, false, false, "t", "test"}, no_remove, o, e), 0)
      << e.str();
  {
    // The steering angles are logged beside the atomic action (-1).
    runfile::h5::Handle f = runfile::h5::open_file(out, false);
    runfile::h5::Handle st = runfile::h5::open_group(f.id(), "steps");
    const std::vector<double> u = runfile::h5::read_all<double>(st.id(), "continuous_action");
    EXPECT_EQ(u.size(), runfile::h5::dims(st.id(), "action").rows);
    for (double v : u) EXPECT_LE(std::abs(v), 1.0);  // saturated at 1 rad
  }
  expect_log_is_the_champion(out, 12);  // test_episodes = -1: all 12
  std::filesystem::remove_all(dir);
}

// --- resuming -------------------------------------------------------------

// Two runs' files hold the same results: champion, sets, curve (but wall
// times), episode log.
void expect_same_runs(const std::string& a_path, const std::string& b_path) {
  const BaselineFile a = read_baseline_file(a_path), b = read_baseline_file(b_path);
  ASSERT_TRUE(a.complete && b.complete);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.policy_text, b.policy_text);
  EXPECT_EQ(a.validation.outcomes, b.validation.outcomes);
  EXPECT_EQ(a.test.outcomes, b.test.outcomes);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.curve.names, b.curve.names);
  for (size_t c = 0; c < a.curve.names.size(); ++c)
    if (a.curve.names[c] != "seconds") {
      EXPECT_EQ(a.curve.columns[c], b.curve.columns[c]) << a.curve.names[c];
    }
  runfile::EpisodeReader la(a_path), lb(b_path);
  ASSERT_EQ(la.episodes(), lb.episodes());
  ASSERT_EQ(la.steps(), lb.steps());
  for (int64_t n = 0; n < la.episodes(); ++n) {
    const runfile::LoggedEpisode ea = la.read(n), eb = lb.read(n);
    EXPECT_EQ(ea.raw_states, eb.raw_states);
    EXPECT_EQ(ea.actions, eb.actions);
    EXPECT_EQ(ea.info.outcome, eb.info.outcome);
  }
}

TEST(BaselineResume, ContinuingFromAnyCheckpointEndsAsTheUninterruptedRun) {
  struct Case {
    std::string text, kind;
  };
  for (const Case& c : {Case{std::string(kSarsaCorridor) + "", "sarsa"}, Case{tree_gp_truck(), "treegp"}}) {
    sbb::Config cfg = sbb::Config::from_string(c.text, c.kind);
    if (c.kind == "sarsa") {
      cfg.set("sarsa.episodes=300");
      cfg.set("sarsa.checkpoint_every=70");
    }
    std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
    sbb::RunConfig rc;
    sbb::read_run_and_evaluation(cfg, *task, rc);
    std::vector<LearnerCheckpoint> checkpoints;
    const BaselineResult whole = make_learner(c.kind, cfg, *task, rc.seed)
                                     ->run(*task, rc.evaluation, 2, nullptr, nullptr,
                                           [&](const LearnerCheckpoint& k) { checkpoints.push_back(k); });
    // Sarsa: after 70, 140, 210, 280 episodes; tree GP: after generations 1..3.
    ASSERT_EQ(checkpoints.size(), c.kind == "sarsa" ? 4u : 3u) << c.kind;
    for (const LearnerCheckpoint& k : checkpoints) {
      const BaselineResult again = make_learner(c.kind, cfg, *task, rc.seed)
                                       ->run(*task, rc.evaluation, 1, nullptr, &k, {});
      EXPECT_EQ(again.weights, whole.weights) << c.kind << " from " << k.done;
      EXPECT_EQ(again.policy_text, whole.policy_text) << c.kind << " from " << k.done;
      EXPECT_EQ(again.test.outcomes, whole.test.outcomes) << c.kind << " from " << k.done;
      EXPECT_EQ(again.steps, whole.steps) << c.kind << " from " << k.done;
      ASSERT_EQ(again.curve.columns.size(), whole.curve.columns.size());
      for (size_t col = 0; col < whole.curve.names.size(); ++col)
        if (whole.curve.names[col] != "seconds") {
          EXPECT_EQ(again.curve.columns[col], whole.curve.columns[col]) << c.kind << " " << whole.curve.names[col];
        }
    }
    // A checkpoint that does not fit is refused with a message.
    LearnerCheckpoint bad = checkpoints.front();
    bad.done += 1;
    EXPECT_THROW(make_learner(c.kind, cfg, *task, rc.seed)->run(*task, rc.evaluation, 1, nullptr, &bad, {}),
                 std::runtime_error);
  }
}

// `sbb run` of the built binary, as a child process; returns its pid.
pid_t spawn_sbb(const std::vector<std::string>& args) {
  pid_t pid = fork();
  if (pid == 0) {
    int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(SBB_EXE));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SBB_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// SIGKILL at random moments of a run, each time continued with `sbb run
// --resume`, until it finishes: the file is readable after every kill, and
// the end is the uninterrupted run's.
void kill_and_resume(const std::string& name, const std::string& text, const std::vector<std::string>& sets) {
  const auto dir = temp_dir("kill-" + name);
  const std::string config = (dir / "run.toml").string();
  std::ofstream(config) << text;
  auto args = [&](const std::string& out) {
    std::vector<std::string> a = {"run", "-c", config, "--quiet", "--threads", "1", "--out", out};
    for (const std::string& s : sets) a.insert(a.end(), {"--set", s});
    return a;
  };
  const std::string whole = (dir / "whole.h5").string();
  auto t0 = std::chrono::steady_clock::now();
  int status = wait_for(spawn_sbb(args(whole)));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "sbb run failed: " << status;

  const std::string run = (dir / "killed.h5").string();
  sbb::Rng rng(20261216, 3);
  int kills = 0, from_checkpoints = 0;
  bool done = false;
  // Each version of the run file is written whole and renamed into place,
  // so a new inode means a new checkpoint. (Watching the inode, not opening
  // the file: an HDF5 reader's file lock could make the run itself fail.)
  auto inode = [&]() -> ino_t {
    struct stat st {};
    return ::stat(run.c_str(), &st) == 0 ? st.st_ino : 0;
  };
  for (int attempt = 0; attempt < 40 && !done; ++attempt) {
    const bool exists = std::filesystem::exists(run);
    const pid_t pid = spawn_sbb(exists ? std::vector<std::string>{"run", "--resume", run, "--quiet"} : args(run));
    // Each of the first 20 attempts is killed at a random moment within a
    // twentieth of an uninterrupted run after it has written a new
    // checkpoint (so that every kill interrupts work that a checkpoint
    // partly holds, however loaded the machine); from the 20th attempt the
    // run goes to its end.
    int st = 0;
    pid_t r = 0;
    if (attempt < 20) {
      const ino_t before = inode();
      while ((r = waitpid(pid, &st, WNOHANG)) == 0 && inode() == before)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const double fraction = attempt < 20 ? rng.uniform(0.0, 0.05) : 100.0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(fraction * seconds);
    while (r == 0 && (r = waitpid(pid, &st, WNOHANG)) == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (r == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
    }
    if (WIFEXITED(st)) {
      ASSERT_EQ(WEXITSTATUS(st), 0) << "attempt " << attempt;
      done = true;
    } else {
      ++kills;
    }
    if (std::filesystem::exists(run)) {
      const BaselineFile f = read_baseline_file(run);  // never unreadable
      // Killed after its last write: the run is complete (resuming it again
      // would rightly be refused).
      if (f.complete) done = true;
      if (!f.complete && f.checkpoint) {
        ++from_checkpoints;
        std::ostringstream info;
        info_command(run, info);
        EXPECT_NE(info.str().find("checkpoint after " + std::to_string(f.checkpoint->done)), std::string::npos)
            << info.str();
      }
    }
  }
  std::cout << "[   INFO   ] " << name << ": " << kills << " kills, " << from_checkpoints
            << " left a checkpoint\n";
  ASSERT_TRUE(done);
  EXPECT_GE(kills, 5);
  EXPECT_GE(from_checkpoints, 2);
  expect_same_runs(whole, run);
  std::filesystem::remove_all(dir);
}

TEST(BaselineResume, SarsaKilledAtRandomMomentsEndsAsTheUninterruptedRun) {
  kill_and_resume("sarsa", std::string(kSarsaCorridor), {"sarsa.episodes=4000", "sarsa.checkpoint_every=100"});
}

TEST(BaselineResume, TreeGpKilledAtRandomMomentsEndsAsTheUninterruptedRun) {
  kill_and_resume("treegp", tree_gp_truck(), {"treegp.population=80", "treegp.generations=16", "treegp.cases=10"});
}

// --- sbb batch ---------------------------------------------------------------

TEST(BaselineBatch, EachTrialIsExactlyWhatSbbRunGives) {
  const auto dir = temp_dir("batch");
  const std::string sarsa_cfg = (dir / "sarsa.toml").string(), tree_cfg = (dir / "treegp.toml").string();
  std::ofstream(sarsa_cfg) << kSarsaCorridor;
  std::ofstream(tree_cfg) << tree_gp_truck();
  const std::string batch = (dir / "b").string();
  int status = wait_for(spawn_sbb({"batch", "-c", sarsa_cfg, "-c", tree_cfg, "--seeds", "1-2", "--dir", batch,
                                   "--jobs", "2", "--threads", "1", "--quiet"}));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "sbb batch failed: " << status;
  // The same trials by hand, with another thread count.
  for (const auto& [cfg, name] : {std::pair{sarsa_cfg, std::string("corridor-sarsa")},
                                  std::pair{tree_cfg, std::string("truck-treegp")}}) {
    for (int seed : {1, 2}) {
      const std::string single = (dir / (name + "-single" + std::to_string(seed) + ".h5")).string();
      status = wait_for(spawn_sbb({"run", "-c", cfg, "--seed", std::to_string(seed), "--threads", "2",
                                   "--quiet", "--out", single}));
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "sbb run failed: " << status;
      const std::string trial = batch + "/" + name + "-seed" + std::to_string(seed) + ".h5";
      SCOPED_TRACE(trial);
      ASSERT_TRUE(std::filesystem::exists(trial));
      EXPECT_EQ(read_baseline_file(trial).seed, static_cast<uint64_t>(seed));
      expect_same_runs(trial, single);
    }
  }
  // Started again, the batch finds every trial done (it reads the baseline
  // files instead of running them again).
  const auto before = std::filesystem::last_write_time(batch + "/corridor-sarsa-seed1.h5");
  status = wait_for(spawn_sbb({"batch", "-c", sarsa_cfg, "-c", tree_cfg, "--seeds", "1-2", "--dir", batch,
                               "--jobs", "2", "--threads", "1", "--quiet"}));
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(std::filesystem::last_write_time(batch + "/corridor-sarsa-seed1.h5"), before);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace baselines

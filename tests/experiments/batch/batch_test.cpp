// tests/experiments/batch/batch_test.cpp: `sbb batch` run as a user runs it,
// on tiny corridor trials: a trial equals `sbb run`, a batch continues and
// checks its run files, survives SIGKILL at any moment, isolates a failing
// trial, refuses bad input before touching DIR, and over MPI ranks equals
// the local batch.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "experiments/batch/manifest.h"
#include "runfile/run_file.h"
#include "sbb/population.h"
#include "tests/support/scratch.h"
#include "tests/support/shell.h"

namespace {

namespace fs = std::filesystem;

// MPI as root (CI) and explicit thread counts, for every test of this file.
class Environment : public ::testing::Environment {
 public:
  void SetUp() override {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMP_NUM_THREADS", "1", 1);
  }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new Environment);

using Result = sbb::testing::ShellResult;
using sbb::testing::shell;

const std::string kSbb = std::string(SBB_BINARY_DIR) + "/bin/sbb";
Result sbb(const std::string& args) { return shell(kSbb + " " + args); }
bool has(const Result& r, const std::string& part) { return r.output.find(part) != std::string::npos; }

// A fresh folder for one test, removed at the end.
class Scratch : public sbb::testing::ScratchDir {
 public:
  Scratch() : ScratchDir("sbb-batch-test") {}
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path() / name) << text;
    return file(name);
  }
};

// A tiny corridor experiment: a level of 12 hosts, `generations` generations,
// checkpoints every 2.
std::string corridor(const std::string& name, int generations) {
  return "[run]\nname = \"" + name + "\"\ncheckpoint_every = 2\n"
         "[domain]\nname = \"corridor\"\n"
         "[sbb]\npsize = 12\npgap = 4\nhsize = 12\nhgap = 6\n"
         "[evaluation]\nvalidation = 20\ntest = 20\n"
         "[[phase]]\nlevel = \"new\"\ngenerations = " + std::to_string(generations) +
         "\npoints = \"start_goal\"\n"
         "[[phase]]\nlevel = \"new\"\ngenerations = " + std::to_string(generations) +
         "\npoints = \"start\"\n";
}

// Two run files hold the same trial, bit for bit: the final state's
// fingerprint, every generation's figures and the champion's results.
void expect_same_run(const std::string& a, const std::string& b) {
  SCOPED_TRACE(a + " vs " + b);
  runfile::RunFile fa = runfile::RunFile::open(a), fb = runfile::RunFile::open(b);
  ASSERT_TRUE(fa.info().complete);
  ASSERT_TRUE(fb.info().complete);
  EXPECT_EQ(sbb::fingerprint(*fa.load_checkpoint()), sbb::fingerprint(*fb.load_checkpoint()));
  auto ga = fa.generations(), gb = fb.generations();
  ASSERT_EQ(ga.size(), gb.size());
  for (size_t i = 0; i < ga.size(); ++i) {
    EXPECT_EQ(ga[i].shared_max, gb[i].shared_max) << i;
    EXPECT_EQ(ga[i].raw_mean, gb[i].raw_mean) << i;
    EXPECT_EQ(ga[i].host_ids, gb[i].host_ids) << i;
    EXPECT_EQ(ga[i].steps, gb[i].steps) << i;
  }
  runfile::ChampionRecord ca = fa.champion(), cb = fb.champion();
  EXPECT_EQ(ca.host_id, cb.host_id);
  EXPECT_EQ(ca.validation.outcomes, cb.validation.outcomes);
  EXPECT_EQ(ca.test.outcomes, cb.test.outcomes);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Batch, EachTrialIsExactlyWhatSbbRunGives) {
  Scratch s;
  const std::string cfg = s.write("tiny.toml", corridor("tiny", 6));
  Result b = sbb("batch -c " + cfg + " --seeds 1-2 --dir " + s.file("b") + " --jobs 2 --threads 1");
  ASSERT_EQ(b.code, 0) << b.output;
  // The same trials by hand, with another thread count.
  for (int seed : {1, 2}) {
    const std::string out = s.file("single" + std::to_string(seed) + ".h5");
    Result r = sbb("run -c " + cfg + " --seed " + std::to_string(seed) + " --threads 2 --quiet --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    expect_same_run(s.file("b/tiny-seed" + std::to_string(seed) + ".h5"), out);
  }
  // The manifest records each trial's champion as its run file holds it.
  batch::Manifest m = batch::read_manifest(s.file("b"));
  ASSERT_EQ(m.trials.size(), 2u);
  for (const batch::Trial& t : m.trials) {
    EXPECT_EQ(t.state, batch::TrialState::done);
    EXPECT_EQ(t.attempts, 1);
    runfile::ChampionRecord c = runfile::RunFile::open(s.file("b/" + t.run_file())).champion();
    EXPECT_EQ(t.test_solved, c.test.solved);
    EXPECT_EQ(t.test_mean_G, c.test.mean_G);
    EXPECT_EQ(t.validation_solved, c.validation.solved);
    EXPECT_FALSE(t.where.empty());
  }
  EXPECT_NE(m.configs.at(0).effective.find("[[phase]]"), std::string::npos);
  EXPECT_TRUE(fs::exists(s.file("b/logs/tiny-seed1.log")));
}

TEST(Batch, RunningAgainChecksTheRunFilesInsteadOfTrustingTheManifest) {
  Scratch s;
  const std::string cfg = s.write("tiny.toml", corridor("tiny", 5));
  const std::string dir = s.file("b");
  ASSERT_EQ(sbb("batch -q -c " + cfg + " --seeds 1-2 --dir " + dir + " --jobs 2 --threads 1").code, 0);
  fs::copy_file(dir + "/tiny-seed1.h5", s.file("ref1.h5"));
  // Nothing to do: no trial starts again.
  Result again = sbb("batch -q -c " + cfg + " --seeds 1-2 --dir " + dir + " --threads 1");
  ASSERT_EQ(again.code, 0) << again.output;
  for (const batch::Trial& t : batch::read_manifest(dir).trials) EXPECT_EQ(t.attempts, 1);
  // A damaged run file of a done trial: the trial runs again, to the same end.
  const auto size = fs::file_size(dir + "/tiny-seed1.h5");
  fs::resize_file(dir + "/tiny-seed1.h5", size / 2);
  Result dry = sbb("batch -c " + cfg + " --seeds 1-2 --dir " + dir + " --dry-run");
  ASSERT_EQ(dry.code, 0) << dry.output;
  EXPECT_TRUE(has(dry, "tiny seed 1: restart: its run file is damaged")) << dry.output;
  EXPECT_TRUE(has(dry, "tiny seed 2: done, run file checked")) << dry.output;
  Result repair = sbb("batch -q -c " + cfg + " --seeds 1-2 --dir " + dir + " --threads 1");
  ASSERT_EQ(repair.code, 0) << repair.output;
  batch::Manifest m = batch::read_manifest(dir);
  EXPECT_EQ(m.find("tiny", 1)->attempts, 2);
  EXPECT_EQ(m.find("tiny", 2)->attempts, 1);
  expect_same_run(dir + "/tiny-seed1.h5", s.file("ref1.h5"));
  // More seeds extend the batch.
  Result more = sbb("batch -q -c " + cfg + " --seeds 1-3 --dir " + dir + " --threads 1");
  ASSERT_EQ(more.code, 0) << more.output;
  EXPECT_EQ(batch::read_manifest(dir).trials.size(), 3u);
}

// Starts `sbb batch ARGS` and SIGKILLs it after `delay`.
void kill_batch_after(const std::string& args, std::chrono::milliseconds delay) {
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string cmd = kSbb + " " + args + " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

TEST(Batch, KilledWithSigkillAtAnyMomentAndStartedAgainEndsAsAnUninterruptedBatch) {
  Scratch s;
  const std::string cfg = s.write("tiny.toml", corridor("tiny", 25));
  const std::string args = "-c " + cfg + " --seeds 1-3 --jobs 2 --threads 1 --dir ";
  ASSERT_EQ(sbb("batch -q " + args + s.file("whole")).code, 0);
  // Killed at several moments: while starting, during trials, near their ends.
  for (int ms : {40, 400, 900, 1500}) {
    kill_batch_after("batch -q " + args + s.file("killed"), std::chrono::milliseconds(ms));
  }
  Result end = sbb("batch -q " + args + s.file("killed"));
  ASSERT_EQ(end.code, 0) << end.output;
  batch::Manifest m = batch::read_manifest(s.file("killed"));
  ASSERT_EQ(m.trials.size(), 3u);
  int restarted = 0;
  for (const batch::Trial& t : m.trials) {
    EXPECT_EQ(t.state, batch::TrialState::done) << t.seed;
    restarted += t.attempts > 1 ? 1 : 0;
    expect_same_run(s.file("killed/" + t.run_file()), s.file("whole/" + t.run_file()));
  }
  EXPECT_GT(restarted, 0) << "no trial was interrupted: the kills came too late to test anything";
}

TEST(Batch, AFailingTrialDoesNotStopTheOthersAndIsNamed) {
  Scratch s;
  const std::string good = s.write("good.toml", corridor("good", 3));
  // Loads, but its trials fail: the run file it takes level 0 from is missing.
  const std::string broken = s.write(
      "broken.toml", "[run]\nname = \"broken\"\n[domain]\nname = \"corridor\"\n"
                     "[sbb]\npsize = 12\npgap = 4\nhsize = 12\nhgap = 6\n"
                     "[evaluation]\nvalidation = 20\ntest = 20\n"
                     "[[phase]]\nlevel = \"load\"\nfrom = \"missing-{seed}.h5\"\n"
                     "[[phase]]\nlevel = \"new\"\ngenerations = 3\n");
  const std::string dir = s.file("b");
  Result r = sbb("batch -c " + broken + " -c " + good + " --seeds 1-2 --jobs 2 --threads 1 --dir " + dir);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(has(r, "2 trial(s) failed")) << r.output;
  EXPECT_TRUE(has(r, "broken seed 1: exit code 2: ")) << r.output;
  EXPECT_TRUE(has(r, "missing-1.h5")) << r.output;
  batch::Manifest m = batch::read_manifest(dir);
  EXPECT_EQ(m.find("good", 1)->state, batch::TrialState::done);
  EXPECT_EQ(m.find("good", 2)->state, batch::TrialState::done);
  EXPECT_EQ(m.find("broken", 2)->state, batch::TrialState::failed);
  EXPECT_NE(m.find("broken", 2)->reason.find("logs/broken-seed2.log"), std::string::npos);
  // Again: the failed trials are retried once, the done ones left alone.
  Result again = sbb("batch -q -c " + broken + " -c " + good + " --seeds 1-2 --threads 1 --dir " + dir);
  EXPECT_EQ(again.code, 1) << again.output;
  m = batch::read_manifest(dir);
  EXPECT_EQ(m.find("broken", 1)->attempts, 2);
  EXPECT_EQ(m.find("good", 1)->attempts, 1);
}

TEST(Batch, BadInputIsRefusedBeforeAnythingInDirIsTouched) {
  Scratch s;
  const std::string cfg = s.write("tiny.toml", corridor("tiny", 2));
  const std::string fresh = s.file("fresh");
  struct Case {
    std::string args, message;
  };
  const std::string bad_cfg = s.write("bad.toml", corridor("bad", 2) + "colour = 3\n");
  const std::string twin = s.write("twin.toml", corridor("tiny", 3));
  s.write("a_file", "x");
  for (const Case& c : std::vector<Case>{
           {"-c " + bad_cfg + " --seeds 1 --dir " + fresh, "bad.toml:22:10: phase[1].colour: unknown key"},
           {"-c " + cfg + " --seeds 1-x --dir " + fresh, "--seeds \"1-x\""},
           {"-c " + cfg + " --seeds 3-1 --dir " + fresh, "the range 3-1 is empty"},
           {"-c " + cfg + " --seeds 1 --jobs 0 --dir " + fresh, "--jobs must be >= 1"},
           {"-c " + cfg + " -c " + twin + " --seeds 1 --dir " + fresh, "the same run files"},
           {"-c " + cfg + " --seeds 1 --dir " + s.file("a_file") + "/sub", "cannot be created"},
           {"-c " + cfg + " --seeds 1 --dir /proc/sbb-batch", "cannot be created"},
           {"-c " + cfg + " --seeds 1 --set sbb.omega=1 --dir " + fresh, "--set sbb.omega"},
       }) {
    Result r = sbb("batch " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(has(r, c.message)) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(fresh)) << c.args;
  }
  // A DIR holding a batch of another experiment: the difference is named and
  // the manifest is left as it was.
  const std::string dir = s.file("b");
  ASSERT_EQ(sbb("batch -q -c " + cfg + " --seeds 1 --threads 1 --dir " + dir).code, 0);
  const std::string before = read_text(dir + "/batch.toml");
  Result set = sbb("batch -c " + cfg + " --seeds 1 --set sbb.omega=12 --dir " + dir);
  EXPECT_EQ(set.code, 2);
  EXPECT_TRUE(has(set, "holds a batch of another experiment")) << set.output;
  EXPECT_TRUE(has(set, "config \"tiny\": sbb.omega: 10 in the batch, 12 now")) << set.output;
  s.write("tiny.toml", corridor("tiny", 4));  // the config file itself changed
  Result edited = sbb("batch -c " + cfg + " --seeds 1 --dir " + dir);
  EXPECT_EQ(edited.code, 2);
  EXPECT_TRUE(has(edited, "phase.0.generations: 2 in the batch, 4 now")) << edited.output;
  EXPECT_EQ(read_text(dir + "/batch.toml"), before);
}

TEST(Batch, StatusPrintsTheManifestAsATableOrJson) {
  Scratch s;
  const std::string cfg = s.write("tiny.toml", corridor("tiny", 2));
  const std::string dir = s.file("b");
  ASSERT_EQ(sbb("batch -q -c " + cfg + " --seeds 4,7 --threads 1 --dir " + dir).code, 0);
  Result table = sbb("batch --status " + dir);
  ASSERT_EQ(table.code, 0) << table.output;
  EXPECT_TRUE(has(table, "2 trials: 2 done")) << table.output;
  Result js = sbb("batch --status " + dir + " --json");
  ASSERT_EQ(js.code, 0) << js.output;
  nlohmann::json j = nlohmann::json::parse(js.output);
  ASSERT_EQ(j["trials"].size(), 2u);
  EXPECT_EQ(j["trials"][1]["seed"], 7);
  EXPECT_EQ(j["trials"][1]["state"], "done");
  EXPECT_EQ(j["trials"][1]["test"]["points"], 20);
  // Issue 20: the keys batch.toml has (docs/batch.md lists them).
  EXPECT_EQ(j["format"], 1);
  EXPECT_EQ(j["seeds"], "4,7");
  ASSERT_EQ(j["configs"].size(), 1u);
  EXPECT_GT(j["configs"][0]["expected_cost"].get<double>(), 0.0);
  EXPECT_EQ(sbb("batch --status " + s.file("nothing")).code, 2);
}

// Issue 20: --generations caps each phase, so configs with fewer phases get
// fewer generations in all; the batch says so per config.
TEST(Batch, TheGenerationCapIsSaidPerConfig) {
  Scratch s;
  std::string one_phase = corridor("mono", 7);
  one_phase = one_phase.substr(0, one_phase.rfind("[[phase]]"));  // its first phase only
  const std::string mono = s.write("mono.toml", one_phase);
  const std::string two = s.write("two.toml", corridor("two", 7));
  Result r = sbb("batch -c " + mono + " -c " + two + " --seeds 1 --generations 3 --dry-run --dir " +
                 s.file("b"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "config \"mono\": --generations 3 caps each of its 1 phase(s): 3 = 3 "
                     "generations a trial (7 without the cap)")) << r.output;
  EXPECT_TRUE(has(r, "config \"two\": --generations 3 caps each of its 2 phase(s): 3 + 3 = 6 "
                     "generations a trial (14 without the cap)")) << r.output;
  Result uncapped = sbb("batch -c " + mono + " --seeds 1 --dry-run --dir " + s.file("c"));
  EXPECT_FALSE(has(uncapped, "caps each")) << uncapped.output;
}

TEST(Batch, OverMpiRanksEqualsTheLocalBatch) {
  Scratch s;
  const std::string cfg = s.write("tiny.toml", corridor("tiny", 4));
  const std::string args = "batch -q -c " + cfg + " --seeds 1-4 --jobs 1 --threads 1 --dir ";
  ASSERT_EQ(sbb(args + s.file("local")).code, 0);
  Result mpi = shell(std::string(MPIEXEC) + " --oversubscribe -np 3 " + kSbb + " " + args + s.file("mpi"));
  ASSERT_EQ(mpi.code, 0) << mpi.output;
  batch::Manifest m = batch::read_manifest(s.file("mpi"));
  ASSERT_EQ(m.trials.size(), 4u);
  std::set<std::string> ranks;
  for (const batch::Trial& t : m.trials) {
    EXPECT_EQ(t.state, batch::TrialState::done);
    ranks.insert(t.where.substr(t.where.find("rank")));
    expect_same_run(s.file("mpi/" + t.run_file()), s.file("local/" + t.run_file()));
  }
  EXPECT_GE(ranks.size(), 2u) << "the trials did not spread over the ranks";
}

}  // namespace

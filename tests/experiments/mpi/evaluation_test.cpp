// tests/experiments/mpi/evaluation_test.cpp: one trial over MPI ranks
// (`mpirun --oversubscribe -np N sbb run`) against the one-process run: the
// same final state (fingerprint), the same generations and the same
// champion results, for 1, 2 and 3 ranks x 1 and 2 threads, on the corridor
// and the truck, and with a single OpenMP thread per rank; and a rank that
// dies stops the run with a message and the last checkpoint intact, from
// which --resume ends as the one-process run.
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
#include <sstream>
#include <string>
#include <thread>

#include "runfile/run_file.h"
#include "sbb/population.h"
#include "tests/support/scratch.h"
#include "tests/support/shell.h"

namespace {

namespace fs = std::filesystem;

class Environment : public ::testing::Environment {
 public:
  void SetUp() override {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // CI runs as root
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMP_NUM_THREADS", "1", 1);         // and --threads on every run
  }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new Environment);

using Result = sbb::testing::ShellResult;
using sbb::testing::shell;

const std::string kSbb = std::string(SBB_BINARY_DIR) + "/bin/sbb";
const std::string kMpirun = std::string(MPIEXEC) + " --oversubscribe";

// A fresh folder for one test, removed at the end.
class Scratch : public sbb::testing::ScratchDir {
 public:
  Scratch() : ScratchDir("sbb-mpi-test") {}
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path() / name) << text;
    return file(name);
  }
};

// Two phases (a level freezes; level 1 plays meta actions through it),
// training episodes logged every third generation (those stay on rank 0).
std::string corridor(int generations) {
  return "[run]\nname = \"c\"\ncheckpoint_every = 2\nlog_training_every = 3\n"
         "[domain]\nname = \"corridor\"\n"
         "[sbb]\npsize = 12\npgap = 4\nhsize = 12\nhgap = 6\n"
         "[evaluation]\nvalidation = 20\ntest = 20\n"
         "[[phase]]\nlevel = \"new\"\ngenerations = " + std::to_string(generations) +
         "\npoints = \"start_goal\"\n"
         "[[phase]]\nlevel = \"new\"\ngenerations = " + std::to_string(generations) +
         "\npoints = \"start\"\n";
}

const std::string kTruck = std::string("-c ") + SBB_SOURCE_DIR +
                           "/experiments/truck/quick.toml --generations 3 --set sbb.psize=12 "
                           "--set sbb.pgap=4 --set sbb.hsize=12 --set sbb.hgap=6 "
                           "--set evaluation.validation=10 --set evaluation.test=10";

void expect_same_run(const std::string& a, const std::string& b) {
  SCOPED_TRACE(a + " vs " + b);
  runfile::RunFile fa = runfile::RunFile::open(a), fb = runfile::RunFile::open(b);
  ASSERT_TRUE(fa.info().complete);
  ASSERT_TRUE(fb.info().complete);
  EXPECT_EQ(sbb::fingerprint(*fa.load_checkpoint()), sbb::fingerprint(*fb.load_checkpoint()));
  auto ga = fa.generations(), gb = fb.generations();
  ASSERT_EQ(ga.size(), gb.size());
  for (size_t i = 0; i < ga.size(); ++i) {
    EXPECT_EQ(ga[i].host_shared, gb[i].host_shared) << i;
    EXPECT_EQ(ga[i].episodes, gb[i].episodes) << i;
    EXPECT_EQ(ga[i].steps, gb[i].steps) << i;
  }
  EXPECT_EQ(fa.info().episodes, fb.info().episodes);  // the training episodes logged
  runfile::ChampionRecord ca = fa.champion(), cb = fb.champion();
  EXPECT_EQ(ca.host_id, cb.host_id);
  EXPECT_EQ(ca.validation.outcomes, cb.validation.outcomes);
  EXPECT_EQ(ca.test.outcomes, cb.test.outcomes);
}

// Runs `args` on 1, 2 and 3 ranks x 1 and 2 threads; all equal the
// one-process, one-thread run.
void every_shape_equals_one_process(const Scratch& s, const std::string& args) {
  const std::string reference = s.file("ref.h5");
  Result ref = shell(kSbb + " run " + args + " --threads 1 --quiet --out " + reference);
  ASSERT_EQ(ref.code, 0) << ref.output;
  for (int ranks : {1, 2, 3})
    for (int threads : {1, 2}) {
      if (ranks == 1 && threads == 1) continue;
      char name[32];
      std::snprintf(name, sizeof name, "r%dt%d.h5", ranks, threads);
      const std::string out = s.file(name);
      const std::string launcher = ranks == 1 ? "" : kMpirun + " -np " + std::to_string(ranks) + " ";
      Result r = shell(launcher + kSbb + " run " + args + " --threads " + std::to_string(threads) +
                       " --out " + out);
      ASSERT_EQ(r.code, 0) << r.output;
      if (ranks > 1) {
        EXPECT_NE(r.output.find("mpi: " + std::to_string(ranks) + " ranks"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("mpi: " + std::to_string(ranks) + " ranks, 0 distributed"), std::string::npos)
            << "no generation was distributed\n" << r.output;
        // Every rank was handed jobs.
        const std::string tag = "mpi: jobs played per rank:";
        const size_t at = r.output.find(tag);
        ASSERT_NE(at, std::string::npos) << r.output;
        std::istringstream played(r.output.substr(at + tag.size()));
        for (int k = 0; k < ranks; ++k) {
          int64_t n = 0;
          ASSERT_TRUE(played >> n) << r.output;
          EXPECT_GT(n, 0) << "rank " << k << " played no job\n" << r.output;
        }
      }
      expect_same_run(out, reference);
    }
}

TEST(DistributedRun, CorridorEqualsTheOneProcessRunForAnyRanksAndThreads) {
  Scratch s;
  every_shape_equals_one_process(s, "-c " + s.write("c.toml", corridor(5)));
}

TEST(DistributedRun, TruckEqualsTheOneProcessRunForAnyRanksAndThreads) {
  Scratch s;
  every_shape_equals_one_process(s, kTruck);
}

// Each rank runs its jobs on worker threads beside a talker thread; where
// OpenMP gives only one thread (OMP_THREAD_LIMIT=1), the talker plays the
// jobs itself between messages, with the same results.
TEST(DistributedRun, WithASingleOpenMpThreadPerRankTheTalkerPlaysTheJobs) {
  Scratch s;
  const std::string cfg = s.write("c.toml", corridor(4));
  const std::string reference = s.file("ref.h5"), out = s.file("n3.h5");
  Result ref = shell(kSbb + " run -c " + cfg + " --threads 1 --quiet --out " + reference);
  ASSERT_EQ(ref.code, 0) << ref.output;
  Result r = shell("OMP_THREAD_LIMIT=1 " + kMpirun + " -x OMP_THREAD_LIMIT -np 3 " + kSbb + " run -c " +
                   cfg + " --threads 2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("mpi: jobs played per rank:"), std::string::npos) << r.output;
  expect_same_run(out, reference);
}

// The pid of MPI rank `rank` among the children of `launcher`.
pid_t find_rank(pid_t launcher, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string pid, comm, state;
    long ppid = 0;
    if (!(stat >> pid >> comm >> state >> ppid) || ppid != launcher) continue;
    std::ifstream env(e.path() / "environ", std::ios::binary);
    std::stringstream ss;
    ss << env.rdbuf();
    for (std::string v; std::getline(ss, v, '\0');)
      if (v == want) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

TEST(DistributedRun, ARankThatDiesStopsTheRunWithAMessageAndItsLastCheckpointIntact) {
  Scratch s;
  const std::string cfg = s.write("c.toml", corridor(40));
  const std::string out = s.file("run.h5"), log = s.file("run.log");
  // The job goes on when a rank dies (--enable-recovery), so rank 0 must
  // notice by itself: within SBB_MPI_RANK_TIMEOUT seconds.
  pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    ::setenv("SBB_MPI_RANK_TIMEOUT", "3", 1);
    const std::string cmd = "exec " + kMpirun + " --enable-recovery -x SBB_MPI_RANK_TIMEOUT -np 3 " +
                            kSbb + " run -c " + cfg + " --threads 1 --out " + out + " >" + log + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill rank 1 once the run has checkpointed.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int64_t checkpoint = -1;
  while (checkpoint < 4 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      if (fs::exists(out)) checkpoint = runfile::RunFile::open(out).info().checkpoint_generation;
    } catch (const std::exception&) {
    }
  }
  ASSERT_GE(checkpoint, 4) << "the run never checkpointed";
  const pid_t rank1 = find_rank(launcher, 1);
  ASSERT_GT(rank1, 0);
  ::kill(rank1, SIGKILL);
  // The run must stop by itself (the timeout, then MPI_Abort).
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 300 && done == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    done = ::waitpid(launcher, &status, WNOHANG);
  }
  if (done == 0) {
    ::kill(launcher, SIGKILL);
    ::waitpid(launcher, &status, 0);
    FAIL() << "the run did not stop after rank 1 died";
  }
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("sbb: error: rank 1 "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("sbb run --resume"), std::string::npos) << text.str();
  // The last checkpoint is intact, and the run continues from it (on two
  // ranks) to the end of the uninterrupted one-process run.
  runfile::RunFile file = runfile::RunFile::open(out);
  EXPECT_FALSE(file.info().complete);
  EXPECT_GE(file.info().checkpoint_generation, checkpoint);
  ASSERT_TRUE(file.load_checkpoint().has_value());
  Result resumed = shell(kMpirun + " -np 2 " + kSbb + " run --resume " + out + " --threads 1 --quiet");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  const std::string reference = s.file("ref.h5");
  Result ref = shell(kSbb + " run -c " + cfg + " --threads 1 --quiet --out " + reference);
  ASSERT_EQ(ref.code, 0) << ref.output;
  expect_same_run(out, reference);
}

}  // namespace

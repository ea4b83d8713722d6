// tests/experiments/batch/manifest_test.cpp: batch.toml written and read
// back, seed lists, configuration differences, progress lines.
#include "experiments/batch/manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/batch/local_runner.h"
#include "experiments/cli/progress.h"
#include "tests/support/scratch.h"

namespace batch {
namespace {

TEST(Seeds, TheThreeFormsAndMixes) {
  EXPECT_EQ(parse_seeds("5"), (std::vector<uint64_t>{5}));
  EXPECT_EQ(parse_seeds("1-4"), (std::vector<uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(parse_seeds("1,3,9"), (std::vector<uint64_t>{1, 3, 9}));
  EXPECT_EQ(parse_seeds("9,1-3,2"), (std::vector<uint64_t>{1, 2, 3, 9}));  // sorted, unique
  EXPECT_EQ(parse_seeds("1-60").size(), 60u);
  EXPECT_EQ(format_seeds({1, 2, 3, 7, 9, 10}), "1-3,7,9-10");
  EXPECT_EQ(format_seeds(parse_seeds("1-60")), "1-60");
}

TEST(Seeds, UnreadableListsAreRefusedQuotingTheText) {
  for (const char* bad : {"", "x", "1-", "-3", "5-2", "1,,2", "1,", "1.5", "1 2", "+3"}) {
    try {
      parse_seeds(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--seeds \"") + bad + "\""), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("1-60"), std::string::npos) << e.what();
    }
  }
}

Manifest sample() {
  Manifest m;
  m.command = "sbb batch --config a.toml --seeds 1-2 --dir \"x y\"";
  m.sets = {"sbb.omega=12", "run.name=\"q\""};
  m.generation_cap = 5;
  ConfigEntry c;
  c.name = "tiny";
  c.file = "a.toml";
  c.effective = "[run]\nname = 'tiny'\nseed = 1\n\n[sbb]\nomega = 12\n";
  c.generations = 40;
  c.expected_cost = 1234.5;
  m.configs.push_back(c);
  Trial done;
  done.config = "tiny";
  done.seed = 1;
  done.state = TrialState::done;
  done.attempts = 1;
  done.champion_host = 77;
  done.validation_solved = 9;
  done.validation_points = 20;
  done.validation_mean_G = 0.1 + 0.2;  // not a short decimal: must read back exactly
  done.test_solved = 5;
  done.test_points = 20;
  done.test_mean_G = 1.0 / 3.0;
  done.seconds = 12.25;
  done.where = "node7 rank 2";
  Trial failed;
  failed.config = "tiny";
  failed.seed = 2;
  failed.state = TrialState::failed;
  failed.attempts = 2;
  failed.reason = "exit code 2: \"x\" \\ broken\nsecond line";
  failed.where = "node1";
  Trial running;
  running.config = "tiny";
  running.seed = 3;
  running.state = TrialState::running;
  running.attempts = 1;
  running.phase = 2;
  running.generation = 13;
  m.trials = {done, failed, running};
  return m;
}

TEST(Manifest, ReadsBackWhatItWrites) {
  Manifest m = sample();
  Manifest r = manifest_from_toml(to_toml(m), "test");
  EXPECT_EQ(r.command, m.command);
  EXPECT_EQ(r.sets, m.sets);
  EXPECT_EQ(r.generation_cap, 5);
  ASSERT_EQ(r.configs.size(), 1u);
  EXPECT_EQ(r.configs[0].effective, m.configs[0].effective);
  EXPECT_EQ(r.configs[0].expected_cost, 1234.5);
  ASSERT_EQ(r.trials.size(), 3u);
  EXPECT_EQ(r.trials[0].state, TrialState::done);
  EXPECT_EQ(r.trials[0].validation_mean_G, 0.1 + 0.2);
  EXPECT_EQ(r.trials[0].test_mean_G, 1.0 / 3.0);
  EXPECT_EQ(r.trials[0].champion_host, 77);
  EXPECT_EQ(r.trials[0].where, "node7 rank 2");
  EXPECT_EQ(r.trials[1].state, TrialState::failed);
  EXPECT_EQ(r.trials[1].reason, m.trials[1].reason);
  EXPECT_EQ(r.trials[1].attempts, 2);
  EXPECT_EQ(r.trials[2].state, TrialState::running);
  EXPECT_EQ(r.trials[2].phase, 2);
  EXPECT_EQ(r.trials[2].generation, 13);
  EXPECT_EQ(r.trials[0].run_file(), "tiny-seed1.h5");
}

TEST(Manifest, IsReadableTextWithTheEffectiveConfigurationAsIs) {
  const std::string text = to_toml(sample());
  EXPECT_NE(text.find("[[trial]]\nconfig = \"tiny\"\nseed = 1\nstate = \"done\""), std::string::npos) << text;
  EXPECT_NE(text.find("effective = '''\n[run]\nname = 'tiny'"), std::string::npos) << text;
  EXPECT_NE(text.find("seeds = \"1-3\""), std::string::npos) << text;
}

TEST(Manifest, DamagedManifestsAreRefusedWithTheirPosition) {
  EXPECT_THROW(manifest_from_toml("format = 2\n", "m"), std::runtime_error);
  try {
    manifest_from_toml("format = 1\n[[trial]]\nconfig = \"nope\"\nseed = 1\nstate = \"done\"\n", "m.toml");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("m.toml: trial[0]: config \"nope\""), std::string::npos) << e.what();
  }
  try {
    manifest_from_toml("format = 1\ncommand = \"x\nstate = 1\n", "m.toml");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("m.toml:2:"), std::string::npos) << e.what();
  }
}

TEST(Manifest, WrittenAtomicallyLeavingNoTemporaryFile) {
  const sbb::testing::ScratchDir scratch("sbb-manifest-test");
  const std::filesystem::path& dir = scratch.path();
  write_manifest(dir.string(), sample());
  Manifest first = read_manifest(dir.string());
  EXPECT_FALSE(first.updated.empty());
  Manifest m = sample();
  m.trials.pop_back();
  write_manifest(dir.string(), m);
  EXPECT_EQ(read_manifest(dir.string()).trials.size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir / "batch.toml.tmp"));
}

TEST(Manifest, StatusTableAndJson) {
  std::ostringstream table, json;
  print_status(sample(), table);
  EXPECT_NE(table.str().find("9/20"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("phase 2 gen 13"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("3 trials: 1 done, 1 running, 0 pending, 1 failed"), std::string::npos)
      << table.str();
  print_status_json(sample(), json);
  EXPECT_NE(json.str().find("\"state\": \"failed\""), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"solved\": 9"), std::string::npos) << json.str();
}

TEST(ConfigDifferences, NameTheKeyAndBothValues) {
  const std::string a = "[run]\nname = 'x'\nseed = 1\nthreads = 0\nout = 'a'\n[sbb]\nomega = 8\n[[phase]]\ngenerations = 5\n";
  const std::string b = "[run]\nname = 'x'\nseed = 7\nthreads = 2\nout = 'b'\n[sbb]\nomega = 12\n[[phase]]\ngenerations = 5\n[[phase]]\ngenerations = 3\n";
  EXPECT_TRUE(config_differences(a, a).empty());
  std::vector<std::string> d = config_differences(a, b);
  ASSERT_EQ(d.size(), 2u);  // seed, threads and out are the batch's per-trial keys
  EXPECT_EQ(d[0], "sbb.omega: 8 in the batch, 12 now");
  EXPECT_EQ(d[1], "phase.1.generations: absent in the batch, 3 now");
}

TEST(Progress, ReadsTheRunsProgressLine) {
  int phase = 0;
  int64_t gen = 0;
  // The line `sbb run` prints (experiments/cli/progress.cpp).
  sbb::RunConfig rc;
  rc.phases.resize(2);
  rc.phases[0].generations = 10;
  rc.phases[1].generations = 40;
  std::ostringstream printed;
  cli::Progress progress(rc, printed, false);
  sbb::RunState state;
  state.phase = 1;
  state.phase_generation = 13;
  sbb::GenerationStats st;
  st.phase = 1;
  st.level = 1;
  st.phase_generation = 12;
  progress.on_generation(state, st);
  ASSERT_TRUE(parse_progress(printed.str(), phase, gen)) << printed.str();
  EXPECT_EQ(phase, 2);
  EXPECT_EQ(gen, 13);
  EXPECT_TRUE(parse_progress("phase 2 level 1 gen 13/40  fitness max 0.5 mean 0.1  left 3s", phase, gen));
  EXPECT_EQ(phase, 2);
  EXPECT_EQ(gen, 13);
  EXPECT_FALSE(parse_progress("phase 1/2: new level, 30 generations", phase, gen));
  EXPECT_FALSE(parse_progress("champion: host 3", phase, gen));
}

}  // namespace
}  // namespace batch

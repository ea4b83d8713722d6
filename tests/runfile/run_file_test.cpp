// tests/runfile/run_file_test.cpp: RunFile on small corridor
// runs: the header, a round trip of every dataset, checkpoints and their
// space, levels for load phases, and every kind of bad input (a clear error,
// the file left untouched).
#include "runfile/run_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <set>

#include <filesystem>
#include <fstream>

#include "base/dmath.h"
#include "runfile/h5.h"
#include "runfile/state_io.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

namespace fs = std::filesystem;
using testing::Experiment;
using testing::TempDir;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

using testing::contains;

TEST(RunFile, CreateStoresTheRunsIdentity) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("sub/dir/run.h5");  // folders are created
  RunFile f = RunFile::create(path, e.toml, e.rc, *e.task, "1.2.3-test");
  const RunInfo& i = f.info();
  EXPECT_EQ(i.layout_version, kLayoutVersion);
  EXPECT_EQ(i.program_version, "1.2.3-test");
  EXPECT_EQ(i.run_name, "runfile-test");
  EXPECT_EQ(i.domain, "corridor");
  EXPECT_EQ(i.seed, 11u);
  EXPECT_EQ(i.state_dim, 4);
  EXPECT_EQ(i.raw_dim, 4);
  EXPECT_EQ(i.point_dim, 4);
  EXPECT_EQ(i.num_actions, 4);
  EXPECT_EQ(i.registers, 8);
  EXPECT_EQ(i.path_levels, 2);  // two "new" phases: two levels at most
  ASSERT_EQ(i.schedule.size(), 2u);
  EXPECT_EQ(i.schedule[0].generations, 4);
  EXPECT_EQ(i.schedule[0].mode.points, 1);  // "start_goal"
  EXPECT_EQ(i.schedule[1].mode.points, 0);  // "start"
  EXPECT_EQ(i.schedule[0].points, "start_goal");  // the names too, as configured
  EXPECT_EQ(i.schedule[1].points, "start");
  EXPECT_TRUE(i.schedule == e.rc.phases);  // every field of every phase
  EXPECT_EQ(i.evaluation_seed, 99u);
  EXPECT_EQ(i.test_points, 20);
  EXPECT_EQ(i.generations, 0);
  EXPECT_EQ(i.episodes, 0);
  EXPECT_EQ(i.checkpoint_generation, -1);
  EXPECT_FALSE(i.complete);
  EXPECT_EQ(f.config_text(), e.toml);
  EXPECT_EQ(f.world_text(), "");
  EXPECT_EQ(f.world_name(), "corridor");
  EXPECT_FALSE(f.load_checkpoint().has_value());
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  // The configuration is stored once, as its text (no flattened copy).
  h5::Handle h = h5::open_file(path, false);
  h5::Handle c = h5::open_group(h.id(), "config");
  EXPECT_FALSE(h5::has_attr(c.id(), "sbb.psize"));
}

TEST(RunFile, CreateNeverOverwrites) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  std::ofstream(path) << "precious";
  std::string msg = error_of([&] { RunFile::create(path, e.toml, e.rc, *e.task, "test"); });
  EXPECT_TRUE(contains(msg, "exists")) << msg;
  EXPECT_EQ(testing::read_bytes(path), "precious");
}

TEST(RunFile, CreateRefusesATextThatDoesNotReproduceTheRun) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  sbb::RunConfig rc = e.rc;
  rc.params.omega = 4;  // the text says 5
  const std::string path = dir.file("run.h5");
  std::string msg = error_of([&] { RunFile::create(path, e.toml, rc, *e.task, "test"); });
  EXPECT_TRUE(contains(msg, "[sbb]")) << msg;
  EXPECT_FALSE(fs::exists(path));
}

TEST(RunFile, EveryDatasetRoundTrips) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::Finished run = testing::run_recorded(e, path);
  RunFile f = RunFile::open(path);
  const RunInfo& i = f.info();
  EXPECT_TRUE(i.complete);

  // Per generation: every field of every row, wall time included.
  EXPECT_EQ(i.generations, 7);
  testing::expect_same_stats(run.stats, f.generations(), true);

  // Training episodes (generations 0, 2, 4, 6), then the champion's 20
  // test episodes.
  ASSERT_FALSE(run.records.empty());
  const auto n_train = static_cast<int64_t>(run.records.size());
  ASSERT_EQ(i.episodes, n_train + 20);
  int64_t steps = 0;
  const EpisodeReader log = f.log();
  for (int64_t n = 0; n < n_train; ++n) {
    SCOPED_TRACE("training episode " + std::to_string(n));
    const sbb::TrainingRecord& r = run.records[static_cast<size_t>(n)];
    const LoggedEpisode ep = log.read(n);
    EXPECT_EQ(ep.info.set, EpisodeSet::training);
    EXPECT_EQ(ep.info.generation, r.generation);
    EXPECT_EQ(r.generation % 2, 0);
    EXPECT_EQ(ep.info.host_id, r.host_id);
    EXPECT_EQ(ep.info.point.id, r.point.id);
    EXPECT_EQ(ep.info.point.v, r.point.v);
    EXPECT_EQ(ep.info.seed, 11u);
    EXPECT_EQ(ep.info.mode.points, r.generation < 4 ? 1 : 0);
    EXPECT_TRUE(ep.info.outcome == r.outcome);
    EXPECT_EQ(ep.info.start, steps);
    ASSERT_EQ(ep.info.length, static_cast<int64_t>(r.trace.steps.size()));
    steps += ep.info.length;
    const auto L = static_cast<size_t>(i.path_levels);
    for (size_t t = 0; t < r.trace.steps.size(); ++t) {
      const sbb::TraceStep& ts = r.trace.steps[t];
      EXPECT_TRUE(std::equal(ts.observation.begin(), ts.observation.end(), ep.observations.begin() + 4 * t));
      EXPECT_TRUE(std::equal(ts.raw_state.begin(), ts.raw_state.end(), ep.raw_states.begin() + 4 * t));
      EXPECT_EQ(ep.actions[t], ts.decision.action);
      EXPECT_EQ(ep.rewards[t], ts.step.reward);
      EXPECT_EQ(ep.terminated[t] != 0, ts.step.terminated);
      EXPECT_EQ(ep.truncated[t] != 0, ts.step.truncated);
      const int top = ts.decision.levels - 1;
      EXPECT_EQ(ep.info.level, top);
      EXPECT_EQ(ep.path_host_id[t * L + static_cast<size_t>(top)], r.host_id);
      for (int l = 0; l <= top; ++l) {
        const sbb::LevelChoice& c = ts.decision.choices[static_cast<size_t>(top - l)];
        EXPECT_EQ(ep.path_host[t * L + static_cast<size_t>(l)], c.host);
        EXPECT_EQ(ep.path_symbiont[t * L + static_cast<size_t>(l)], c.symbiont_id);
        EXPECT_EQ(ep.path_bid[t * L + static_cast<size_t>(l)], c.bid);
      }
    }
    EXPECT_TRUE(std::equal(r.trace.final_observation.begin(), r.trace.final_observation.end(),
                           ep.observations.end() - 4));
  }
  for (int64_t n = n_train; n < i.episodes; ++n) {
    const LoggedEpisode ep = log.read(n);
    EXPECT_EQ(ep.info.set, EpisodeSet::test);
    EXPECT_EQ(ep.info.host_id, run.report.host_id);
    EXPECT_EQ(ep.info.point.id, n - n_train);
    EXPECT_EQ(ep.info.seed, 99u);
    EXPECT_TRUE(ep.info.outcome == run.report.test.outcomes[static_cast<size_t>(n - n_train)]);
  }

  // The final section: every level, the champion, the final state.
  const std::vector<const sbb::Level*> levels = policy_levels(run.state);
  const std::vector<sbb::Level> stored = f.final_levels();
  ASSERT_EQ(stored.size(), levels.size());
  ASSERT_EQ(stored.size(), 2u);
  for (size_t l = 0; l < stored.size(); ++l)
    testing::expect_same_level(*levels[l], stored[l], "final level " + std::to_string(l));
  const ChampionRecord c = f.champion();
  EXPECT_EQ(c.level, run.report.level);
  EXPECT_EQ(c.host, run.report.host);
  EXPECT_EQ(c.host_id, run.report.host_id);
  EXPECT_EQ(c.validation.outcomes, run.report.validation.outcomes);
  EXPECT_EQ(c.validation.solved, run.report.validation.solved);
  EXPECT_EQ(c.test.outcomes, run.report.test.outcomes);
  EXPECT_EQ(c.test.mean_G, run.report.test.mean_G);
  EXPECT_EQ(c.validation_solved, run.report.validation_solved);
  EXPECT_EQ(c.validation_mean_G, run.report.validation_mean_G);
  ASSERT_EQ(c.test_points.size(), 20u);
  const auto test = e.task->evaluation_set(sbb::PointSet::test, 20, 99);
  for (size_t k = 0; k < test.size(); ++k) EXPECT_EQ(c.test_points[k].v, test[k].v);
  std::optional<sbb::RunState> last = f.load_checkpoint();
  ASSERT_TRUE(last.has_value());
  testing::expect_same_state(run.state, *last);
}

// --extend rewrites /schedule from its declaration: the last phase longer,
// every other field as it was, the datasets in the order a new file has.
TEST(RunFile, ExtendingRewritesTheScheduleAsDeclared) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path);
  std::vector<std::string> order;
  {
    h5::Handle h = h5::open_file(path, false);
    order = h5::links(h5::open_group(h.id(), "schedule").id());
  }
  RunFile f = RunFile::open(path);
  f.extend_last_phase(5);
  std::vector<sbb::PhaseConfig> expected = e.rc.phases;
  expected.back().generations += 5;
  EXPECT_TRUE(RunFile::open(path).info().schedule == expected);
  EXPECT_EQ(RunFile::open(path).info().schedule.back().generations, 8);
  h5::Handle h = h5::open_file(path, false);
  h5::Handle s = h5::open_group(h.id(), "schedule");
  EXPECT_EQ(h5::links(s.id()), order);
  EXPECT_EQ(order.front(), "level");
  EXPECT_EQ(h5::read_strings(s.id(), "points"), (std::vector<std::string>{"start_goal", "start"}));
  EXPECT_EQ(h5::attr_int(s.id(), "log_training_every"), 2);  // the attributes stay
}

TEST(RunFile, CheckpointsReuseTheSpaceOfTheOldOnes) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  sbb::Learner learner(*e.task, e.rc);
  for (int g = 0; g < 5; ++g) learner.run_generation();
  const std::string path = dir.file("run.h5");
  RunFile f = RunFile::create(path, e.toml, e.rc, *e.task, "test");
  f.checkpoint(learner.state());
  const auto empty = fs::file_size(path);
  for (int k = 0; k < 3; ++k) f.checkpoint(learner.state());
  const auto after4 = fs::file_size(path);
  for (int k = 0; k < 20; ++k) f.checkpoint(learner.state());
  const auto after24 = fs::file_size(path);
  // Twenty more checkpoints of the same state take no more room (without
  // reuse the file would grow by a checkpoint each time).
  EXPECT_LE(after24, after4 + 8192) << "after 1: " << empty << ", 4: " << after4;
  EXPECT_EQ(f.info().checkpoint_generation, 5);
  testing::expect_same_state(learner.state(), *RunFile::open(path).load_checkpoint());
}

TEST(RunFile, TransactionsReplayOntoTheAlternateCopy) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  RunFile f = RunFile::create(path, e.toml, e.rc, *e.task, "test");
  sbb::GenerationStats st;
  f.append_generation(st);  // the session's first: a copy
  EXPECT_FALSE(f.last_commit_replayed());
  EXPECT_TRUE(fs::exists(path + ".alt"));
  EXPECT_TRUE(fs::exists(path + ".lock"));
  st.generation = 1;
  f.append_generation(st);
  EXPECT_TRUE(f.last_commit_replayed());
  // A transaction writes a few kilobytes, whatever the file's size.
  EXPECT_LT(f.last_commit_bytes(), 64u * 1024u);

  // A reader keeps the version it opened, unchanged, while the writer goes
  // on; the writer copies rather than write onto the reader's file.
  {
    h5::Handle reader = h5::open_file(path, false);
    for (int64_t g = 2; g < 5; ++g) {
      st.generation = g;
      f.append_generation(st);
    }
    EXPECT_EQ(h5::dims(reader.id(), "generations/generation").rows, 2u);
    EXPECT_EQ(h5::read_all<int64_t>(reader.id(), "generations/generation"),
              (std::vector<int64_t>{0, 1}));
  }
  st.generation = 5;
  f.append_generation(st);
  EXPECT_TRUE(f.last_commit_replayed());
  RunFile again = RunFile::open(path);
  EXPECT_EQ(again.info().generations, 6);
  std::vector<sbb::GenerationStats> rows = again.generations();
  for (int64_t g = 0; g < 6; ++g) EXPECT_EQ(rows[static_cast<size_t>(g)].generation, g);

  // One writer at a time.
  std::string msg = error_of([&] { again.append_generation(st); });
  EXPECT_TRUE(contains(msg, "in use by another writer")) << msg;
  // The session's scratch files go with it.
  { RunFile gone = std::move(f); }
  EXPECT_FALSE(fs::exists(path + ".alt"));
  EXPECT_FALSE(fs::exists(path + ".lock"));
  EXPECT_EQ(RunFile::open(path).info().generations, 6);
}

TEST(RunFile, LoadLevelsGivesTheFinalLevels) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::Finished run = testing::run_recorded(e, path);
  std::vector<sbb::Level> all = load_levels(path, 0);
  ASSERT_EQ(all.size(), 2u);
  testing::expect_same_level(run.state.frozen[0], all[0], "level 0");
  testing::expect_same_level(run.state.current, all[1], "level 1");
  EXPECT_EQ(load_levels(path, 1).size(), 1u);
  EXPECT_TRUE(contains(error_of([&] { load_levels(path, 3); }), "holds 2 level(s); 3 requested"));
  // The checked loader refuses levels compiled for another register count.
  EXPECT_TRUE(contains(error_of([&] { load_levels(path, 0, *e.task, 4); }), "8 registers"));
  EXPECT_EQ(load_levels(path, 0, *e.task, 8).size(), 2u);

  // An unfinished run has no final levels.
  const std::string partial = dir.file("partial.h5");
  testing::run_recorded(e, partial, 2);
  EXPECT_TRUE(contains(error_of([&] { load_levels(partial, 0); }), "not complete"));
}

TEST(RunFile, ALoadPhaseRunsOnAnotherRunsLevels) {
  TempDir dir;
  Experiment base(testing::kCorridorConfig);
  const std::string from = dir.file("base.h5");
  testing::Finished a = testing::run_recorded(base, from);
  Experiment e(std::string(testing::kCorridorConfig).substr(
                   0, std::string(testing::kCorridorConfig).find("[[phase]]")) +
               "[[phase]]\nlevel = \"load\"\nfrom = \"" + from + "\"\nlevels = 1\n"
               "[[phase]]\nlevel = \"new\"\ngenerations = 2\npoints = \"start\"\n");
  testing::Finished b = testing::run_recorded(e, dir.file("loaded.h5"));
  EXPECT_EQ(RunFile::open(dir.file("loaded.h5")).info().path_levels, 2);  // 1 loaded + 1 new
  ASSERT_EQ(b.state.frozen.size(), 1u);
  // The loaded level, with outcomes and contexts cleared by the learner.
  sbb::Level expected = a.state.frozen[0];
  for (sbb::Host& h : expected.hosts) {
    h.outcomes.clear();
    h.context = {};
  }
  testing::expect_same_level(expected, b.state.frozen[0], "loaded level");
  EXPECT_EQ(b.stats.size(), 2u);
}

TEST(RunFile, ResumingACompleteRunIsRefused) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path);
  RunFile f = RunFile::open(path);
  EXPECT_TRUE(contains(error_of([&] { f.resume(); }), "complete"));
  EXPECT_THROW(f.checkpoint(sbb::RunState{}), std::logic_error);
}

// Issue 26: a run file says what made it, and a run made with another bid
// arithmetic (other bits) is not continued with this one.
TEST(RunFile, ProvenanceSaysWhatMadeTheFile) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  RunFile f = RunFile::create(path, e.toml, e.rc, *e.task, "test");
  EXPECT_EQ(f.info().bid_math, std::string(dmath::name()));
  h5::Handle h = h5::open_file(path, false);
  h5::Handle p = h5::open_group(h.id(), "provenance");
  EXPECT_EQ(h5::attr_string(p.id(), "bid_math"), std::string(dmath::name()));
  EXPECT_EQ(h5::attr_string(p.id(), "engines"), "");  // the corridor has none
  EXPECT_EQ(h5::attr_string(p.id(), "hdf5").rfind("HDF5 1.", 0), 0u);
  EXPECT_FALSE(h5::attr_string(p.id(), "compiler").empty());
  EXPECT_EQ(h5::attr_string(p.id(), "libc").rfind("glibc ", 0), 0u);
  EXPECT_FALSE(h5::attr_string(p.id(), "cpu").empty());
}

TEST(RunFile, ResumingAFileOfAnotherBidArithmeticIsRefused) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path, 2);
  {
    h5::Handle h = h5::open_file(path, true);
    h5::Handle p = h5::open_group(h.id(), "provenance");
    h5::set_attr(p.id(), "bid_math", std::string("glibc-libm"));
  }
  RunFile other = RunFile::open(path);
  EXPECT_EQ(other.info().bid_math, "glibc-libm");
  const std::string msg = error_of([&] { other.resume(); });
  EXPECT_TRUE(contains(msg, "made with the bid arithmetic \"glibc-libm\"")) << msg;
  EXPECT_TRUE(contains(msg, std::string(dmath::name()))) << msg;
  EXPECT_TRUE(contains(bid_math_warning(path, "glibc-libm"), "results may differ"));
  EXPECT_EQ(bid_math_warning(path, std::string(dmath::name())), "");
  // A file from before /provenance: the same refusal, named as such.
  {
    h5::Handle h = h5::open_file(path, true);
    h5::unlink(h.id(), "provenance");
  }
  RunFile older = RunFile::open(path);
  EXPECT_EQ(older.info().bid_math, kBidMathBefore);
  EXPECT_TRUE(contains(error_of([&] { older.resume(); }), "before provenance was recorded"));
}

// Found by the crash soak (docs/reliability.md): `sbb run --resume` of a run
// file another run was still writing said "damaged file", having read the
// row counts of one version and the checkpoint of a newer one.
TEST(RunFile, ResumingAFileAnotherRunWritesNamesTheOtherRun) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path, 2);
  RunFile late = RunFile::open(path);  // sees 2 generation rows
  RunFile writer = RunFile::open(path);
  std::optional<sbb::RunState> state = writer.resume();
  ASSERT_TRUE(state.has_value());
  sbb::GenerationStats st;
  st.generation = state->generation;
  writer.commit_generation(&st, *state, nullptr, true);  // 3 rows, a newer checkpoint
  const std::string msg = error_of([&] { late.resume(); });
  EXPECT_TRUE(contains(msg, "in use by another writer")) << msg;
  // Once the writer has gone, the file resumes from its newest checkpoint.
  { RunFile gone = std::move(writer); }
  RunFile again = RunFile::open(path);
  ASSERT_TRUE(again.resume().has_value());
  EXPECT_EQ(again.info().generations, 3);
}

// --- bad input ----------------------------------------------------------------

struct BadInput : ::testing::Test {
  TempDir dir;
  std::string good;
  void SetUp() override {
    Experiment e(testing::kCorridorConfig);
    good = dir.file("good.h5");
    testing::run_recorded(e, good);
  }
  // A damaged copy of the good file, made by `damage` on its open handle.
  std::string damaged(const std::string& name, const std::function<void(hid_t)>& damage) {
    const std::string path = dir.file(name);
    testing::copy_file(good, path);
    h5::Handle f = h5::open_file(path, true);
    damage(f.id());
    f.close("close");
    return path;
  }
  // Opening `path` fails with a message containing `part`, and leaves the
  // file as it was.
  void expect_refused(const std::string& path, const std::string& part) {
    const std::string before = testing::read_bytes(path);
    std::string msg = error_of([&] { RunFile::open(path); });
    EXPECT_TRUE(contains(msg, part)) << msg;
    EXPECT_TRUE(contains(msg, path)) << msg;
    EXPECT_EQ(testing::read_bytes(path), before);
  }
};

TEST_F(BadInput, AMissingFile) { expect_refused(dir.file("none.h5"), "no such file"); }

TEST_F(BadInput, AFolder) {
  fs::create_directory(dir.file("folder.h5"));
  std::string msg = error_of([&] { RunFile::open(dir.file("folder.h5")); });
  EXPECT_TRUE(contains(msg, "is a folder")) << msg;
}

TEST_F(BadInput, NotHdf5) {
  const std::string path = dir.file("text.h5");
  std::ofstream(path) << "[run]\nname = \"not a run file\"\n";
  expect_refused(path, "not an HDF5 file");
}

TEST_F(BadInput, ATruncatedFile) {
  const std::string path = dir.file("truncated.h5");
  const std::string bytes = testing::read_bytes(good);
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_refused(path, "truncated");
}

TEST_F(BadInput, AnHdf5FileThatIsNoRunFile) {
  const std::string path = dir.file("other.h5");
  h5::create_file(path).close("close");
  expect_refused(path, "not a run file");
}

TEST_F(BadInput, AnotherLayoutVersion) {
  std::string path = damaged("v1.h5", [](hid_t f) { h5::set_attr(f, "layout_version", int64_t{1}); });
  expect_refused(path, "layout version 1; this build reads version 2");
}

TEST_F(BadInput, AMissingDataset) {
  std::string path = damaged("missing.h5", [](hid_t f) { h5::unlink(f, "generations/raw_max"); });
  expect_refused(path, "missing /generations/raw_max");
  path = damaged("missing2.h5", [](hid_t f) { h5::unlink(f, "steps/path_bid"); });
  expect_refused(path, "missing /steps/path_bid");
}

TEST_F(BadInput, AScheduleOfUnequalLengths) {
  // Any of its datasets, numbers or text, shorter or longer than the others.
  std::string path = damaged("short.h5", [](hid_t f) { h5::resize(f, "schedule/load_from", 1); });
  expect_refused(path, "/schedule datasets of unequal lengths (damaged file)");
  path = damaged("long.h5", [](hid_t f) { h5::resize(f, "schedule/generations", 3); });
  expect_refused(path, "/schedule datasets of unequal lengths (damaged file)");
  path = damaged("nomode.h5", [](hid_t f) { h5::unlink(f, "schedule/mode_reward"); });
  expect_refused(path, "missing /schedule/mode_reward");
}

TEST_F(BadInput, ACompleteFileWithoutItsFinalSection) {
  std::string path = damaged("nofinal.h5", [](hid_t f) { h5::unlink(f, "final"); });
  expect_refused(path, "marked complete but missing /final/levels");
}

TEST_F(BadInput, AnEpisodeOutOfRange) {
  RunFile f = RunFile::open(good);
  try {
    f.episode(f.info().episodes);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_TRUE(contains(e.what(), "out of range")) << e.what();
  }
}

}  // namespace
}  // namespace runfile

namespace runfile {
namespace {

TEST(AnalysisRecords, EveryHostOnEveryTestPointAndTheChampionsTree) {
  testing::TempDir dir;
  testing::Experiment e(testing::kCorridorConfig, {"run.test_episodes=3"});
  const std::string path = dir.file("run.h5");
  testing::Finished run = testing::run_recorded(e, path);
  RunFile f = RunFile::open(path);
  // Only the first 3 test points have step-level episodes; all 20 outcomes are stored.
  int64_t test_episodes = 0;
  EpisodeReader log = f.log();
  for (int64_t n = 0; n < log.episodes(); ++n)
    if (log.read(n).info.set == EpisodeSet::test) {
      EXPECT_EQ(log.read(n).info.point.id, test_episodes);
      ++test_episodes;
    }
  EXPECT_EQ(test_episodes, 3);
  EXPECT_EQ(f.champion().test.outcomes.size(), 20u);

  h5::Handle h = h5::open_file(path, false);
  const std::vector<sbb::Level> levels = f.final_levels();
  ASSERT_EQ(levels.size(), 2u);
  for (size_t l = 0; l < levels.size(); ++l) {
    h5::Handle g = h5::open_group(h.id(), "final/levels/level_" + std::to_string(l) + "/test");
    const std::vector<HostPointOutcome> rows = read_table(g.id(), host_test_columns());
    ASSERT_EQ(rows.size(), levels[l].hosts.size() * 20) << "level " << l;
    EXPECT_EQ(rows[21].host, 1);
    EXPECT_EQ(rows[21].point, 1);
    if (static_cast<int>(l) == run.report.level) {  // the champion's rows are its test results
      for (size_t p = 0; p < 20; ++p) {
        EXPECT_TRUE(rows[static_cast<size_t>(run.report.host) * 20 + p].outcome == run.report.test.outcomes[p]);
      }
    }
  }

  // The tree: the champion's members first, each naming a level-0 host
  // whose members follow, each host once.
  h5::Handle t = h5::open_group(h.id(), "final/champion/tree");
  const std::vector<PolicyNode> tree = read_table(t.id(), policy_node_columns());
  const sbb::Host& champion = levels[static_cast<size_t>(run.report.level)].hosts[static_cast<size_t>(run.report.host)];
  ASSERT_GE(tree.size(), champion.members.size());
  std::set<int32_t> named, listed;
  for (size_t k = 0; k < champion.members.size(); ++k) {
    EXPECT_EQ(tree[k].host_id, run.report.host_id);
    EXPECT_EQ(tree[k].symbiont_id, champion.members[k]);
    EXPECT_EQ(tree[k].parent, -1);
    if (run.report.level > 0) named.insert(tree[k].action);
  }
  for (const PolicyNode& n : tree) {
    if (n.parent < 0) continue;
    EXPECT_EQ(n.level, run.report.level - 1);
    EXPECT_EQ(tree[static_cast<size_t>(n.parent)].action, n.host);
    listed.insert(n.host);
    const sbb::Level& lv = levels[static_cast<size_t>(n.level)];
    const sbb::Symbiont& s = lv.symbionts[static_cast<size_t>(sbb::find_symbiont(lv, n.symbiont_id))];
    EXPECT_EQ(n.effective_length, static_cast<int32_t>(s.program.effective.size()));
  }
  EXPECT_EQ(named, listed);
}

// The rows a level's training record must hold: every host of `level` on
// every point of `points`, host-major, as the learner's outcomes say.
std::vector<HostPointOutcome> expected_training_rows(const sbb::Level& level,
                                                     const std::vector<sbb::Point>& points) {
  std::vector<HostPointOutcome> rows;
  for (size_t h = 0; h < level.hosts.size(); ++h)
    for (size_t p = 0; p < points.size(); ++p)
      for (const sbb::PointOutcome& o : level.hosts[h].outcomes)
        if (o.point_id == points[p].id)
          rows.push_back({static_cast<int32_t>(h), static_cast<int32_t>(p), o.outcome});
  return rows;
}

TEST(AnalysisRecords, EachLevelsLastTrainingPoints) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5"), two = dir.file("two.h5");
  testing::Experiment e(testing::kCorridorConfig);
  testing::Finished run = testing::run_recorded(e, path);
  // Level 0 as it stood when phase 1 froze it: a second learner, stopped there.
  sbb::Learner l0(*e.task, e.rc);
  for (int g = 0; g < 4; ++g) l0.run_generation();
  const sbb::RunState& at_freeze = l0.state();
  ASSERT_EQ(at_freeze.phase, 1);
  ASSERT_FALSE(at_freeze.points.empty());

  h5::Handle h = h5::open_file(path, false);
  struct Want {
    const sbb::Level* level;
    const std::vector<sbb::Point>* points;
  };
  const Want want[2] = {{&at_freeze.current, &at_freeze.points}, {&run.state.current, &run.state.points}};
  for (int l = 0; l < 2; ++l) {
    SCOPED_TRACE("level " + std::to_string(l));
    h5::Handle g = h5::open_group(h.id(), "final/levels/level_" + std::to_string(l) + "/training");
    h5::Handle pg = h5::open_group(g.id(), "points");
    const std::vector<sbb::Point> points = read_points(pg.id());
    ASSERT_EQ(points.size(), want[l].points->size());
    for (size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(points[i].id, (*want[l].points)[i].id);
      EXPECT_EQ(points[i].v, (*want[l].points)[i].v);
    }
    const std::vector<HostPointOutcome> rows = read_table(g.id(), host_test_columns());
    const std::vector<HostPointOutcome> expected = expected_training_rows(*want[l].level, points);
    // After a generation every surviving host has met every surviving point.
    ASSERT_EQ(expected.size(), want[l].level->hosts.size() * points.size());
    ASSERT_EQ(rows.size(), expected.size());
    int solved = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i].host, expected[i].host);
      EXPECT_EQ(rows[i].point, expected[i].point);
      EXPECT_TRUE(rows[i].outcome == expected[i].outcome) << "row " << i;
      solved += rows[i].outcome.solved ? 1 : 0;
    }
    EXPECT_GT(solved, 0);  // the corridor's points are easy: some are solved
  }
  EXPECT_EQ(RunFile::open(path).final_levels()[0].hosts.size(), at_freeze.current.hosts.size());
  EXPECT_FALSE(h5::exists(h.id(), "training_points"));  // moved into /final

  // The same record with 2 threads.
  testing::Experiment e2(testing::kCorridorConfig, {"run.threads=2"});
  testing::run_recorded(e2, two);
  testing::expect_same_final_records(path, two, 2);
}

TEST(AnalysisRecords, EachLevelsOwnChampionOnTheValidationSet) {
  testing::TempDir dir;
  const std::string path = dir.file("run.h5");
  testing::Experiment e(testing::kCorridorConfig);
  testing::Finished run = testing::run_recorded(e, path);
  // Every host of each level alone on the validation set, summed and ranked
  // here by the task's rule.
  sbb::Learner learner(*e.task, e.rc, run.state);
  const std::vector<sbb::Point> validation = e.task->evaluation_set(
      sbb::PointSet::validation, e.rc.evaluation.validation, e.rc.evaluation.seed);
  h5::Handle h = h5::open_file(path, false);
  const std::vector<const sbb::Level*> levels = policy_levels(run.state);
  ASSERT_EQ(levels.size(), 2u);
  for (size_t l = 0; l < levels.size(); ++l) {
    SCOPED_TRACE("level " + std::to_string(l));
    std::vector<int> hosts(levels[l]->hosts.size());
    for (size_t k = 0; k < hosts.size(); ++k) hosts[k] = static_cast<int>(k);
    const auto outcomes = sbb::evaluate_set(learner.graph(), static_cast<int>(l), hosts, validation,
                                            e.task->evaluation_mode(), learner.pool());
    std::vector<int32_t> solved;
    std::vector<double> mean_G;
    for (const auto& row : outcomes) {
      int n = 0;
      double sum = 0;
      for (const sbb::Outcome& o : row) {
        n += o.solved ? 1 : 0;
        sum += o.G;
      }
      solved.push_back(n);
      mean_G.push_back(sum / static_cast<double>(row.size()));
    }
    int best = 0;
    for (int k = 1; k < static_cast<int>(solved.size()); ++k) {
      const bool by_solved = e.task->champion_rule() == sbb::ChampionRule::most_solved;
      const auto key = [&](int i) {
        return by_solved ? std::make_pair(static_cast<double>(solved[i]), mean_G[i])
                         : std::make_pair(mean_G[i], static_cast<double>(solved[i]));
      };
      if (key(k) > key(best)) best = k;
    }
    h5::Handle g = h5::open_group(h.id(), "final/levels/level_" + std::to_string(l) + "/validation");
    EXPECT_EQ(h5::read_all<int32_t>(g.id(), "solved"), solved);
    EXPECT_EQ(h5::read_all<double>(g.id(), "mean_G"), mean_G);
    EXPECT_EQ(h5::attr_int(g.id(), "champion"), best);
    if (static_cast<int>(l) == run.report.level) {
      EXPECT_EQ(best, run.report.host);
    }
  }
}

TEST(AnalysisRecords, EachPartCanBeSwitchedOff) {
  testing::TempDir dir;
  testing::Experiment e(testing::kCorridorConfig,
                        {"run.record_host_tests=false", "run.record_policy_tree=false",
                         "run.record_training_points=false", "run.record_level_champions=false"});
  const std::string path = dir.file("run.h5");
  testing::run_recorded(e, path);
  h5::Handle h = h5::open_file(path, false);
  for (const char* part : {"final/levels/level_0/test", "final/champion/tree", "final/levels/level_0/training",
                           "final/levels/level_1/training", "final/levels/level_0/validation",
                           "final/levels/level_1/validation", "training_points"})
    EXPECT_FALSE(h5::exists(h.id(), part)) << part;
  EXPECT_TRUE(h5::exists(h.id(), "final/champion/test"));
}

}  // namespace
}  // namespace runfile

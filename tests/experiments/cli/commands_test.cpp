// tests/experiments/cli/commands_test.cpp: replay and evaluate on a
// logged corridor run: every logged episode reproduced bit for bit (with the
// logged actions and with the logged host), a tampered log caught at the
// first divergence with its size, the commands' output and exit codes, bad
// input; and replay on the engine domains once they are registered.
#include "experiments/cli/commands.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "physics/registry.h"
#include "runfile/h5.h"
#include "sbb/evaluate.h"
#include "sbb/policy.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

namespace fs = std::filesystem;
using testing::Experiment;
using testing::TempDir;

using testing::contains;

struct Logged : ::testing::Test {
  TempDir dir;
  std::string path;
  testing::Finished run;
  void SetUp() override {
    // Training episodes of every generation, so that the log holds hosts
    // that survive into the final levels and hosts that do not.
    Experiment e(testing::kCorridorConfig, {"run.log_training_every=1"});
    path = dir.file("run.h5");
    run = testing::run_recorded(e, path);
  }
};

TEST_F(Logged, EveryEpisodeReplaysBitForBitWithTheLoggedActions) {
  RunFile file = RunFile::open(path);
  std::unique_ptr<RunSetup> setup = rebuild_run(file);
  ASSERT_GT(file.info().episodes, 100);
  const EpisodeReader log = file.log();
  Replayer replayer(file, *setup);
  for (int64_t n = 0; n < file.info().episodes; ++n) {
    const LoggedEpisode e = log.read(n);
    ReplayResult r = replayer.replay(e, n, false);
    ASSERT_TRUE(r.identical()) << "episode " << n << ": " << r.divergence->what << " at step "
                               << r.divergence->step;
    EXPECT_EQ(r.replayed_steps, r.logged_steps);
    EXPECT_TRUE(r.outcome == e.info.outcome);
  }
}

TEST_F(Logged, StoredHostsReplayTheirLoggedDecisions) {
  RunFile file = RunFile::open(path);
  std::unique_ptr<RunSetup> setup = rebuild_run(file);
  int replayed = 0, not_stored = 0;
  const EpisodeReader log = file.log();
  Replayer replayer(file, *setup);
  for (int64_t n = 0; n < file.info().episodes; ++n) {
    const LoggedEpisode ep = log.read(n);
    try {
      ReplayResult r = replayer.replay(ep, n, true);
      EXPECT_TRUE(r.identical()) << "episode " << n << ": " << r.divergence->what;
      ++replayed;
    } catch (const std::runtime_error& e) {
      // A training host removed before the end is not in the file.
      EXPECT_EQ(ep.info.set, EpisodeSet::training);
      EXPECT_TRUE(contains(e.what(), "is not stored")) << e.what();
      ++not_stored;
    }
  }
  EXPECT_GE(replayed, 20);  // at least the champion's test episodes
  EXPECT_GT(not_stored, 0);
}

// A copy of the run file with one value of one step dataset changed.
std::string tamper(const TempDir& dir, const std::string& from, const std::string& dataset,
                   hsize_t row, size_t column, double delta) {
  const std::string path = dir.file("tampered.h5");
  testing::copy_file(from, path);
  h5::Handle f = h5::open_file(path, true);
  h5::Handle g = h5::open_group(f.id(), "steps");
  std::vector<double> v = h5::read_rows<double>(g.id(), dataset, row, 1);
  v.at(column) += delta;
  h5::write_rows(g.id(), dataset, h5::native<double>(), row, 1, v.data());
  f.close("close");
  return path;
}

TEST_F(Logged, ATamperedStateIsTheFirstDivergence) {
  // Episode 0's second step (row 1 of the log): its raw y plus 0.25.
  const std::string bad = tamper(dir, path, "raw_state", 1, 1, 0.25);
  RunFile file = RunFile::open(bad);
  ASSERT_GE(file.episode(0).info.length, 2);
  std::unique_ptr<RunSetup> setup = rebuild_run(file);
  ReplayResult r = replay_episode(file, *setup, 0, false);
  ASSERT_FALSE(r.identical());
  EXPECT_EQ(r.divergence->step, 1);
  EXPECT_EQ(r.divergence->what, "raw_state[1] (y)");
  EXPECT_EQ(r.divergence->size(), 0.25);
  EXPECT_EQ(r.divergence->logged, r.divergence->replayed + 0.25);
  // Every other episode still replays.
  EXPECT_TRUE(replay_episode(file, *setup, 1, false).identical());
}

TEST_F(Logged, ATamperedRewardAndBidAreCaught) {
  {
    const std::string bad = tamper(dir, path, "reward", 0, 0, 1e-12);
    RunFile file = RunFile::open(bad);
    ReplayResult r = replay_episode(file, *rebuild_run(file), 0, false);
    ASSERT_FALSE(r.identical());
    EXPECT_EQ(r.divergence->step, 0);
    EXPECT_EQ(r.divergence->what, "reward");
    EXPECT_NEAR(r.divergence->size(), 1e-12, 1e-15);
  }
  // A bid only matters when the host is re-run: the champion's first test
  // episode, first step, level 0's bid.
  RunFile good = RunFile::open(path);
  const int64_t first_test = good.info().episodes - 20;
  const LoggedEpisode ep = good.episode(first_test);
  const std::string bad = tamper(dir, path, "path_bid", static_cast<hsize_t>(ep.info.start), 0, 0.5);
  RunFile file = RunFile::open(bad);
  std::unique_ptr<RunSetup> setup = rebuild_run(file);
  EXPECT_TRUE(replay_episode(file, *setup, first_test, false).identical());
  ReplayResult r = replay_episode(file, *setup, first_test, true);
  ASSERT_FALSE(r.identical());
  EXPECT_EQ(r.divergence->step, 0);
  EXPECT_EQ(r.divergence->what, "decision at level 0: bid");
  EXPECT_EQ(r.divergence->size(), 0.5);
}

TEST_F(Logged, ReplayCommandReportsAndExits) {
  std::ostringstream out, err;
  EXPECT_EQ(replay_command({path, 3, false, ""}, out, err), kExitOk);
  EXPECT_TRUE(contains(out.str(), "episode 3 of " + path + ": training episode of host"));
  EXPECT_TRUE(contains(out.str(), "every logged state reproduced bit for bit")) << out.str();
  EXPECT_TRUE(contains(err.str(), "context before this training episode was not logged") ||
              err.str().empty());

  const std::string bad = tamper(dir, path, "observation", 0, 0, 1.0);
  out.str("");
  EXPECT_EQ(replay_command({bad, 0, false, ""}, out, err), kExitDiffers);
  EXPECT_TRUE(contains(out.str(), "DIVERGED at step 0: observation[0] (x)")) << out.str();
  EXPECT_TRUE(contains(out.str(), "(difference 1)")) << out.str();
}

TEST_F(Logged, ReplayRefusesBadInput) {
  RunFile file = RunFile::open(path);
  std::ostringstream out, err;
  EXPECT_EQ(replay_command({path, file.info().episodes, false, ""}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "episode " + std::to_string(file.info().episodes) +
                                      " is out of range")) << err.str();
  err.str("");
  EXPECT_EQ(replay_command({path, -1, false, ""}, out, err), kExitError);
  err.str("");
  // The corridor has no world to draw on.
  const std::string png = dir.file("episode.png");
  EXPECT_EQ(replay_command({path, 0, false, png}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "the corridor domain has no world file")) << err.str();
  EXPECT_FALSE(fs::exists(png));
  err.str("");
  EXPECT_EQ(replay_command({dir.file("none.h5"), 0, false, ""}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "no such file")) << err.str();
}

TEST_F(Logged, EvaluateReproducesTheChampion) {
  std::ostringstream out, err;
  EXPECT_EQ(evaluate_command({path, -1, "test", 1}, out, err), kExitOk) << err.str();
  const std::string text = out.str();
  EXPECT_TRUE(contains(text, "host " + std::to_string(run.report.host_id) + ": level 1"));
  EXPECT_TRUE(contains(text, "the champion"));
  EXPECT_TRUE(contains(text, "point,x,y,gx,gy,solved,G,steps,raw_return,reason\n"));
  EXPECT_TRUE(contains(text, "# solved " + std::to_string(run.report.test.solved) + " of 20"));
  EXPECT_TRUE(contains(text, "# matches the stored champion test results: yes"));
  // One CSV row per point: 20 rows after the header.
  std::istringstream lines(text);
  int rows = 0;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#' && line.rfind("point,", 0) != 0) ++rows;
  EXPECT_EQ(rows, 20);

  out.str("");
  EXPECT_EQ(evaluate_command({path, -1, "validation", 2}, out, err), kExitOk);
  EXPECT_TRUE(contains(out.str(), "# solved " + std::to_string(run.report.validation.solved) +
                                      " of 20"));
  EXPECT_TRUE(contains(out.str(), "# matches the stored champion validation results: yes"));
}

TEST_F(Logged, EvaluateAnyStoredHost) {
  // A level-0 host of the frozen level.
  const int64_t id = run.state.frozen[0].hosts[1].id;
  std::ostringstream out, err;
  EXPECT_EQ(evaluate_command({path, id, "test", 1}, out, err), kExitOk) << err.str();
  EXPECT_TRUE(contains(out.str(), "host " + std::to_string(id) + ": level 0, index 1\n"));
  EXPECT_FALSE(contains(out.str(), "matches"));
}

TEST_F(Logged, EvaluateRefusesBadInput) {
  std::ostringstream out, err;
  EXPECT_EQ(evaluate_command({path, 987654321, "test", 1}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "host 987654321 is not in")) << err.str();
  EXPECT_TRUE(contains(err.str(), "level 0: 6 hosts")) << err.str();
  err.str("");
  EXPECT_EQ(evaluate_command({path, -1, "training", 1}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "--points must be validation or test")) << err.str();
  err.str("");
  const std::string text = dir.file("text.h5");
  std::ofstream(text) << "hello";
  EXPECT_EQ(evaluate_command({text, -1, "test", 1}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "not an HDF5 file")) << err.str();
}

TEST(Commands, EvaluateAnUnfinishedRunNeedsAHost) {
  TempDir dir;
  Experiment e(testing::kCorridorConfig);
  const std::string path = dir.file("partial.h5");
  testing::Finished run = testing::run_recorded(e, path, 2);
  std::ostringstream out, err;
  EXPECT_EQ(evaluate_command({path, -1, "test", 1}, out, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "not complete")) << err.str();
  // A host of the checkpoint's population.
  const int64_t id = run.state.current.hosts[0].id;
  EXPECT_EQ(evaluate_command({path, id, "test", 1}, out, err), kExitOk) << err.str();
  EXPECT_TRUE(contains(out.str(), "checkpoint after generation 2"));
}

// --- transfer between plants and worlds (sbb evaluate --plant / --world) -------

// A pinball run evolved on the reference plant, and the same configuration
// on another plant or world, for building independent tasks.
std::string pinball_config(const std::string& plant, const std::string& maze) {
  return "[run]\nname = \"pinball-transfer\"\nseed = 1\nthreads = 2\n[domain]\nname = \"pinball\"\n"
         "world = \"" + std::string(SBB_SOURCE_DIR) + "/data/worlds/" + maze + "\"\nplant = \"" +
         plant + "\"\n[sbb]\npsize = 8\npgap = 2\nhsize = 8\nhgap = 4\n"
         "[evaluation]\nvalidation = 6\ntest = 24\n"
         "[[phase]]\nlevel = \"new\"\ngenerations = 2\npoints = \"start_exit\"\n"
         "[[phase]]\nlevel = \"new\"\ngenerations = 2\npoints = \"start\"\n";
}

struct Transfer : ::testing::Test {
  static inline TempDir* dir = nullptr;
  static inline std::string path;
  static void SetUpTestSuite() {
    dir = new TempDir;
    path = dir->file("reference.h5");
    Experiment e(pinball_config("reference", "pinball_hard.maze"));
    testing::run_recorded(e, path);
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  // sbb evaluate --json with `target`; the parsed object.
  static nlohmann::json evaluate(const TaskOverride& target, const std::string& points = "test") {
    EvaluateOptions o{path, -1, points, 1, target, true};
    std::ostringstream out, err;
    EXPECT_EQ(evaluate_command(o, out, err), kExitOk) << err.str();
    return nlohmann::json::parse(out.str());
  }
  // The stored champion on `points`, evaluated through the library on the
  // task of `text` (a configuration written for that plant and world).
  static std::vector<sbb::Outcome> library(const std::string& text,
                                           const std::vector<sbb::Point>& points) {
    Experiment e(text);
    RunFile file = RunFile::open(path);
    const ChampionRecord c = file.champion();
    const std::vector<sbb::Level> levels = file.final_levels();
    const sbb::Level none;
    const sbb::PolicyGraph graph(levels, none, file.shape());
    sbb::EpisodePool pool(*e.task, 1);
    return sbb::evaluate_set(graph, c.level, {c.host}, points, e.task->evaluation_mode(), pool)[0];
  }
  static ChampionRecord champion() { return RunFile::open(path).champion(); }
};

// Every outcome of the JSON rows equals `expected`, point for point.
void expect_outcomes(const nlohmann::json& j, const std::vector<sbb::Point>& points,
                     const std::vector<sbb::Outcome>& expected) {
  ASSERT_EQ(j["outcomes"].size(), expected.size());
  int solved = 0;
  for (size_t p = 0; p < expected.size(); ++p) {
    const nlohmann::json& row = j["outcomes"][p];
    EXPECT_EQ(row["point"].get<int64_t>(), points[p].id);
    EXPECT_EQ(row["values"][0].get<double>(), points[p].v[0]);
    EXPECT_EQ(row["solved"].get<bool>(), expected[p].solved) << "point " << points[p].id;
    EXPECT_EQ(row["G"].get<double>(), expected[p].G) << "point " << points[p].id;
    EXPECT_EQ(row["steps"].get<int>(), expected[p].steps) << "point " << points[p].id;
    solved += expected[p].solved;
  }
  EXPECT_EQ(j["solved"].get<int>(), solved);
  EXPECT_EQ(j["evaluated"].get<size_t>(), expected.size());
}

TEST_F(Transfer, AnotherPlantGivesWhatATaskConfiguredForItGives) {
  const nlohmann::json j = evaluate({"box2d", ""});
  EXPECT_EQ(j["evolved_on"]["plant"], "reference");
  EXPECT_EQ(j["evolved_on"]["world"], "pinball_hard.maze");
  EXPECT_EQ(j["evaluated_on"]["plant"], "box2d");
  EXPECT_EQ(j["evaluated_on"]["world"], "pinball_hard.maze");
  EXPECT_TRUE(j["transfer"].get<bool>());
  EXPECT_TRUE(j["matches_stored"].is_null());
  EXPECT_EQ(j["skipped"].get<int>(), 0);
  // The stored test points, on a task configured for box2d from the start.
  const ChampionRecord c = champion();
  const auto expected = library(pinball_config("box2d", "pinball_hard.maze"), c.test_points);
  expect_outcomes(j, c.test_points, expected);
  // The two plants do differ on these starts (else the test proves little).
  bool differs = false;
  for (size_t p = 0; p < expected.size(); ++p) differs = differs || !(expected[p] == c.test.outcomes[p]);
  EXPECT_TRUE(differs);

  // The CSV says the same in words.
  std::ostringstream out, err;
  EvaluateOptions o{path, -1, "test", 1, {"box2d", ""}, false};
  EXPECT_EQ(evaluate_command(o, out, err), kExitOk) << err.str();
  EXPECT_TRUE(contains(out.str(), "# evolved on plant reference, world pinball_hard.maze; "
                                  "evaluated on plant box2d, world pinball_hard.maze (a transfer)\n"))
      << out.str();
  EXPECT_TRUE(contains(out.str(), "# solved " + j["solved"].dump() + " of 24,")) << out.str();
  EXPECT_FALSE(contains(out.str(), "matches the stored"));
}

TEST_F(Transfer, TheRunsOwnPlantAndWorldReproduceTheStoredResults) {
  const ChampionRecord c = champion();
  for (const TaskOverride& own :
       {TaskOverride{"reference", ""},
        TaskOverride{"", std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze"}}) {
    const nlohmann::json j = evaluate(own);
    EXPECT_FALSE(j["transfer"].get<bool>());
    EXPECT_TRUE(j["matches_stored"].get<bool>());
    expect_outcomes(j, c.test_points, c.test.outcomes);
    EXPECT_EQ(j["solved"].get<int>(), c.test.solved);
  }
}

TEST_F(Transfer, AnotherMazeKeepsTheValidStartsOnly) {
  const std::string simple = std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_simple.maze";
  const nlohmann::json j = evaluate({"", simple});
  EXPECT_EQ(j["evaluated_on"]["world"], "pinball_simple.maze");
  EXPECT_EQ(j["evaluated_on"]["plant"], "reference");
  EXPECT_TRUE(j["transfer"].get<bool>());
  // The stored starts that fit on the simple maze, by a task of that maze,
  // with its exit.
  Experiment e(pinball_config("reference", "pinball_simple.maze"));
  const ChampionRecord c = champion();
  std::vector<sbb::Point> kept;
  const sbb::Point goal = e.task->evaluation_set(sbb::PointSet::test, 1, 1)[0];
  for (const sbb::Point& p : c.test_points) {
    sbb::Point q = p;
    q.v[2] = goal.v[2];
    q.v[3] = goal.v[3];
    // A valid start of the simple maze, by the task's own rule (itself
    // checked against the maze's geometry in pinball_task_test.cpp).
    std::string why;
    if (e.task->carry_evaluation_point(p, &why)) kept.push_back(q);
  }
  ASSERT_GT(kept.size(), 0u);
  ASSERT_LT(kept.size(), c.test_points.size());
  EXPECT_EQ(j["skipped"].get<size_t>(), c.test_points.size() - kept.size());
  EXPECT_TRUE(contains(j["points"].get<std::string>(), "skipped: not valid starts on pinball_simple.maze"));
  expect_outcomes(j, kept, library(pinball_config("reference", "pinball_simple.maze"), kept));
  // Fresh points are drawn on the new maze: none skipped.
  std::ostringstream out, err;
  EXPECT_EQ(evaluate_command({path, -1, "test", 1, {"", simple}, false}, out, err,
                             [](const sbb::Task& t, std::string& what) {
                               what = "fresh";
                               return t.evaluation_set(sbb::PointSet::test, 5, 9);
                             }),
            kExitOk)
      << err.str();
  EXPECT_TRUE(contains(out.str(), "# solved ")) << out.str();
  EXPECT_TRUE(contains(out.str(), " of 5,")) << out.str();
}

TEST_F(Transfer, BadPlantsAndWorldsAreRefusedClearly) {
  struct Case {
    TaskOverride target;
    std::vector<std::string> says;
  };
  const std::string worlds = std::string(SBB_SOURCE_DIR) + "/data/worlds/";
  const std::string notes = dir->file("notes.txt");
  std::ofstream(notes) << "not a world\n";
  for (const Case& k : std::vector<Case>{
           {{"boxy", ""}, {"--plant boxy", "expected one of", "\"box2d\"", "\"reference\""}},
           {{"", worlds + "thesis.truck"}, {"a truck world, but the run is of domain pinball",
                                             "expected a pinball world file"}},
           {{"", worlds + "missing.maze"}, {"cannot find the world file", "missing.maze"}},
           {{"", notes}, {"not a world file of any domain", "expected a pinball world file"}}}) {
    std::ostringstream out, err;
    EXPECT_EQ(evaluate_command({path, -1, "test", 1, k.target, true}, out, err), kExitError);
    for (const std::string& part : k.says) EXPECT_TRUE(contains(err.str(), part)) << err.str();
    EXPECT_EQ(out.str(), "");  // nothing printed but the error
  }
}

// --- the engine domains, when they are registered -------------------------------

// A world file the domain recognises among data/worlds.
std::string world_for(const physics::Domain& d) {
  const fs::path worlds = fs::path(SBB_SOURCE_DIR) / "data" / "worlds";
  std::error_code ec;
  if (!fs::is_directory(worlds, ec)) return "";
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(worlds)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files)
    if (d.recognizes(p)) return p.string();
  return "";
}

void replay_on(const std::string& name) {
  const physics::Domain* domain = nullptr;
  for (const physics::Domain& d : physics::domains())
    if (d.name == name) domain = &d;
  if (!domain) GTEST_SKIP() << "the " << name << " domain is not registered";
  const std::string world = world_for(*domain);
  if (world.empty()) GTEST_SKIP() << "no " << name << " world file in data/worlds";
  const std::string text = "[run]\nname = \"" + name + "-replay\"\nseed = 3\nthreads = 2\n"
                           "log_training_every = 1\n[domain]\nname = \"" + name +
                           "\"\nworld = \"" + world + "\"\n[sbb]\npsize = 6\npgap = 2\n"
                           "hsize = 6\nhgap = 3\nomega = 4\n[evaluation]\nvalidation = 4\n"
                           "test = 4\n[[phase]]\nlevel = \"new\"\ngenerations = 2\n";
  std::unique_ptr<Experiment> e;
  try {
    e = std::make_unique<Experiment>(text);
  } catch (const std::exception& ex) {
    GTEST_SKIP() << "the " << name << " domain cannot make a task yet: " << ex.what();
  }
  TempDir dir;
  const std::string path = dir.file("run.h5");
  testing::run_recorded(*e, path);
  RunFile file = RunFile::open(path);
  std::unique_ptr<RunSetup> setup = rebuild_run(file);
  EXPECT_FALSE(setup->world_file.empty());
  const EpisodeReader log = file.log();
  Replayer replayer(file, *setup);
  int checked = 0, training = 0;
  for (int64_t n = 0; n < file.info().episodes; ++n) {
    const LoggedEpisode e = log.read(n);
    ReplayResult r = replayer.replay(e, n, false);
    // Training episodes too: their host's context (pinball's budget) is
    // logged with them.
    EXPECT_TRUE(e.info.set != EpisodeSet::training || e.info.context_known);
    training += e.info.set == EpisodeSet::training;
    ++checked;
    EXPECT_TRUE(r.identical()) << name << " episode " << n << ": " << r.divergence->what
                               << " at step " << r.divergence->step << ", difference "
                               << r.divergence->size();
  }
  EXPECT_GE(checked, 4);  // at least the test episodes
  EXPECT_GT(training, 0);
  // The champion's test episodes with its own decisions, and a drawing.
  const int64_t first_test = file.info().episodes - 4;
  EXPECT_TRUE(replay_episode(file, *setup, first_test, true).identical());
  std::ostringstream out, err;
  const std::string svg = dir.file("episode.svg");
  EXPECT_EQ(replay_command({path, first_test, false, svg}, out, err), kExitOk) << err.str();
  EXPECT_TRUE(fs::exists(svg));
}

TEST(Commands, ReplayReproducesPinballEpisodes) { replay_on("pinball"); }
TEST(Commands, ReplayReproducesTruckEpisodes) { replay_on("truck"); }

}  // namespace
}  // namespace runfile

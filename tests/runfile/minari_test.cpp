// tests/runfile/minari_test.cpp: the Minari export read back
// with the HDF5 library: one group per episode with N+1 observations and N
// actions, rewards, terminations and truncations equal to the run file's,
// the metadata file, episode selection, and an existing folder refused with
// nothing written.
#include "runfile/minari.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/cli/commands.h"
#include "runfile/h5.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

namespace fs = std::filesystem;
using testing::Experiment;
using testing::TempDir;

using testing::contains;

struct Exported : ::testing::Test {
  TempDir dir;
  std::string path;
  void SetUp() override {
    Experiment e(testing::kCorridorConfig);
    path = dir.file("run.h5");
    testing::run_recorded(e, path);
  }
};

TEST_F(Exported, EveryEpisodeInMinarisLayout) {
  const std::string out = dir.file("minari");
  RunFile file = RunFile::open(path);
  MinariSummary s = export_minari(file, out, "all");
  EXPECT_EQ(s.episodes, file.info().episodes);
  EXPECT_EQ(s.steps, file.info().steps);
  EXPECT_EQ(s.dataset_id, "sbb/corridor/runfile-test-seed11-v0");

  h5::Handle f = h5::open_file(out + "/data/main_data.hdf5", false);
  std::vector<std::string> groups = h5::links(f.id());
  ASSERT_EQ(static_cast<int64_t>(groups.size()), s.episodes);
  int64_t steps = 0;
  const EpisodeReader log = file.log();
  for (int64_t k = 0; k < s.episodes; ++k) {
    SCOPED_TRACE("episode " + std::to_string(k));
    EXPECT_EQ(groups[static_cast<size_t>(k)], "episode_" + std::to_string(k));  // creation order
    h5::Handle g = h5::open_group(f.id(), "episode_" + std::to_string(k));
    const LoggedEpisode e = log.read(k);
    const auto n = static_cast<hsize_t>(e.info.length);
    EXPECT_EQ(h5::attr_int(g.id(), "id"), k);
    EXPECT_EQ(h5::attr_int(g.id(), "total_steps"), e.info.length);
    EXPECT_EQ(h5::attr_int(g.id(), "sbb_host_id"), e.info.host_id);
    h5::Dims obs = h5::dims(g.id(), "observations");
    EXPECT_EQ(obs.rows, n + 1);
    EXPECT_EQ(obs.cols, 4u);
    EXPECT_EQ(h5::read_all<double>(g.id(), "observations"), e.observations);
    std::vector<int64_t> actions = h5::read_all<int64_t>(g.id(), "actions");
    EXPECT_EQ(std::vector<int32_t>(actions.begin(), actions.end()), e.actions);
    EXPECT_EQ(h5::read_all<double>(g.id(), "rewards"), e.rewards);
    EXPECT_EQ(h5::read_bools(g.id(), "terminations", 0, n), e.terminated);
    EXPECT_EQ(h5::read_bools(g.id(), "truncations", 0, n), e.truncated);
    steps += e.info.length;
  }
  EXPECT_EQ(steps, s.steps);

  std::ifstream meta(out + "/data/metadata.json");
  std::stringstream text;
  text << meta.rdbuf();
  const std::string m = text.str();
  EXPECT_TRUE(contains(m, "\"total_episodes\": " + std::to_string(s.episodes) + ",")) << m;
  EXPECT_TRUE(contains(m, "\"total_steps\": " + std::to_string(s.steps) + ",")) << m;
  EXPECT_TRUE(contains(m, "\"dataset_id\": \"sbb/corridor/runfile-test-seed11-v0\""));
  EXPECT_TRUE(contains(m, "\"data_format\": \"hdf5\""));
  EXPECT_TRUE(contains(m, R"("action_space": "{\"type\": \"Discrete\", \"dtype\": \"int64\", \"start\": 0, \"n\": 4}")"))
      << m;
  EXPECT_TRUE(contains(m, R"("observation_space": "{\"type\": \"Box\", \"dtype\": \"float64\", \"shape\": [4])"))
      << m;
  EXPECT_TRUE(contains(m, "\"minari_version\": \"0.5.0\""));
  // Nothing but the export is left in the folder's parent.
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".partial")) << entry.path();
}

TEST_F(Exported, SelectsTheTestEpisodes) {
  RunFile file = RunFile::open(path);
  MinariSummary s = export_minari(file, dir.file("test-only"), "test");
  EXPECT_EQ(s.episodes, 20);
  h5::Handle f = h5::open_file(dir.file("test-only/data/main_data.hdf5"), false);
  h5::Handle g = h5::open_group(f.id(), "episode_0");
  EXPECT_EQ(h5::attr_string(g.id(), "sbb_set"), "TEST");
  EXPECT_EQ(h5::attr_int(g.id(), "sbb_episode"), file.info().episodes - 20);
}

TEST_F(Exported, AnExistingFolderIsRefusedAndLeftAlone) {
  const std::string out = dir.file("existing");
  fs::create_directory(out);
  std::ofstream(out + "/keep.txt") << "mine";
  std::ostringstream o, err;
  EXPECT_EQ(export_minari_command({path, out, "all"}, o, err), kExitError);
  EXPECT_TRUE(contains(err.str(), out + ": exists")) << err.str();
  std::vector<std::string> inside;
  for (const auto& entry : fs::directory_iterator(out)) inside.push_back(entry.path().filename());
  EXPECT_EQ(inside, std::vector<std::string>{"keep.txt"});
  EXPECT_EQ(testing::read_bytes(out + "/keep.txt"), "mine");
  // An empty folder counts as existing too.
  fs::create_directory(dir.file("empty"));
  EXPECT_EQ(export_minari_command({path, dir.file("empty"), "all"}, o, err), kExitError);
  EXPECT_TRUE(fs::is_empty(dir.file("empty")));
}

TEST_F(Exported, BadArgumentsWriteNothing) {
  std::ostringstream o, err;
  EXPECT_EQ(export_minari_command({path, dir.file("x"), "validation"}, o, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "--episodes must be all, training or test")) << err.str();
  EXPECT_EQ(export_minari_command({dir.file("none.h5"), dir.file("y"), "all"}, o, err), kExitError);
  EXPECT_FALSE(fs::exists(dir.file("x")));
  EXPECT_FALSE(fs::exists(dir.file("y")));
  // A run with no logged episode yet has nothing to export.
  Experiment e(testing::kCorridorConfig, {"run.log_training_every=0"});
  const std::string partial = dir.file("partial.h5");
  testing::run_recorded(e, partial, 1);
  err.str("");
  EXPECT_EQ(export_minari_command({partial, dir.file("z"), "all"}, o, err), kExitError);
  EXPECT_TRUE(contains(err.str(), "no episodes are logged")) << err.str();
  EXPECT_FALSE(fs::exists(dir.file("z")));
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".partial")) << entry.path();
}

}  // namespace
}  // namespace runfile

// tests/physics/pinball/pinball_learning_test.cpp: the learner on the
// thesis's maze (Box2D plant): a short run raises the champion's test count
// above that of the first generation's population.
#include <gtest/gtest.h>

#include "physics/registry.h"
#include "base/config.h"
#include "sbb/run.h"

namespace {

TEST(PinballLearning, ShortRunRaisesTheChampionsTestCount) {
  sbb::Config cfg = sbb::Config::from_string(R"(
[run]
seed = 4
threads = 2
[domain]
name = "pinball"
world = ")" SBB_SOURCE_DIR R"(/data/worlds/pinball_hard.maze"
plant = "box2d"
eval_budget = 2000
[sbb]
psize = 30
pgap = 5
hsize = 30
hgap = 15
omega = 10
[evaluation]
validation = 60
test = 100
[[phase]]
level = "new"
generations = 25
points = "start"
reward = "budget"
)", "pinball_learning");
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  sbb::RunConfig rc = sbb::read_run_config(cfg, *task);
  sbb::Learner learner(*task, rc);
  learner.run_generation();
  sbb::ChampionReport first = learner.select_champion();
  sbb::RunObserver quiet;
  ASSERT_TRUE(learner.run(quiet));
  sbb::ChampionReport last = learner.select_champion();
  // Seen with this seed: 11 -> 28 of 100.
  EXPECT_GE(last.test.solved, first.test.solved + 5)
      << "first " << first.test.solved << ", last " << last.test.solved;
}

}  // namespace

// tests/physics/truck/truck_learning_test.cpp: the learner on the truck
// domain (kinematic plant, thesis world): a short run raises the champion's
// validation reward above the first generation's (with this seed, from
// about 0.019 to 0.028 in 30 generations; the thesis runs 1000 per level).
#include <gtest/gtest.h>

#include "physics/registry.h"
#include "base/config.h"
#include "sbb/run.h"

namespace {

TEST(TruckLearning, ShortRunRaisesTheChampionsValidationReward) {
  sbb::Config cfg = sbb::Config::from_string(R"(
[run]
seed = 4
threads = 2
[domain]
name = "truck"
world = ")" SBB_SOURCE_DIR R"(/data/worlds/thesis.truck"
plant = "kinematic"
[sbb]
omega = 15       # Table 4.2 populations (120, 20, 120, 60)
[evaluation]
validation = 200
test = 200
[[phase]]
level = "new"
generations = 30
points = "start"
reward = "standard"
)", "truck_learning");
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  sbb::RunConfig rc = sbb::read_run_config(cfg, *task);
  sbb::Learner learner(*task, rc);
  learner.run_generation();
  sbb::ChampionReport first = learner.select_champion();
  sbb::RunObserver quiet;
  ASSERT_TRUE(learner.run(quiet));
  sbb::ChampionReport last = learner.select_champion();
  EXPECT_GT(last.validation.mean_G, first.validation.mean_G * 1.2)
      << "first " << first.validation.mean_G << ", last " << last.validation.mean_G;
  EXPECT_EQ(last.test.outcomes.size(), 200u);
}

}  // namespace

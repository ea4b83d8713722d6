// tests/physics/pinball/pinball_domain_test.cpp: the registry entry, as the
// CLI calls it: recognizes, make_task from a [domain] table, check_world's
// summary and errors, draw_world and step.
#include "physics/pinball/pinball_domain.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "worlds/world_error.h"

namespace pinball {
namespace {

namespace fs = std::filesystem;
const std::string kHard = std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze";

fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(SBB_BINARY_DIR) / "test-output" / "pinball_domain";
  fs::create_directories(dir);
  return dir / name;
}

TEST(PinballDomain, Recognizes) {
  physics::Domain d = domain();
  EXPECT_EQ(d.name, "pinball");
  EXPECT_TRUE(d.recognizes("a/b/pinball_hard.maze"));
  EXPECT_TRUE(d.recognizes("pinball_simple_single.cfg"));
  EXPECT_TRUE(d.recognizes("X.MAZE"));
  EXPECT_FALSE(d.recognizes("world.truck"));
  EXPECT_FALSE(d.recognizes("maze"));
}

TEST(PinballDomain, MakeTaskFromTheDomainTable) {
  fs::path cfg_file = scratch("layered.toml");
  {
    std::ofstream f(cfg_file);
    f << "[domain]\nname = \"pinball\"\nworld = \"" << kHard << "\"\nplant = \"reference\"\n";
  }
  sbb::Config cfg = sbb::Config::from_file(cfg_file.string());
  sbb::ConfigTable d = cfg.root().table("domain");
  d.string("name", "");  // the CLI's key
  auto task = domain().make_task(d, cfg);
  d.finish();
  EXPECT_EQ(task->domain(), "pinball");
  EXPECT_EQ(task->world_name(), kHard);
  // The defaults are written into the effective configuration.
  std::string effective = cfg.to_toml();
  EXPECT_NE(effective.find("eval_budget = 10000"), std::string::npos) << effective;
  EXPECT_NE(effective.find("observation = 'raw'"), std::string::npos) << effective;

  auto no_world = sbb::Config::from_string("[domain]\nplant = \"box2d\"\n", "x.toml");
  sbb::ConfigTable t = no_world.root().table("domain");
  EXPECT_THROW(domain().make_task(t, no_world), sbb::ConfigError);

  auto bad_exit = sbb::Config::from_string(
      "[domain]\nworld = \"" + kHard + "\"\nexit = [0.5, 0.9]\n", "y.toml");
  sbb::ConfigTable b = bad_exit.root().table("domain");
  try {
    domain().make_task(b, bad_exit);
    FAIL() << "(0.5, 0.9) is inside an obstacle of the thesis maze";
  } catch (const sbb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("y.toml:3:8: domain.exit: expected a position outside "
                                         "the obstacles"),
              std::string::npos)
        << e.what();
  }
}

TEST(PinballDomain, EveryShippedExperimentsDomainTableBuildsATask) {
  int count = 0;
  // The folder and its families (box2d/, alternate_world/, sensitivity/).
  for (const auto& entry :
       fs::recursive_directory_iterator(fs::path(SBB_SOURCE_DIR) / "experiments" / "pinball")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    sbb::Config cfg = sbb::Config::from_file(entry.path().string());
    sbb::ConfigTable d = cfg.root().table("domain");
    EXPECT_EQ(d.string("name", ""), "pinball");
    auto task = domain().make_task(d, cfg);
    d.finish();  // no [domain] key unknown to the pinball domain
    ASSERT_TRUE(task);
    // The phases name this domain's point routines and reward modes.
    auto routines = task->point_routines();
    for (sbb::ConfigTable& phase : cfg.root().tables("phase")) {
      if (phase.string("level", "new") == "load") continue;
      std::string points = phase.string("points", "");
      EXPECT_NE(std::find(routines.begin(), routines.end(), points), routines.end()) << points;
      EXPECT_EQ(phase.string("reward", ""), "budget");
    }
    ++count;
  }
  // 6 SBB experiments and sarsa.toml; box2d/: 4 styles and sarsa; alternate_world/: 4 styles;
  // sensitivity/: 5 Sarsa files.
  EXPECT_EQ(count, 7 + 5 + 4 + 5);
}

TEST(PinballDomain, CheckWorldPrintsASummary) {
  std::ostringstream out, err;
  domain().check_world(kHard, out, err);
  std::string s = out.str();
  EXPECT_NE(s.find(": a valid pinball maze"), std::string::npos) << s;
  EXPECT_NE(s.find("ball radius  0.015\n"), std::string::npos) << s;
  EXPECT_NE(s.find("target       (0.5, 0.06), radius 0.04\n"), std::string::npos) << s;
  EXPECT_NE(s.find("starts       1: (0.055, 0.95)\n"), std::string::npos) << s;
  EXPECT_NE(s.find("polygons     18 (85 vertices, "), std::string::npos) << s;
  EXPECT_NE(s.find("warnings     0"), std::string::npos) << s;
  EXPECT_EQ(err.str(), "");

  fs::path bad = scratch("bad.maze");
  {
    std::ofstream f(bad);
    f << "ball 0.015\ntarget 0.5 0.06 0.04\npolygon 0.1 0.1 0.2\nfoo\n";
  }
  try {
    domain().check_world(bad, out, err);
    FAIL();
  } catch (const worlds::WorldError& e) {
    EXPECT_EQ(std::string(e.what()),
              bad.string() + ":3: polygon: expected x y pairs, got an odd count of 3 numbers");
  }
  fs::path warn = scratch("warn.maze");
  {
    std::ofstream f(warn);
    // Closed by four border polygons (an open outer wall is a warning too).
    f << "ball 0.015\ntarget 0.5 0.06 0.04\nstart 0.2 0.2\nfoo bar\n"
         "polygon 0 0 1 0 1 0.01 0 0.01\npolygon 0 0.99 1 0.99 1 1 0 1\n"
         "polygon 0 0 0.01 0 0.01 1 0 1\npolygon 0.99 0 1 0 1 1 0.99 1\n";
  }
  std::ostringstream out2, err2;
  domain().check_world(warn, out2, err2);
  EXPECT_NE(err2.str().find(":4: warning: unknown keyword \"foo\""), std::string::npos);
  EXPECT_NE(out2.str().find("warnings     1"), std::string::npos);
}

TEST(PinballDomain, DrawWorld) {
  fs::path png = scratch("hard.png"), svg = scratch("hard.svg");
  fs::remove(png);
  fs::remove(svg);
  domain().draw_world(kHard, png, nullptr);
  domain().draw_world(kHard, svg, nullptr);
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_GT(fs::file_size(svg), 1000u);
}

TEST(PinballDomain, Step) {
  physics::StepOptions o;
  o.world = kHard;
  o.plant = "reference";
  o.start = {0.55, 0.06};
  o.actions = {2, 2, 2, 2};
  std::ostringstream out, err;
  domain().step(o, out, err);
  EXPECT_EQ(out.str().substr(0, 42), "step,action,x,y,xdot,ydot,reward,terminal\n");
  EXPECT_NE(out.str().find("\n3,2,"), std::string::npos);
  EXPECT_EQ(out.str().find("\n4,2,"), std::string::npos);  // stopped at the terminal step

  o.plant = "";  // the default, box2d
  std::ostringstream out2;
  domain().step(o, out2, err);
  EXPECT_NE(out2.str().find("\n3,2,"), std::string::npos);

  o.plant = "bullet";
  EXPECT_THROW(domain().step(o, out, err), std::runtime_error);
  o.plant = "box2d";
  o.start = {0.5};
  EXPECT_THROW(domain().step(o, out, err), std::runtime_error);
  o.start = {0.5, 0.5};
  o.actions = {7};
  EXPECT_THROW(domain().step(o, out, err), std::runtime_error);
}

// Found by step_fuzz (docs/reliability.md): a NaN start was accepted, with a
// warning that the bounds net would move it, and NaN states were printed.
TEST(PinballDomain, StepRefusesAStartThatIsNotFinite) {
  physics::StepOptions o;
  o.world = kHard;
  o.actions = {0, 1};
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    o.start = {bad, 0.5};
    std::ostringstream out, err;
    EXPECT_THROW(domain().step(o, out, err), std::runtime_error) << bad;
    EXPECT_EQ(out.str(), "") << bad;
    o.start = {0.5, bad};
    EXPECT_THROW(domain().step(o, out, err), std::runtime_error) << bad;
  }
}

}  // namespace
}  // namespace pinball

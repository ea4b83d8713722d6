// tests/physics/pinball/step_csv_test.cpp: the `sbb step` CSV: its header
// and first row, values that parse back to the plant's doubles exactly,
// the stop at the terminal step, warnings that do not refuse, errors.
#include "physics/pinball/step_csv.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "physics/pinball/box2d_plant.h"
#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/reference_plant.h"

namespace pinball {
namespace {

std::shared_ptr<const worlds::Maze> hard() {
  return worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze").maze;
}

std::vector<std::vector<std::string>> parse(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::istringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

double num(const std::string& s) {
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  EXPECT_EQ(*end, '\0') << s;
  return v;
}

template <class Plant>
void expect_matches_plant(const std::string& csv, Plant& plant, const worlds::Maze& m,
                          worlds::Vec2 start, const std::vector<int>& actions) {
  auto rows = parse(csv);
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"step", "action", "x", "y", "xdot", "ydot",
                                               "reward", "terminal"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"0", "-1", "0.3", "0.5", "0", "0",
                                               "0", "0"}));
  plant.reset({start.x, start.y, 0, 0});
  for (size_t i = 2; i < rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    ASSERT_EQ(rows[i].size(), 8u);
    const size_t k = i - 2;
    StepResult r = plant.step(actions[k], m.target);
    EXPECT_EQ(rows[i][0], std::to_string(k + 1));
    EXPECT_EQ(rows[i][1], std::to_string(actions[k]));
    // Exactly the plant's doubles (the shortest text that round-trips).
    EXPECT_EQ(num(rows[i][2]), plant.state().x);
    EXPECT_EQ(num(rows[i][3]), plant.state().y);
    EXPECT_EQ(num(rows[i][4]), plant.state().xdot);
    EXPECT_EQ(num(rows[i][5]), plant.state().ydot);
    EXPECT_EQ(num(rows[i][6]), r.reward);
    EXPECT_EQ(rows[i][7], r.terminal ? "1" : "0");
  }
}

TEST(StepCsv, ParsesBackAndMatchesEachPlant) {
  auto m = hard();
  std::vector<int> actions;
  for (int i = 0; i < 120; ++i) actions.push_back((i * 7 + i / 5) % 5);
  const worlds::Vec2 start{0.3, 0.5};
  {
    std::ostringstream out, err;
    write_step_csv(*m, PlantKind::reference, start, actions, out, err);
    EXPECT_EQ(err.str(), "");
    EXPECT_EQ(parse(out.str()).size(), actions.size() + 2);
    ReferencePlant p(*m);
    expect_matches_plant(out.str(), p, *m, start, actions);
  }
  {
    std::ostringstream out, err;
    write_step_csv(*m, PlantKind::box2d, start, actions, out, err);
    Box2dPlant p(*m);
    expect_matches_plant(out.str(), p, *m, start, actions);
  }
}

TEST(StepCsv, StopsAtTheTerminalStep) {
  // Original case 5: from (0.55, 0.06), -x reaches the target at step 3.
  auto m = hard();
  std::vector<int> actions(30, kDecX);
  std::ostringstream out, err;
  write_step_csv(*m, PlantKind::reference, {0.55, 0.06}, actions, out, err);
  auto rows = parse(out.str());
  ASSERT_EQ(rows.size(), 5u);  // header, start, 3 steps
  EXPECT_EQ(rows[4][6], "10000");
  EXPECT_EQ(rows[4][7], "1");
  EXPECT_EQ(rows[3][6], "-5");
  EXPECT_NEAR(num(rows[4][4]), -0.597005, 1e-12);  // the mid-step velocity, no drag
  EXPECT_NE(err.str().find("the remaining 27 action(s) were not run"), std::string::npos);
}

TEST(StepCsv, WarnsButObeys) {
  auto m = hard();
  std::vector<int> actions = {kNone, kDecX};
  struct Case {
    worlds::Vec2 start;
    const char* warning;
  } cases[] = {
      {{0.02, 0.95}, "overlaps an obstacle"},        // original case 10
      {{-0.02, 0.95}, "lies outside the unit square"},  // original case 7
      {{0.005, 0.5}, "is inside an obstacle"},       // inside the left wall
      {{0.5, 0.07}, "is inside the target"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.warning);
    std::ostringstream out, err;
    write_step_csv(*m, PlantKind::reference, c.start, actions, out, err);
    EXPECT_NE(err.str().find(c.warning), std::string::npos) << err.str();
    auto rows = parse(out.str());
    EXPECT_EQ(num(rows[1][2]), c.start.x);  // placed exactly where told
    EXPECT_EQ(num(rows[1][3]), c.start.y);
  }
}

TEST(StepCsv, RejectsActionsOutOfRange) {
  auto m = hard();
  std::ostringstream out, err;
  std::vector<int> actions = {0, 4, 5};
  try {
    write_step_csv(*m, PlantKind::reference, {0.1, 0.5}, actions, out, err);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "action 3 is 5; expected 0 (+x), 1 (+y), 2 (-x), 3 (-y) or 4 (none)");
  }
  EXPECT_EQ(out.str(), "");  // nothing printed before the check
}

TEST(StepCsv, NoActionsGiveTheStartOnly) {
  auto m = hard();
  std::ostringstream out, err;
  write_step_csv(*m, PlantKind::box2d, {0.3, 0.5}, {}, out, err);
  EXPECT_EQ(out.str(), "step,action,x,y,xdot,ydot,reward,terminal\n0,-1,0.3,0.5,0,0,0,0\n");
}

}  // namespace
}  // namespace pinball

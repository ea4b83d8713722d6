// tests/physics/truck/truck_domain_test.cpp: the truck registry entry
// (physics/truck/truck_domain.h): `sbb step` CSV read back with another
// parser and compared bit for bit with the plants run directly, make_task
// from a [domain] table with its ranges, `sbb world check` and the drawings.
#include "physics/truck/truck_domain.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "physics/truck/dynamic_plant.h"
#include "physics/truck/kinematic_plant.h"
#include "physics/truck/truck_task.h"
#include "base/config.h"
#include "worlds/truck_world.h"
#include "tests/support/scratch.h"

namespace truck {
namespace {

const std::string kThesis = std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

struct Row {
  long step;
  int action;
  double x, y, theta_c, theta_s, reward;
  int terminal;
  std::string reason;
};

std::vector<Row> parse_csv(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f = split(line, ',');
    EXPECT_EQ(f.size(), 9u) << line;
    if (f.size() != 9) continue;
    rows.push_back({std::strtol(f[0].c_str(), nullptr, 10), std::atoi(f[1].c_str()),
                    std::strtod(f[2].c_str(), nullptr), std::strtod(f[3].c_str(), nullptr),
                    std::strtod(f[4].c_str(), nullptr), std::strtod(f[5].c_str(), nullptr),
                    std::strtod(f[6].c_str(), nullptr), std::atoi(f[7].c_str()), f[8]});
  }
  return rows;
}

std::string run_step(const physics::StepOptions& o, std::string* err_text = nullptr) {
  std::ostringstream out, err;
  domain().step(o, out, err);
  if (err_text) *err_text = err.str();
  return out.str();
}

TEST(TruckDomain, RecognisesTruckWorlds) {
  physics::Domain d = domain();
  EXPECT_EQ(d.name, "truck");
  EXPECT_TRUE(d.recognizes(kThesis));
  EXPECT_FALSE(d.recognizes("maze.cfg"));
}

TEST(TruckDomain, StepCsvReadsBackToTheKinematicPlant) {
  physics::StepOptions o;
  o.world = kThesis;
  o.start = {80.0, 10.0, 0.3};  // theta_c defaults to theta_s
  for (int k = 0; k < 20; ++k) o.actions.push_back(k % 3);  // jackknifes on step 30
  std::string header;
  std::vector<Row> rows = parse_csv(run_step(o), &header);
  EXPECT_EQ(header, "step,action,x,y,theta_c,theta_s,reward,terminal,reason");
  ASSERT_EQ(rows.size(), 21u);
  // The start row.
  EXPECT_EQ(rows[0].step, 0);
  EXPECT_EQ(rows[0].action, -1);
  EXPECT_EQ(rows[0].x, 80.0);
  EXPECT_EQ(rows[0].theta_c, 0.3);
  EXPECT_EQ(rows[0].reward, 0.0);
  EXPECT_EQ(rows[0].reason, "");
  // Every row, bit for bit, against the map run here.
  KinematicModel m(*worlds::load_truck_world(kThesis).world);
  TruckState s{80.0, 10.0, 0.3, 0.3};
  for (size_t k = 1; k < rows.size(); ++k) {
    s = kinematic_step(m, s, o.actions[k - 1]);
    EXPECT_EQ(rows[k].step, static_cast<long>(k));
    EXPECT_EQ(rows[k].action, o.actions[k - 1]);
    EXPECT_EQ(rows[k].x, s.x);
    EXPECT_EQ(rows[k].y, s.y);
    EXPECT_EQ(rows[k].theta_c, wrap_angle(s.theta_c));
    EXPECT_EQ(rows[k].theta_s, wrap_angle(s.theta_s));
    if (k + 1 < rows.size()) {
      EXPECT_EQ(rows[k].reward, 0.0);
      EXPECT_EQ(rows[k].terminal, 0);
      EXPECT_EQ(rows[k].reason, "");
    }
  }
  // The actions ran out first: the last row says so and holds G (Eq. 4.2).
  EXPECT_EQ(rows.back().reason, "unfinished");
  EXPECT_EQ(rows.back().terminal, 0);
  EXPECT_EQ(rows.back().reward, standard_reward(s, kUnfinished));
}

TEST(TruckDomain, StepCsvEndsWithTheReasonAndG) {
  physics::StepOptions o;
  o.world = kThesis;
  o.start = {3.5, 0.0, 0.0, 0.0};
  o.actions = std::vector<int>(10, 0);  // the y-axis on step 4
  std::string header, err;
  std::vector<Row> rows = parse_csv(run_step(o, &err), &header);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows.back().x, -0.5);
  EXPECT_EQ(rows.back().terminal, 1);
  EXPECT_EQ(rows.back().reason, "y_axis");
  EXPECT_DOUBLE_EQ(rows.back().reward, 1.0 / std::sqrt(1.25));
  EXPECT_NE(err.find("6 remaining actions were not played"), std::string::npos) << err;
}

TEST(TruckDomain, StepCsvWithNoActionsIsTheStartRow) {
  physics::StepOptions o;
  o.world = kThesis;
  o.start = {30.0, 40.0, 0.0};
  std::string header;
  std::vector<Row> rows = parse_csv(run_step(o), &header);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].action, -1);
  EXPECT_EQ(rows[0].reason, "unfinished");
  EXPECT_DOUBLE_EQ(rows[0].reward, 1.0 / std::sqrt(2501.0));  // x^2 + y^2 = 2500
}

TEST(TruckDomain, StepCsvOfTheDynamicPlant) {
  physics::StepOptions o;
  o.world = kThesis;
  o.plant = "dynamic";
  o.start = {80.0, 10.0, 0.3, 0.25};
  o.actions = {1, 1, 2, 0, 2, 1};
  std::string header;
  std::vector<Row> rows = parse_csv(run_step(o), &header);
  ASSERT_EQ(rows.size(), 7u);
  DynamicPlant d(worlds::load_truck_world(kThesis).world, DynamicParams{});
  d.reset({80.0, 10.0, 0.25, 0.3});
  EXPECT_EQ(rows[0].theta_c, 0.25);
  EXPECT_EQ(rows[0].theta_s, 0.3);
  for (size_t k = 1; k < rows.size(); ++k) {
    d.step(o.actions[k - 1]);
    EXPECT_EQ(rows[k].x, d.state().x);
    EXPECT_EQ(rows[k].y, d.state().y);
    EXPECT_EQ(rows[k].theta_c, wrap_angle(d.state().theta_c));
    EXPECT_EQ(rows[k].theta_s, wrap_angle(d.state().theta_s));
  }
}

TEST(TruckDomain, StepRejectsBadInput) {
  physics::StepOptions o;
  o.world = kThesis;
  o.start = {80.0, 10.0};
  EXPECT_THROW(run_step(o), std::runtime_error);
  o.start = {50.0, 0.0, 0.0};  // inside the wall
  try {
    run_step(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inside wall[0]"), std::string::npos) << e.what();
  }
  o.start = {-1.0, 0.0, 0.0};
  EXPECT_THROW(run_step(o), std::runtime_error);
  o.start = {80.0, 0.0, 0.0, 2.0};  // a jackknife already
  EXPECT_THROW(run_step(o), std::runtime_error);
  o.start = {80.0, 0.0, 0.0};
  o.actions = {0, 3};
  EXPECT_THROW(run_step(o), std::runtime_error);
  o.actions = {0};
  o.plant = "rocket";
  EXPECT_THROW(run_step(o), std::runtime_error);
}

sbb::Config config(const std::string& domain_lines) {
  return sbb::Config::from_string("[domain]\nname = \"truck\"\nworld = \"" + kThesis + "\"\n" +
                                      domain_lines,
                                  "test.toml");
}

TEST(TruckDomain, MakeTaskReadsTheDomainTable) {
  sbb::Config cfg = config("plant = \"dynamic\"\nfull_outline = true\n"
                           "spatiotemporal_theta_deg = 180.0\ndynamic_substeps = 6\n");
  sbb::ConfigTable t = cfg.root().table("domain");
  t.string("name", "");
  auto task = domain().make_task(t, cfg);
  t.finish();
  EXPECT_EQ(task->domain(), "truck");
  // Defaults were written into the effective configuration.
  std::string eff = cfg.to_toml();
  EXPECT_NE(eff.find("dynamic_speed = 0.25"), std::string::npos) << eff;
  EXPECT_NE(eff.find("dynamic_geometry = 'matched'"), std::string::npos) << eff;
  EXPECT_NE(eff.find("dynamic_substeps = 6"), std::string::npos) << eff;
  // The spatiotemporal test at 180 degrees: a 60-degree finish at the dock
  // earns the bonus (see TruckTask.SpatiotemporalThetaTestIsAParameter).
  auto ep = task->make_episode();
  double th = 60 * kDegree;
  ep->reset(make_point({2.5 * std::cos(th), 2.5 * std::sin(th), th, th}),
            {kStartRoutine, kSpatiotemporalReward}, nullptr);
  for (int k = 0; k < 3; ++k) ep->step(0);
  EXPECT_GT(ep->finish(nullptr).G, 200.0);
}

TEST(TruckDomain, MakeTaskErrorsNameTheKey) {
  auto error = [](const std::string& lines) {
    sbb::Config cfg = config(lines);
    sbb::ConfigTable t = cfg.root().table("domain");
    try {
      domain().make_task(t, cfg);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("plant = \"rocket\"\n").find("plant"), std::string::npos);
  EXPECT_NE(error("spatiotemporal_theta_deg = 0.0\n").find("spatiotemporal_theta_deg"),
            std::string::npos);
  EXPECT_NE(error("dynamic_speed = -1.0\n").find("dynamic_speed"), std::string::npos);
  EXPECT_NE(error("dynamic_geometry = \"odd\"\n").find("dynamic_geometry"), std::string::npos);
  sbb::Config no_world = sbb::Config::from_string("[domain]\nname = \"truck\"\n", "t.toml");
  sbb::ConfigTable t = no_world.root().table("domain");
  EXPECT_THROW(domain().make_task(t, no_world), std::exception);
}

TEST(TruckDomain, CheckWorldSummarises) {
  std::ostringstream out, err;
  domain().check_world(kThesis, out, err);
  std::string s = out.str();
  EXPECT_NE(s.find("walls: 1"), std::string::npos) << s;
  EXPECT_NE(s.find("rectangle x [45, 55], y [-50, 50]"), std::string::npos) << s;
  EXPECT_NE(s.find("[1] 30 deg, [2] -30 deg; Dmax 600"), std::string::npos) << s;
  EXPECT_TRUE(err.str().empty());
  std::ostringstream o2, e2;
  EXPECT_THROW(domain().check_world("no/such.truck", o2, e2), std::runtime_error);
}

TEST(TruckDomain, DrawsPngAndSvgWithATrajectory) {
  namespace fs = std::filesystem;
  const sbb::testing::ScratchDir scratch("sbb-truck-draw-test");
  const fs::path& dir = scratch.path();
  physics::Trajectory traj;
  KinematicModel m(*worlds::load_truck_world(kThesis).world);
  TruckState s{80.0, -70.0, 2.0, 2.0};
  for (int k = 0; k < 60; ++k) {
    traj.states.push_back({s.x, s.y, s.theta_c, s.theta_s});
    traj.labels.push_back(k < 30 ? 0 : 1);
    s = kinematic_step(m, s, k % 2 ? 1 : 2);
  }
  traj.label_names = {"meta action 0", "meta action 1"};
  domain().draw_world(kThesis, dir / "t.png", &traj);
  domain().draw_world(kThesis, dir / "t.svg", &traj);
  domain().draw_world(kThesis, dir / "plain.png", nullptr);
  std::ifstream png(dir / "t.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  // PNG header: width and height, big-endian, at bytes 16..23.
  png.seekg(16);
  unsigned char wh[8] = {};
  png.read(reinterpret_cast<char*>(wh), 8);
  long width = (wh[0] << 24) | (wh[1] << 16) | (wh[2] << 8) | wh[3];
  long height = (wh[4] << 24) | (wh[5] << 16) | (wh[6] << 8) | wh[7];
  EXPECT_GT(width, 300);
  EXPECT_GT(height, width);  // the field is 100 m wide and 200 m high
  std::ifstream svg(dir / "t.svg");
  std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "t.png"), fs::file_size(dir / "plain.png"));
  EXPECT_THROW(domain().draw_world(kThesis, dir / "t.jpg", nullptr), std::runtime_error);
  traj.states[3] = {1.0, 2.0};
  EXPECT_THROW(domain().draw_world(kThesis, dir / "bad.png", &traj), std::runtime_error);
}

}  // namespace
}  // namespace truck

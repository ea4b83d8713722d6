// tests/runfile/state_io_test.cpp: levels, points and whole run
// states written to HDF5 and read back field by field, including values at
// the edges of their types, and damaged levels reported as such.
#include "runfile/state_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "runfile/h5.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

using testing::Experiment;
using testing::TempDir;

const sbb::ProgramShape kShape{4, 4};

sbb::Symbiont symbiont(int64_t id, int32_t action, std::vector<sbb::Instruction> code) {
  sbb::Symbiont s;
  s.id = id;
  s.action = action;
  s.created = id * 3;
  s.program.code = std::move(code);
  sbb::compile(s.program, kShape);
  return s;
}

// A state whose values sit at the edges of their types: ids near INT64_MAX,
// generator words with the top bit set, -0.0, subnormals, huge values.
sbb::RunState edge_state() {
  sbb::RunState s;
  sbb::Level frozen;
  frozen.symbionts.push_back(symbiont(3, 1, {{7, 1, 255, 255}, {0, 0, 0, 0}}));
  frozen.symbionts.push_back(symbiont(9, 0, {{3, 0, 2, 17}}));
  sbb::Host h;
  h.id = 4;
  h.members = {3, 9};
  h.created = 2;
  frozen.hosts.push_back(h);
  s.frozen.push_back(frozen);

  s.current.symbionts.push_back(symbiont(20, 0, {{1, 1, 0, 3}, {2, 0, 1, 0}, {6, 1, 3, 200}}));
  s.current.symbionts.push_back(symbiont(21, 0, {{5, 0, 0, 1}}));
  sbb::Host g;
  g.id = std::numeric_limits<int64_t>::max() - 1;
  g.members = {20, 21};
  g.context = {7, -0.0};
  g.created = 8;
  g.outcomes.push_back({2, {0.75, true, 13, -1.5e-310, 1}});
  g.outcomes.push_back({5, {0.0, false, 0, 1e308, 0}});
  s.current.hosts.push_back(g);

  sbb::Point p;
  p.id = 7;
  p.v = {1, 2, 3, 4, 1e308, -0.0, 5e-324, 0.1};
  s.points.push_back(p);
  p.id = 8;
  p.v = {};
  s.points.push_back(p);

  s.next_symbiont_id = 22;
  s.next_host_id = std::numeric_limits<int64_t>::max();
  s.next_point_id = 9;
  s.phase = 1;
  s.phase_generation = 2;
  s.generation = 9;
  s.phase_started = true;
  s.point_rng.restore(0xFFFFFFFFFFFFFFFFULL, 0x8000000000000001ULL);
  s.variation_rng.restore(0x0123456789ABCDEFULL, 0xFEDCBA9876543211ULL);
  return s;
}

sbb::RunState round_trip(const sbb::RunState& s, const std::string& path,
                         const sbb::ProgramShape& shape = kShape) {
  {
    h5::Handle f = h5::create_file(path);
    h5::Handle g = h5::create_group(f.id(), "state");
    write_state(g.id(), s);
    f.close("close");
  }
  h5::Handle f = h5::open_file(path, false);
  h5::Handle g = h5::open_group(f.id(), "state");
  return read_state(g.id(), shape);
}

TEST(StateIo, EdgeValuesRoundTripBitForBit) {
  TempDir dir;
  const sbb::RunState s = edge_state();
  const sbb::RunState back = round_trip(s, dir.file("state.h5"));
  testing::expect_same_state(s, back);
  // -0.0 keeps its sign, the subnormal its value.
  EXPECT_TRUE(std::signbit(back.current.hosts[0].context.sum_return));
  EXPECT_EQ(back.points[0].v[6], 5e-324);
}

TEST(StateIo, ALearnersStateRoundTrips) {
  // Five generations: the first phase's level is frozen and a level-1
  // population is under evolution, with outcomes and contexts.
  Experiment e(testing::kCorridorConfig);
  sbb::Learner learner(*e.task, e.rc);
  for (int g = 0; g < 5; ++g) learner.run_generation();
  const sbb::RunState& s = learner.state();
  ASSERT_EQ(s.frozen.size(), 1u);
  ASSERT_FALSE(s.current.hosts.empty());
  ASSERT_FALSE(s.current.hosts[0].outcomes.empty());
  TempDir dir;
  const sbb::RunState back =
      round_trip(s, dir.file("state.h5"), {e.rc.params.registers, e.task->state_dim()});
  testing::expect_same_state(s, back);
  // The restored state runs on exactly as the original.
  sbb::Learner a(*e.task, e.rc, s), b(*e.task, e.rc, back);
  a.run_generation();
  b.run_generation();
  testing::expect_same_state(a.state(), b.state());
}

TEST(StateIo, ProgramsAreStoredAsRowsOfFourBytes) {
  TempDir dir;
  const sbb::RunState s = edge_state();
  h5::Handle f = h5::create_file(dir.file("level.h5"));
  h5::Handle g = h5::create_group(f.id(), "level");
  write_level(g.id(), s.frozen[0]);
  // Two symbionts of 2 and 1 instructions: 3 rows of (op, from_state, dst, src).
  h5::Dims d = h5::dims(g.id(), "symbionts/code");
  EXPECT_EQ(d.rows, 3u);
  EXPECT_EQ(d.cols, 4u);
  EXPECT_EQ(h5::read_all<uint8_t>(g.id(), "symbionts/code"),
            (std::vector<uint8_t>{7, 1, 255, 255, 0, 0, 0, 0, 3, 0, 2, 17}));
  EXPECT_EQ(h5::read_all<int32_t>(g.id(), "symbionts/code_length"), (std::vector<int32_t>{2, 1}));
  EXPECT_EQ(h5::read_all<int64_t>(g.id(), "hosts/members"), (std::vector<int64_t>{3, 9}));
  EXPECT_EQ(h5::attr_int(g.id(), "hosts"), 1);
}

TEST(StateIo, AHostNamingAMissingSymbiontIsDamage) {
  TempDir dir;
  sbb::Level level = edge_state().frozen[0];
  level.hosts[0].members = {3, 10};  // 10 is no symbiont of the level
  h5::Handle f = h5::create_file(dir.file("bad.h5"));
  h5::Handle g = h5::create_group(f.id(), "level");
  write_level(g.id(), level);
  try {
    read_level(g.id(), kShape);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("names symbiont 10"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/level/hosts"), std::string::npos) << e.what();
  }
}

TEST(StateIo, InconsistentCountsAreDamage) {
  TempDir dir;
  h5::Handle f = h5::create_file(dir.file("bad.h5"));
  h5::Handle g = h5::create_group(f.id(), "level");
  write_level(g.id(), edge_state().frozen[0]);
  // Claim more instructions than the code holds.
  std::vector<int32_t> length = h5::read_all<int32_t>(g.id(), "symbionts/code_length");
  ASSERT_GE(length.size(), 2u);
  length[1] += 3;
  h5::unlink(g.id(), "symbionts/code_length");
  h5::create(g.id(), "symbionts/code_length", length, 0, h5::Storage{});
  EXPECT_THROW(read_level(g.id(), kShape), std::runtime_error);
}

}  // namespace
}  // namespace runfile

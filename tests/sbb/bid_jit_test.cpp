// tests/sbb/bid_jit_test.cpp: compiled bids against the interpreter, the
// reference, bit for bit: random programs of every op and length, on random
// and extreme states (0, -0, denormals, inf, NaN, huge values), one member
// per host (each program's own bid) and whole hosts at two levels (the
// winner, ties, -0 against +0); then whole runs, compiled and interpreted,
// to the same state fingerprint, and with 4 episodes at once in SIMD lanes.
#include "sbb/bid_jit.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "physics/corridor/corridor_domain.h"
#include "sbb/policy.h"
#include "sbb/run.h"
#include "sbb/variation.h"

namespace sbb {
namespace {

uint64_t bits(double v) { return std::bit_cast<uint64_t>(v); }

// Values where IEEE arithmetic and libm have edges.
const double kExtremes[] = {
    0.0, -0.0, 5e-324, -5e-324, 1e-310, -2.5e-308, 2.2250738585072014e-308,
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 1e308, -1e300, 1e200,
    1e-300, 709.782712893384, 709.79, -745.1332191019411, -746.0, 1.0, -1.0, 0.5,
    3.141592653589793, 1.5707963267948966, 1e22, -7.0};

// A state of `dim` values: extremes, uniform values, or arbitrary bit patterns.
std::vector<double> random_state(Rng& rng, int dim) {
  std::vector<double> s(static_cast<size_t>(dim));
  for (double& v : s) {
    switch (rng.below(3)) {
      case 0: v = kExtremes[rng.below(static_cast<uint32_t>(std::size(kExtremes)))]; break;
      case 1: v = rng.uniform(-10.0, 10.0); break;
      default: v = std::bit_cast<double>(rng.next_u64()); break;
    }
  }
  return s;
}

// A program of `length` random instructions; with only_op >= 0, every
// instruction has that op (any byte reducing to it).
Program random_code(Rng& rng, int length, int only_op, const ProgramShape& shape) {
  Program p;
  for (int i = 0; i < length; ++i) {
    Instruction in = random_instruction(rng, shape);
    in.op = static_cast<uint8_t>(rng.below(256));
    if (only_op >= 0) in.op = static_cast<uint8_t>(only_op + kNumOps * rng.below(256 / kNumOps));
    in.dst = static_cast<uint8_t>(rng.below(256));
    p.code.push_back(in);
  }
  compile(p, shape);
  return p;
}

Symbiont symbiont(int64_t id, int32_t action, Program p) {
  Symbiont s;
  s.id = id;
  s.action = action;
  s.program = std::move(p);
  return s;
}

// A level of `hosts` hosts of 2..12 random members whose actions lie in
// 0..actions-1, symbiont ids from first_id.
Level random_level(Rng& rng, const ProgramShape& shape, int hosts, int actions, int64_t first_id) {
  const LearnerParams params;
  Level l;
  for (int h = 0; h < hosts; ++h) {
    Host host;
    host.id = h;
    const int size = rng.between(2, 12);
    for (int m = 0; m < size; ++m) {
      const int64_t id = first_id + static_cast<int64_t>(l.symbionts.size());
      l.symbionts.push_back(symbiont(id, static_cast<int32_t>(rng.below(static_cast<uint32_t>(actions))),
                                     random_program(rng, params, shape)));
      host.members.push_back(id);
    }
    l.hosts.push_back(host);
  }
  return l;
}

void expect_same(const Decision& a, const Decision& b, const char* what) {
  ASSERT_EQ(a.action, b.action) << what;
  ASSERT_EQ(a.levels, b.levels) << what;
  for (int l = 0; l < a.levels; ++l) {
    ASSERT_EQ(a.choices[l].host, b.choices[l].host) << what << " level " << l;
    ASSERT_EQ(a.choices[l].symbiont_id, b.choices[l].symbiont_id) << what << " level " << l;
    ASSERT_EQ(bits(a.choices[l].bid), bits(b.choices[l].bid)) << what << " level " << l;
  }
}

// A level of one-member hosts, one per program length 0, step, 2 step, ...
// up to 48, and per op mix (every op, then each op alone).
Level one_program_hosts(Rng& rng, const ProgramShape& shape, int step) {
  Level level;
  int64_t id = 0;
  for (int length = 0; length <= 48; length += step)
    for (int only_op = -1; only_op < kNumOps; ++only_op) {
      Host h;
      h.id = id;
      h.members = {id};
      level.symbionts.push_back(symbiont(id, 0, random_code(rng, length, only_op, shape)));
      level.hosts.push_back(h);
      ++id;
    }
  return level;
}

TEST(BidJit, AvailableOnX86_64Builds) {
#if defined(__x86_64__) && defined(SBB_EXPECT_JIT)
  EXPECT_TRUE(jit::available());
#endif
  if (!jit::available()) GTEST_SKIP() << "this build interprets bids (SBB_JIT off or not x86-64)";
  PolicyGraph g({}, Level{}, {8, 4}, BidEngine::compiled);
  EXPECT_EQ(g.levels(), 0);
}

// Every program's own bid: hosts of one member, so the winner is the member.
TEST(BidJit, EveryProgramBidsBitForBitLikeTheInterpreter) {
  if (!jit::available()) GTEST_SKIP() << "no JIT in this build";
  Rng rng(2026, 13);
  const ProgramShape shapes[] = {{8, 4}, {1, 1}, {3, 2}, {12, 16}, {5, 7}};
  int64_t checked = 0;
  for (const ProgramShape& shape : shapes) {
    // Every length 0..48, with every op mixed, and each op alone.
    const Level level = one_program_hosts(rng, shape, 1);
    PolicyGraph reference(std::vector<Level>{}, level, shape, BidEngine::interpreter);
    PolicyGraph compiled(std::vector<Level>{}, level, shape, BidEngine::compiled);
    ASSERT_EQ(compiled.engine(), BidEngine::compiled);
    ASSERT_EQ(reference.engine(), BidEngine::interpreter);
    for (int s = 0; s < 60; ++s) {
      std::vector<double> state = random_state(rng, shape.state_dim);
      for (int h = 0; h < reference.hosts(0); ++h) {
        Decision a = reference.decide(0, h, state.data());
        Decision b = compiled.decide(0, h, state.data());
        // The compiled bid against the single-program interpreter too.
        ASSERT_EQ(bits(a.choices[0].bid),
                  bits(bid(level.symbionts[static_cast<size_t>(h)].program, state.data(), shape)));
        expect_same(a, b, "one member");
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 5 * 49 * 9 * 60);
}

// Constant folding: a program that reads no state (registers start at +0)
// compiles to one constant load, whatever it computes, and bids the
// interpreter's value; the same instructions on a state variable keep
// their code (calls included), at every lane width.
TEST(BidJit, InstructionsOnConstantsFoldAway) {
  if (!jit::available()) GTEST_SKIP() << "no JIT in this build";
  const ProgramShape shape{8, 2};
  auto ins = [](Op op, int dst, int src, bool from_state) {
    return Instruction{static_cast<uint8_t>(op), static_cast<uint8_t>(from_state), static_cast<uint8_t>(dst),
                       static_cast<uint8_t>(src)};
  };
  // R1 = exp(R1) = 1; R0 = R0 - R1 = -1; R2 = cos(R0); R0 = R0 / R2; R0 = log(R0).
  const std::vector<Instruction> constant = {ins(Op::exp, 1, 1, false), ins(Op::sub, 0, 1, false),
                                             ins(Op::cos, 2, 0, false), ins(Op::div, 0, 2, false),
                                             ins(Op::log, 0, 0, false)};
  std::vector<Instruction> on_state = constant;
  on_state[0] = ins(Op::exp, 1, 1, true);  // R1 = exp(s1): nothing after it is constant
  Program pc{constant, {}}, ps{on_state, {}};
  compile(pc, shape);
  compile(ps, shape);
  ASSERT_EQ(pc.effective.size(), 5u);
  const double state[2] = {0.25, -0.5};
  const double want = bid(pc, state, shape);
  EXPECT_NE(want, 0.0);
  std::vector<int> widths = {1};
  if (jit::lanes_available()) widths.push_back(jit::kLanes);
  if (jit::wide_available()) widths.push_back(jit::kWideLanes);
  for (int width : widths) {
    auto bytes = [&](const Program& p) {
      jit::CodeBlock block(shape.registers, jit::CodeBlock::program_bytes(5, 3, width), width);
      const size_t before = block.bytes();  // the block's own constants
      block.add_program(p.effective);
      return block.bytes() - before;
    };
    const size_t folded = bytes(pc), kept = bytes(ps);
    EXPECT_LT(folded, 40u) << width << " lanes";  // a load, its 8 bytes of data, ret
    EXPECT_GT(kept, 4 * folded) << width << " lanes";
  }
  // The folded program bids the interpreter's bits (1 lane and lanes).
  Level level;
  level.symbionts.push_back(symbiont(0, 0, pc));
  Host h;
  h.members = {0};
  level.hosts.push_back(h);
  PolicyGraph compiled(std::vector<Level>{}, level, shape, BidEngine::compiled);
  EXPECT_EQ(bits(compiled.decide(0, 0, state).choices[0].bid), bits(want));
}

// The compiled winner test: the first of equal bids wins, -0 and +0 are
// equal (the first keeps its sign), a later higher bid wins.
TEST(BidJit, TiesAndSignedZerosChooseAsTheInterpreter) {
  if (!jit::available()) GTEST_SKIP() << "no JIT in this build";
  const ProgramShape shape{8, 2};
  auto prog = [&](std::vector<Instruction> code) {
    Program p;
    p.code = std::move(code);
    compile(p, shape);
    return p;
  };
  // R0 = 0, then -R0 since 0 < S0 = 1: the bid is -0.
  const Program minus_zero = prog({{static_cast<uint8_t>(Op::cond_negate), 1, 0, 0}});
  const Program plus_zero = prog({});                                           // R0 = +0
  const Program one = prog({{static_cast<uint8_t>(Op::add), 1, 0, 0}});        // R0 = S0 = 1
  const Program two = prog({{static_cast<uint8_t>(Op::add), 1, 0, 1}});        // R0 = S1 = 2
  Level level;
  level.symbionts = {symbiont(0, 10, minus_zero), symbiont(1, 11, plus_zero), symbiont(2, 12, one),
                     symbiont(3, 13, two),        symbiont(4, 14, one)};
  auto host = [](int64_t id, std::vector<int64_t> m) {
    Host h;
    h.id = id;
    h.members = std::move(m);
    return h;
  };
  level.hosts = {host(0, {0, 1}), host(1, {1, 0}), host(2, {2, 4}), host(3, {2, 3, 4}),
                 host(4, {0, 2})};
  const double state[2] = {1.0, 2.0};
  // Expected by hand: {winner id, bid}.
  struct Want { int64_t id; double bid; };
  const Want want[] = {{0, -0.0}, {1, 0.0}, {2, 1.0}, {3, 2.0}, {2, 1.0}};
  for (BidEngine e : {BidEngine::interpreter, BidEngine::compiled}) {
    PolicyGraph g(std::vector<Level>{}, level, shape, e);
    for (int h = 0; h < 5; ++h) {
      Decision d = g.decide(0, h, state);
      EXPECT_EQ(d.choices[0].symbiont_id, want[h].id) << "host " << h;
      EXPECT_EQ(bits(d.choices[0].bid), bits(want[h].bid)) << "host " << h;
      EXPECT_EQ(d.action, 10 + want[h].id);
    }
  }
}

// Whole hosts at two levels, random teams of random programs.
TEST(BidJit, TwoLevelDecisionsMatchTheInterpreter) {
  if (!jit::available()) GTEST_SKIP() << "no JIT in this build";
  Rng rng(7, 7);
  const ProgramShape shape{8, 4};
  std::vector<Level> frozen = {random_level(rng, shape, 30, 5, 0)};
  Level top = random_level(rng, shape, 30, 30, 1000);
  PolicyGraph reference(frozen, top, shape, BidEngine::interpreter);
  PolicyGraph compiled(frozen, top, shape, BidEngine::compiled);
  ASSERT_EQ(compiled.levels(), 2);
  ASSERT_GT(compiled.code_bytes(), 0u);
  for (int s = 0; s < 400; ++s) {
    std::vector<double> state = random_state(rng, shape.state_dim);
    for (int level = 0; level < 2; ++level)
      for (int h = 0; h < 30; ++h)
        expect_same(reference.decide(level, h, state.data()), compiled.decide(level, h, state.data()),
                    "two levels");
  }
}

// decide_lanes: up to kInFlight states at once, episode after episode,
// with any set of them active; every active episode's decision is the
// interpreter's on its state, bit for bit; inactive ones are left alone.
void expect_lanes_match(const PolicyGraph& reference, const PolicyGraph& lanes, Rng& rng,
                        int state_dim, int samples) {
  for (int s = 0; s < samples; ++s) {
    // Every other sample a random number of episodes, else all of them.
    const int n = s % 2 ? 1 + static_cast<int>(rng.below(kInFlight)) : kInFlight;
    std::vector<double> states;
    for (int e = 0; e < n; ++e) {
      const std::vector<double> one = random_state(rng, state_dim);
      states.insert(states.end(), one.begin(), one.end());
    }
    // A random nonempty subset of the n, or (every fourth sample) all.
    uint32_t active = s % 4 == 0 ? ~0u : (rng.next_u32() | 1u);
    active &= n == 32 ? ~0u : (1u << n) - 1;
    for (int level = 0; level < reference.levels(); ++level)
      for (int h = 0; h < reference.hosts(level); ++h) {
        Decision out[kInFlight + 1];
        for (Decision& d : out) d.action = -77;
        lanes.decide_lanes(level, h, states.data(), n, active, out);
        for (int e = 0; e <= n && e <= kInFlight; ++e) {
          if (e == n || !(active & (1u << e))) {
            ASSERT_EQ(out[e].action, -77) << "an inactive episode was written: " << e;
            continue;
          }
          expect_same(reference.decide(level, h, states.data() + e * state_dim), out[e], "lanes");
        }
      }
  }
}

// The lane widths this CPU runs: 4 (AVX), and 8 where it has AVX-512F.
std::vector<int> lane_widths() {
  std::vector<int> w = {kLanes};
  if (jit::wide_available()) w.push_back(kMaxLanes);
  return w;
}

TEST(BidJit, LanesBidBitForBitLikeTheInterpreter) {
  if (!jit::lanes_available()) GTEST_SKIP() << "no JIT or no AVX";
  Rng rng(2026, 14);
  const ProgramShape shapes[] = {{8, 4}, {1, 1}, {3, 2}, {12, 16}, {5, 7}};
  for (const ProgramShape& shape : shapes) {
    const Level level = one_program_hosts(rng, shape, 3);
    PolicyGraph reference(std::vector<Level>{}, level, shape, BidEngine::interpreter);
    ASSERT_FALSE(reference.lanes());
    for (int width : lane_widths()) {
      PolicyGraph lanes(std::vector<Level>{}, level, shape, BidEngine::compiled, true, width);
      ASSERT_EQ(lanes.lane_width(), width);
      expect_lanes_match(reference, lanes, rng, shape.state_dim, 20);
    }
  }
}

TEST(BidJit, LanesAtTwoLevelsWhereEpisodesChooseDifferentHosts) {
  if (!jit::lanes_available()) GTEST_SKIP() << "no JIT or no AVX";
  Rng rng(7, 8);
  const ProgramShape shape{8, 4};
  std::vector<Level> frozen = {random_level(rng, shape, 20, 5, 0), random_level(rng, shape, 20, 20, 500)};
  Level top = random_level(rng, shape, 20, 20, 1000);
  PolicyGraph reference(frozen, top, shape, BidEngine::interpreter);
  PolicyGraph no_lanes(frozen, top, shape, BidEngine::compiled, false);
  ASSERT_FALSE(no_lanes.lanes());
  for (int width : lane_widths()) {
    PolicyGraph lanes(frozen, top, shape, BidEngine::compiled, true, width);
    ASSERT_EQ(lanes.lane_width(), width);
    expect_lanes_match(reference, lanes, rng, shape.state_dim, 100);
  }
  expect_lanes_match(reference, no_lanes, rng, shape.state_dim, 20);  // one by one
}

// A whole two-level run on the corridor, compiled and interpreted: the same
// state, bit for bit (sbb::fingerprint covers programs, outcomes, contexts,
// points and generator states), and the same champion.
TEST(BidJit, WholeRunFingerprintIsTheInterpreters) {
  if (!jit::available()) GTEST_SKIP() << "no JIT in this build";
  auto run = [](bool compiled, bool lanes, ChampionReport* report, int width = 0) {
    std::unique_ptr<Task> task = corridor::make_corridor_task({});
    Config cfg = Config::from_string(R"(
[run]
seed = 13
threads = 2
[sbb]
psize = 20
pgap = 5
hsize = 20
hgap = 10
omega = 6
[evaluation]
validation = 40
test = 40
[[phase]]
level = "new"
generations = 6
points = "start"
[[phase]]
level = "new"
generations = 6
points = "start"
)", "bid_jit_test.toml");
    cfg.set(std::string("sbb.compiled_bids=") + (compiled ? "true" : "false"));
    cfg.set(std::string("sbb.episode_lanes=") + (lanes ? "true" : "false"));
    cfg.set("sbb.lane_width=" + std::to_string(width));
    RunConfig rc = read_run_config(cfg, *task);
    Learner learner(*task, rc);
    EXPECT_EQ(learner.graph().engine(), compiled ? BidEngine::compiled : BidEngine::interpreter);
    RunObserver quiet;
    EXPECT_TRUE(learner.run(quiet));
    EXPECT_EQ(learner.state().level(), 1);
    *report = learner.select_champion();
    return fingerprint(learner.state());
  };
  ChampionReport a, b, c;
  const uint64_t interpreted = run(false, false, &a);
  const uint64_t compiled = run(true, false, &b);
  EXPECT_EQ(interpreted, compiled);
  for (int width : lane_widths()) {  // 4 lanes (AVX), 8 (AVX-512F)
    const uint64_t lanes = run(true, true, &c, width);
    EXPECT_EQ(interpreted, lanes) << width << " lanes";
    EXPECT_EQ(a.test.outcomes, c.test.outcomes) << width << " lanes";
  }
  EXPECT_EQ(a.host_id, b.host_id);
  EXPECT_EQ(a.validation_solved, b.validation_solved);
  EXPECT_EQ(a.validation_mean_G, b.validation_mean_G);
  EXPECT_EQ(a.test.outcomes, b.test.outcomes);
}

}  // namespace
}  // namespace sbb

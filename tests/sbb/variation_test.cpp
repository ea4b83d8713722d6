// tests/sbb/variation_test.cpp: each variation operator at its configured
// rate (fixed seed, statistical tolerance), size limits, and the host
// invariants (2..omega members, at least two distinct actions).
#include "sbb/variation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "sbb/selection.h"

namespace sbb {
namespace {

constexpr ProgramShape kShape{8, 4};

Program program_of_length(Rng& rng, int n) {
  Program p;
  for (int i = 0; i < n; ++i) p.code.push_back(random_instruction(rng, kShape));
  compile(p, kShape);
  return p;
}

// Fraction of mutate_program calls in which `event` is seen.
template <class Event>
double rate(LearnerParams params, Event event, int trials = 4000) {
  Rng rng(5, 5);
  int seen = 0;
  for (int t = 0; t < trials; ++t) {
    Program p = program_of_length(rng, 10);
    Program before = p;
    mutate_program(p, rng, params, kShape);
    seen += event(before, p) ? 1 : 0;
  }
  return static_cast<double>(seen) / trials;
}

TEST(Variation, DeleteAndAddFireAtTheirRates) {
  LearnerParams p;
  p.p_delete = 0.3;
  p.p_add = 0.0;
  p.p_mutate = 1.0;
  p.p_swap = 0.0;
  EXPECT_NEAR(rate(p, [](const Program& a, const Program& b) { return b.code.size() < a.code.size(); }),
              0.3, 0.03);
  p.p_delete = 0.0;
  p.p_add = 0.4;
  EXPECT_NEAR(rate(p, [](const Program& a, const Program& b) { return b.code.size() > a.code.size(); }),
              0.4, 0.03);
}

TEST(Variation, MutateChangesExactlyOneField) {
  LearnerParams p;
  p.p_delete = p.p_add = p.p_swap = 0.0;
  p.p_mutate = 1.0;
  Rng rng(8, 1);
  for (int t = 0; t < 500; ++t) {
    Program a = program_of_length(rng, 6), b = a;
    mutate_program(b, rng, p, kShape);
    ASSERT_EQ(a.code.size(), b.code.size());
    int fields = 0;
    for (size_t k = 0; k < a.code.size(); ++k) {
      fields += a.code[k].op != b.code[k].op;
      fields += a.code[k].from_state != b.code[k].from_state;
      fields += a.code[k].dst != b.code[k].dst;
      fields += a.code[k].src != b.code[k].src;
    }
    EXPECT_EQ(fields, 1);
  }
}

TEST(Variation, SwapPermutesTheProgram) {
  LearnerParams p;
  p.p_delete = p.p_add = p.p_mutate = 0.0;
  p.p_swap = 1.0;
  Rng rng(9, 1);
  for (int t = 0; t < 200; ++t) {
    Program a = program_of_length(rng, 6), b = a;
    mutate_program(b, rng, p, kShape);
    EXPECT_NE(a.code, b.code);
    auto key = [](const Instruction& i) { return i.op << 24 | i.from_state << 16 | i.dst << 8 | i.src; };
    std::vector<int> ka, kb;
    for (auto& i : a.code) ka.push_back(key(i));
    for (auto& i : b.code) kb.push_back(key(i));
    std::sort(ka.begin(), ka.end());
    std::sort(kb.begin(), kb.end());
    EXPECT_EQ(ka, kb);
  }
}

TEST(Variation, ProgramsStayWithinOneToMaxProgSize) {
  LearnerParams p;
  p.max_prog_size = 12;
  p.p_add = 0.9;
  Rng rng(3, 3);
  Program prog = random_program(rng, p, kShape);
  for (int t = 0; t < 5000; ++t) {
    mutate_program(prog, rng, p, kShape);
    ASSERT_GE(prog.code.size(), 1u);
    ASSERT_LE(static_cast<int>(prog.code.size()), p.max_prog_size);
  }
  for (int t = 0; t < 1000; ++t) {
    Program r = random_program(rng, p, kShape);
    ASSERT_GE(r.code.size(), 1u);
    ASSERT_LE(static_cast<int>(r.code.size()), p.max_prog_size);
  }
}

// A level of `hosts` hosts, each with `size` members, all symbionts with
// distinct-enough actions.
struct Fixture {
  LearnerParams params;
  RunState state;
  Level level;
  VariationContext vc;
  explicit Fixture(int num_actions = 5) {
    state.variation_rng = Rng(17, 2);
    params.distinct_bids = false;
    vc.params = &params;
    vc.shape = kShape;
    vc.num_actions = num_actions;
  }
  void build(int hosts, int size) {
    for (int h = 0; h < hosts; ++h) {
      Host host;
      host.id = state.next_host_id++;
      for (int m = 0; m < size; ++m) {
        Symbiont s;
        s.id = state.next_symbiont_id++;
        s.action = static_cast<int32_t>((h + m) % vc.num_actions);
        s.program = random_program(state.variation_rng, params, kShape);
        host.members.push_back(s.id);
        level.symbionts.push_back(s);
      }
      level.hosts.push_back(host);
    }
  }
};

TEST(Variation, RemovalAndAdditionLoopsFollowTheirProbabilities) {
  // With p_mm = 0 a child is its parent minus removals plus additions. The
  // first removal and the first addition are certain; a second one happens
  // with probability p_md (p_ma).
  Fixture f;
  f.params.p_md = 0.5;
  f.params.p_ma = 0.3;
  f.params.p_mm = 0.0;
  f.params.omega = 30;
  f.params.hgap = 2000;
  f.build(20, 8);
  const size_t parents = f.level.hosts.size();
  make_children(f.level, f.state, f.vc);
  int removed2 = 0, added2 = 0, n = 0;
  for (size_t c = parents; c < f.level.hosts.size(); ++c) {
    const Host& child = f.level.hosts[c];
    // Find the parent: the host sharing most members.
    size_t best = 0, best_shared = 0;
    for (size_t h = 0; h < parents; ++h) {
      size_t shared = 0;
      for (int64_t m : child.members)
        shared += std::count(f.level.hosts[h].members.begin(), f.level.hosts[h].members.end(), m);
      if (shared > best_shared) best_shared = shared, best = h;
    }
    const auto& pm = f.level.hosts[best].members;
    // (An addition may re-add a symbiont just removed, ~1% of children here,
    // which hides one removal and one addition; the tolerance covers it.)
    int removed = static_cast<int>(pm.size() - best_shared);
    int added = static_cast<int>(child.members.size() - best_shared);
    removed2 += removed >= 2;
    added2 += added >= 2;
    ++n;
  }
  EXPECT_NEAR(static_cast<double>(removed2) / n, 0.5, 0.04);
  EXPECT_NEAR(static_cast<double>(added2) / n, 0.3, 0.04);
}

TEST(Variation, MemberMutationRateConditionedOnAChange) {
  // Each member is replaced with probability p_mm, passes repeating until
  // one is: E[replaced | size n] = n p / (1 - (1 - p)^n).
  Fixture f;
  f.params.p_mm = 0.2;
  f.params.hgap = 3000;
  f.params.omega = 12;
  f.build(10, 6);
  const int64_t first_new = f.state.next_symbiont_id;
  const size_t parents = f.level.hosts.size();
  make_children(f.level, f.state, f.vc);
  // A new symbiont belongs to the first child that holds it (later children
  // may only have added it).
  double expected = 0, actual = 0;
  std::set<int64_t> seen;
  for (size_t c = parents; c < f.level.hosts.size(); ++c) {
    const Host& child = f.level.hosts[c];
    double n = static_cast<double>(child.members.size());
    expected += n * 0.2 / (1 - std::pow(0.8, n));
    for (int64_t m : child.members) actual += m >= first_new && seen.insert(m).second;
  }
  EXPECT_NEAR(actual / expected, 1.0, 0.05);
}

TEST(Variation, NewActionRate) {
  Fixture f(6);
  f.params.p_mn = 0.1;
  Symbiont parent;
  parent.action = 2;
  parent.program = random_program(f.state.variation_rng, f.params, kShape);
  int changed = 0;
  const int n = 5000;
  for (int t = 0; t < n; ++t) {
    Symbiont s = make_offspring(parent, {0, 1, 3}, f.state, f.vc);
    EXPECT_NE(s.program, parent.program);
    changed += s.action != parent.action;
  }
  EXPECT_NEAR(static_cast<double>(changed) / n, 0.1, 0.015);
}

TEST(Variation, NewActionKeepsTwoDistinctActions) {
  // Two actions only, the other member has action 1: the symbiont of action
  // 0 can change to nothing but 1, which would leave one action: it keeps 0.
  Fixture f(2);
  f.params.p_mn = 1.0;
  Symbiont parent;
  parent.action = 0;
  parent.program = random_program(f.state.variation_rng, f.params, kShape);
  for (int t = 0; t < 100; ++t) EXPECT_EQ(make_offspring(parent, {1}, f.state, f.vc).action, 0);
}

TEST(Variation, HostsKeepTheirInvariantsOverManyGenerations) {
  Fixture f(3);
  f.params.omega = 6;
  f.params.hsize = 40;
  f.params.hgap = 20;
  f.params.p_mn = 0.5;  // stress the action constraint
  initialise_level(f.level, f.state, f.vc);
  ASSERT_EQ(static_cast<int>(f.level.hosts.size()), f.params.hsize - f.params.hgap);
  Rng select(4, 4);
  for (int g = 0; g < 60; ++g) {
    make_children(f.level, f.state, f.vc);
    ASSERT_EQ(static_cast<int>(f.level.hosts.size()), f.params.hsize);
    for (const Host& h : f.level.hosts) {
      ASSERT_GE(h.members.size(), 2u);
      ASSERT_LE(static_cast<int>(h.members.size()), f.params.omega);
      ASSERT_TRUE(std::is_sorted(h.members.begin(), h.members.end()));
      ASSERT_EQ(std::adjacent_find(h.members.begin(), h.members.end()), h.members.end());
      ASSERT_GE(distinct_actions(f.level, h.members), 2);
      for (int64_t m : h.members) ASSERT_GE(find_symbiont(f.level, m), 0);
    }
    // Random selection keeps hgap survivors' worth of hosts.
    std::vector<double> fitness;
    for (size_t i = 0; i < f.level.hosts.size(); ++i) fitness.push_back(select.uniform());
    remove_hosts(f.level, worst_hosts(f.level, fitness, f.params.hgap));
    remove_orphans(f.level);
  }
}

// Fraction of new symbionts whose bids on the sample states match an older
// symbiont's to within 1e-5.
double duplicate_fraction(bool distinct) {
  Fixture f(4);
  f.params.distinct_bids = distinct;
  f.params.distinct_retries = 50;
  f.vc.sample_states = {{1.0, 2.0, 3.0, 4.0}, {-1.0, 0.5, 2.0, -3.0}};
  f.params.hgap = 200;
  f.build(5, 4);
  const int64_t first_new = f.state.next_symbiont_id;
  make_children(f.level, f.state, f.vc);
  auto profile = [&](const Symbiont& s) {
    std::vector<double> v;
    for (auto& st : f.vc.sample_states) v.push_back(bid(s.program, st.data(), kShape));
    return v;
  };
  int duplicates = 0, fresh = 0;
  for (const Symbiont& s : f.level.symbionts) {
    if (s.id < first_new) continue;
    ++fresh;
    auto a = profile(s);
    for (const Symbiont& o : f.level.symbionts) {
      if (o.id >= s.id) break;
      auto b = profile(o);
      if (std::fabs(a[0] - b[0]) <= 1e-5 && std::fabs(a[1] - b[1]) <= 1e-5) {
        ++duplicates;
        break;
      }
    }
  }
  EXPECT_GT(fresh, 100);
  return static_cast<double>(duplicates) / fresh;
}

TEST(Variation, DistinctBidsRejectsBehaviouralCopies) {
  // Without the check about half of all mutants bid like an existing
  // symbiont (mutations in introns, or programs stuck at a constant); with
  // it only those whose 50 retries all failed do (mostly constant-zero
  // programs, which most mutations leave at zero).
  double off = duplicate_fraction(false), on = duplicate_fraction(true);
  EXPECT_GT(off, 0.3);
  EXPECT_LT(on, off / 3);
}

}  // namespace
}  // namespace sbb

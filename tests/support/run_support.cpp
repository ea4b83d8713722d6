// tests/support/run_support.cpp: shared helpers of the
// run-file tests.
#include "tests/support/run_support.h"

#include <bit>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "experiments/cli/run_setup.h"
#include "physics/registry.h"
#include "runfile/h5.h"
#include "runfile/records.h"
#include "runfile/state_io.h"

namespace runfile::testing {

namespace fs = std::filesystem;

const char* const kCorridorConfig = R"([run]
name = "runfile-test"
seed = 11
threads = 1
checkpoint_every = 1
log_training_every = 2
[domain]
name = "corridor"
width = 7
height = 7
max_steps = 24
[sbb]
psize = 12
pgap = 4
hsize = 12
hgap = 6
omega = 5
max_prog_size = 16
[evaluation]
validation = 20
test = 20
seed = 99
[[phase]]
level = "new"
generations = 4
points = "start_goal"
[[phase]]
level = "new"
generations = 3
points = "start"
)";

Experiment::Experiment(const std::string& text, const std::vector<std::string>& sets)
    : cfg(sbb::Config::from_string(text, "test.toml")) {
  for (const std::string& s : sets) cfg.set(s);
  task = physics::make_task(cfg);
  rc = sbb::read_run_config(cfg, *task);
  toml = cfg.to_toml();
}

namespace {

// Stops the learner after `limit` completed generations, and keeps what
// the learner reports.
class Collector : public sbb::RunObserver {
 public:
  Collector(Finished& out, int64_t limit, std::atomic<bool>& stop)
      : out_(out), limit_(limit), stop_(stop) {}
  void on_generation(const sbb::RunState& s, const sbb::GenerationStats& st) override {
    out_.stats.push_back(st);
    if (limit_ >= 0 && s.generation >= limit_) stop_ = true;
  }
  void on_training_records(const sbb::RunState&,
                           const std::vector<sbb::TrainingRecord>& r) override {
    out_.records.insert(out_.records.end(), r.begin(), r.end());
  }

 private:
  Finished& out_;
  int64_t limit_;
  std::atomic<bool>& stop_;
};

Finished drive(RunFile& file, sbb::Learner& learner, int64_t stop_after, bool checkpoint_on_stop) {
  Finished out;
  std::atomic<bool> stop{false};
  Collector collect(out, stop_after, stop);
  RunRecorder recorder(file, learner.config(), &collect);
  learner.set_level_loader([&](const std::string& p, int n) {
    return load_levels(p, n, learner.task(), learner.config().params.registers);
  });
  if (learner.run(recorder, &stop)) {
    out.report = finish_run(file, learner);
  } else if (checkpoint_on_stop) {
    recorder.checkpoint_now(learner.state());
  }
  out.state = learner.state();
  return out;
}

}  // namespace

Finished run_recorded(const Experiment& e, const std::string& path, int64_t stop_after,
                      bool checkpoint_on_stop) {
  RunFile file = RunFile::create(path, e.toml, e.rc, *e.task, "test");
  sbb::Learner learner(*e.task, e.rc);
  return drive(file, learner, stop_after, checkpoint_on_stop);
}

Finished resume_recorded(const std::string& path) {
  RunFile file = RunFile::open(path);
  std::unique_ptr<RunSetup> setup = rebuild_run(file);
  std::optional<sbb::RunState> state = file.resume();
  sbb::Learner learner = state ? sbb::Learner(*setup->task, setup->rc, std::move(*state))
                               : sbb::Learner(*setup->task, setup->rc);
  return drive(file, learner, -1, true);
}

void copy_file(const std::string& from, const std::string& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

bool same_bits(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }

}  // namespace

void expect_same_level(const sbb::Level& a, const sbb::Level& b, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_EQ(a.symbionts.size(), b.symbionts.size());
  for (size_t i = 0; i < a.symbionts.size(); ++i) {
    const sbb::Symbiont &x = a.symbionts[i], &y = b.symbionts[i];
    SCOPED_TRACE("symbiont " + std::to_string(i));
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.action, y.action);
    EXPECT_EQ(x.created, y.created);
    EXPECT_TRUE(x.program.code == y.program.code);
    EXPECT_TRUE(x.program.effective == y.program.effective);
  }
  ASSERT_EQ(a.hosts.size(), b.hosts.size());
  for (size_t i = 0; i < a.hosts.size(); ++i) {
    const sbb::Host &x = a.hosts[i], &y = b.hosts[i];
    SCOPED_TRACE("host " + std::to_string(i));
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.members, y.members);
    EXPECT_EQ(x.context.episodes, y.context.episodes);
    EXPECT_TRUE(same_bits(x.context.sum_return, y.context.sum_return));
    EXPECT_EQ(x.created, y.created);
    ASSERT_EQ(x.outcomes.size(), y.outcomes.size());
    for (size_t k = 0; k < x.outcomes.size(); ++k) {
      EXPECT_EQ(x.outcomes[k].point_id, y.outcomes[k].point_id);
      EXPECT_TRUE(same_bits(x.outcomes[k].outcome.G, y.outcomes[k].outcome.G));
      EXPECT_TRUE(same_bits(x.outcomes[k].outcome.raw_return, y.outcomes[k].outcome.raw_return));
      EXPECT_EQ(x.outcomes[k].outcome.solved, y.outcomes[k].outcome.solved);
      EXPECT_EQ(x.outcomes[k].outcome.steps, y.outcomes[k].outcome.steps);
      EXPECT_EQ(x.outcomes[k].outcome.reason, y.outcomes[k].outcome.reason);
    }
  }
}

void expect_same_state(const sbb::RunState& a, const sbb::RunState& b) {
  ASSERT_EQ(a.frozen.size(), b.frozen.size());
  for (size_t l = 0; l < a.frozen.size(); ++l)
    expect_same_level(a.frozen[l], b.frozen[l], "frozen level " + std::to_string(l));
  expect_same_level(a.current, b.current, "current level");
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].id, b.points[i].id);
    for (size_t k = 0; k < a.points[i].v.size(); ++k)
      EXPECT_TRUE(same_bits(a.points[i].v[k], b.points[i].v[k])) << "point " << i << " v" << k;
  }
  EXPECT_EQ(a.next_symbiont_id, b.next_symbiont_id);
  EXPECT_EQ(a.next_host_id, b.next_host_id);
  EXPECT_EQ(a.next_point_id, b.next_point_id);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.phase_generation, b.phase_generation);
  EXPECT_EQ(a.generation, b.generation);
  EXPECT_EQ(a.phase_started, b.phase_started);
  EXPECT_EQ(a.point_rng.state(), b.point_rng.state());
  EXPECT_EQ(a.point_rng.increment(), b.point_rng.increment());
  EXPECT_EQ(a.variation_rng.state(), b.variation_rng.state());
  EXPECT_EQ(a.variation_rng.increment(), b.variation_rng.increment());
  EXPECT_EQ(sbb::fingerprint(a), sbb::fingerprint(b));
}

void expect_same_report(const sbb::ChampionReport& a, const sbb::ChampionReport& b) {
  EXPECT_EQ(a.level, b.level);
  EXPECT_EQ(a.host, b.host);
  EXPECT_EQ(a.host_id, b.host_id);
  EXPECT_EQ(a.validation_solved, b.validation_solved);
  EXPECT_EQ(a.validation_mean_G, b.validation_mean_G);
  EXPECT_EQ(a.validation.outcomes, b.validation.outcomes);
  EXPECT_EQ(a.validation.solved, b.validation.solved);
  EXPECT_TRUE(same_bits(a.validation.mean_G, b.validation.mean_G));
  EXPECT_EQ(a.test.outcomes, b.test.outcomes);
  EXPECT_EQ(a.test.solved, b.test.solved);
  EXPECT_TRUE(same_bits(a.test.mean_G, b.test.mean_G));
}

void expect_same_stats(const std::vector<sbb::GenerationStats>& a,
                       const std::vector<sbb::GenerationStats>& b, bool with_seconds) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("generation row " + std::to_string(i));
    const sbb::GenerationStats &x = a[i], &y = b[i];
    EXPECT_EQ(x.phase, y.phase);
    EXPECT_EQ(x.level, y.level);
    EXPECT_EQ(x.phase_generation, y.phase_generation);
    EXPECT_EQ(x.generation, y.generation);
    for (auto f : {&sbb::GenerationStats::shared_max, &sbb::GenerationStats::shared_mean,
                   &sbb::GenerationStats::shared_min, &sbb::GenerationStats::raw_max,
                   &sbb::GenerationStats::raw_mean, &sbb::GenerationStats::raw_min,
                   &sbb::GenerationStats::raw_median_max,
                   &sbb::GenerationStats::solved_max, &sbb::GenerationStats::mean_host_size,
                   &sbb::GenerationStats::mean_effective_length})
      EXPECT_TRUE(same_bits(x.*f, y.*f));
    EXPECT_EQ(x.symbionts, y.symbionts);
    EXPECT_EQ(x.episodes, y.episodes);
    EXPECT_EQ(x.steps, y.steps);
    // The per-host shared fitness (/generation_hosts).
    EXPECT_FALSE(x.host_ids.empty());
    EXPECT_EQ(x.host_ids, y.host_ids);
    ASSERT_EQ(x.host_shared.size(), y.host_shared.size());
    for (size_t k = 0; k < x.host_shared.size(); ++k) EXPECT_TRUE(same_bits(x.host_shared[k], y.host_shared[k]));
    if (with_seconds) {
      EXPECT_TRUE(same_bits(x.seconds, y.seconds));
    }
  }
}

void expect_same_episodes(const RunFile& a, const RunFile& b) {
  ASSERT_EQ(a.info().episodes, b.info().episodes);
  ASSERT_EQ(a.info().steps, b.info().steps);
  const EpisodeReader la = a.log(), lb = b.log();
  for (int64_t n = 0; n < a.info().episodes; ++n) {
    SCOPED_TRACE("episode " + std::to_string(n));
    LoggedEpisode x = la.read(n), y = lb.read(n);
    EXPECT_EQ(x.info.set, y.info.set);
    EXPECT_EQ(x.info.generation, y.info.generation);
    EXPECT_EQ(x.info.level, y.info.level);
    EXPECT_EQ(x.info.host, y.info.host);
    EXPECT_EQ(x.info.host_id, y.info.host_id);
    EXPECT_EQ(x.info.point.id, y.info.point.id);
    EXPECT_EQ(x.info.point.v, y.info.point.v);
    EXPECT_EQ(x.info.seed, y.info.seed);
    EXPECT_EQ(x.info.mode.points, y.info.mode.points);
    EXPECT_EQ(x.info.mode.reward, y.info.mode.reward);
    EXPECT_TRUE(x.info.outcome == y.info.outcome);
    EXPECT_EQ(x.info.start, y.info.start);
    EXPECT_EQ(x.info.length, y.info.length);
    EXPECT_EQ(x.observations, y.observations);
    EXPECT_EQ(x.raw_states, y.raw_states);
    EXPECT_EQ(x.actions, y.actions);
    EXPECT_EQ(x.rewards, y.rewards);
    EXPECT_EQ(x.terminated, y.terminated);
    EXPECT_EQ(x.truncated, y.truncated);
    EXPECT_EQ(x.path_host, y.path_host);
    EXPECT_EQ(x.path_host_id, y.path_host_id);
    EXPECT_EQ(x.path_symbiont, y.path_symbiont);
    // Bids: bit for bit (NaN padding compares equal by bits, not by ==).
    ASSERT_EQ(x.path_bid.size(), y.path_bid.size());
    for (size_t k = 0; k < x.path_bid.size(); ++k) EXPECT_TRUE(same_bits(x.path_bid[k], y.path_bid[k]));
  }
}

void expect_same_final_records(const std::string& a, const std::string& b, size_t levels) {
  h5::Handle fa = h5::open_file(a, false), fb = h5::open_file(b, false);
  for (size_t l = 0; l < levels; ++l) {
    SCOPED_TRACE("level " + std::to_string(l));
    const std::string level = "final/levels/level_" + std::to_string(l);
    ASSERT_TRUE(h5::exists(fa.id(), level + "/training") && h5::exists(fb.id(), level + "/training"));
    h5::Handle ta = h5::open_group(fa.id(), level + "/training"), tb = h5::open_group(fb.id(), level + "/training");
    const std::vector<HostPointOutcome> ra = read_table(ta.id(), host_test_columns()),
                                        rb = read_table(tb.id(), host_test_columns());
    ASSERT_EQ(ra.size(), rb.size());
    EXPECT_FALSE(ra.empty());
    for (size_t i = 0; i < ra.size(); ++i) {
      EXPECT_EQ(ra[i].host, rb[i].host);
      EXPECT_EQ(ra[i].point, rb[i].point);
      EXPECT_TRUE(ra[i].outcome == rb[i].outcome) << "row " << i;
    }
    h5::Handle pa = h5::open_group(ta.id(), "points"), pb = h5::open_group(tb.id(), "points");
    const std::vector<sbb::Point> xa = read_points(pa.id()), xb = read_points(pb.id());
    ASSERT_EQ(xa.size(), xb.size());
    for (size_t i = 0; i < xa.size(); ++i) {
      EXPECT_EQ(xa[i].id, xb[i].id);
      EXPECT_EQ(xa[i].v, xb[i].v);
    }
    ASSERT_TRUE(h5::exists(fa.id(), level + "/validation") && h5::exists(fb.id(), level + "/validation"));
    h5::Handle va = h5::open_group(fa.id(), level + "/validation"), vb = h5::open_group(fb.id(), level + "/validation");
    EXPECT_EQ(h5::attr_int(va.id(), "champion"), h5::attr_int(vb.id(), "champion"));
    EXPECT_EQ(h5::read_all<int32_t>(va.id(), "solved"), h5::read_all<int32_t>(vb.id(), "solved"));
    EXPECT_EQ(h5::read_all<double>(va.id(), "mean_G"), h5::read_all<double>(vb.id(), "mean_G"));
  }
  EXPECT_FALSE(h5::exists(fa.id(), "training_points"));
  EXPECT_FALSE(h5::exists(fb.id(), "training_points"));
}

}  // namespace runfile::testing

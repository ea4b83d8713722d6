// runfile/records.cpp: the columns of every record (records.h).
// Units: "G" is the domain's episodic reward G(h, p); "-" a count or index.
#include "runfile/records.h"

#include <algorithm>
#include <iterator>

namespace runfile {

namespace {
template <class R>
using C = Columns<R>;
}  // namespace

const C<sbb::Outcome>& outcome_columns() {
  using O = sbb::Outcome;
  static const C<O> c = {
      field<O>("G", &O::G, "G", "outcome G(h, p), >= 0"),
      field<O>("solved", &O::solved, "", "the domain's solved test"),
      field<O>("steps", &O::steps, "steps", "atomic actions taken"),
      field<O>("raw_return", &O::raw_return, "reward", "sum of the step rewards"),
      field<O>("reason", &O::reason, "-", "why it ended (index into `/task/end_reasons`)"),
  };
  return c;
}

const C<sbb::Point>& point_columns() {
  using P = sbb::Point;
  static const C<P> c = {
      field<P>("id", &P::id, "-", "point id (training: population id; evaluation sets: index)"),
      field<P>("v", &P::v, "domain",
               "all 8 values (`/task/point_names` name the first `point_dim`)", Width::point),
  };
  return c;
}

const C<sbb::PointOutcome>& point_outcome_columns() {
  using P = sbb::PointOutcome;
  static const C<P> c = C<P>{field<P>("point_id", &P::point_id, "-", "the point")} +
                        embed<P, sbb::Outcome>("", &P::outcome, outcome_columns());
  return c;
}

const C<sbb::GenerationStats>& generation_columns() {
  using G = sbb::GenerationStats;
  static const C<G> c = {
      field<G>("phase", &G::phase, "-", "phase index"),
      field<G>("level", &G::level, "-", "level under evolution"),
      field<G>("phase_generation", &G::phase_generation, "-", "0-based within the phase"),
      field<G>("generation", &G::generation, "-", "0-based within the run"),
      field<G>("shared_max", &G::shared_max, "-", "highest host shared fitness, Eq. 3.1"),
      field<G>("shared_mean", &G::shared_mean, "-", "mean host shared fitness"),
      field<G>("shared_min", &G::shared_min, "-", "lowest host shared fitness"),
      field<G>("raw_max", &G::raw_max, "G", "best host's mean G over the point population"),
      field<G>("raw_mean", &G::raw_mean, "G", "hosts' mean G, averaged"),
      field<G>("raw_min", &G::raw_min, "G", "worst host's mean G"),
      field<G>("raw_median_max", &G::raw_median_max, "G",
               "best host's median G over the point population"),
      field<G>("solved_max", &G::solved_max, "fraction", "best host's fraction of points solved"),
      field<G>("mean_host_size", &G::mean_host_size, "symbionts", "symbionts per host"),
      field<G>("symbionts", &G::symbionts, "-", "symbionts alive after cleanup"),
      field<G>("mean_effective_length", &G::mean_effective_length, "instructions",
               "instructions after intron removal, mean over symbionts"),
      field<G>("episodes", &G::episodes, "-", "episodes run"),
      field<G>("steps", &G::steps, "steps", "atomic steps run"),
      field<G>("seconds", &G::seconds, "s",
               "wall time (the only column that differs between identical runs)"),
  };
  return c;
}

const C<GenerationHost>& generation_host_columns() {
  using H = GenerationHost;
  static const C<H> c = {
      field<H>("generation", &H::generation, "-", "the generation (a row of `/generations`)"),
      field<H>("host_id", &H::host_id, "-",
               "a host evaluated in it (before removal), ascending id"),
      field<H>("shared", &H::shared, "-", "its shared fitness, Eq. 3.1"),
  };
  return c;
}

const C<EpisodeRow>& episode_columns() {
  using E = EpisodeRow;
  static const std::vector<std::string> sets(std::begin(kEpisodeSetNames),
                                             std::end(kEpisodeSetNames));
  static const C<E> c =
      C<E>{
          field<E>(
              "start", [](auto& e) -> auto& { return e.info.start; }, "-", "first row in `/steps`"),
          field<E>(
              "length", [](auto& e) -> auto& { return e.info.length; }, "steps",
              "number of steps (>= 1)"),
          field<E>(
              "set", [](auto& e) -> auto& { return e.info.set; }, "-", "which episodes", Width::one,
              sets),
          field<E>(
              "generation", [](auto& e) -> auto& { return e.info.generation; }, "-",
              "training: the generation it was played in; test: generations the run completed"),
          field<E>(
              "level", [](auto& e) -> auto& { return e.info.level; }, "-",
              "the policy's top level"),
          field<E>(
              "host", [](auto& e) -> auto& { return e.info.host; }, "-",
              "the host's index in that level when played"),
          field<E>(
              "host_id", [](auto& e) -> auto& { return e.info.host_id; }, "-", "the host"),
          field<E>(
              "point_id", [](auto& e) -> auto& { return e.info.point.id; }, "-",
              "training: point population id; test: index in the test set"),
          field<E>(
              "point", [](auto& e) -> auto& { return e.info.point.v; }, "domain",
              "the point's values", Width::point),
          field<E>(
              "seed", [](auto& e) -> auto& { return e.info.seed; }, "-",
              "seed of the stream that drew the point: `[run] seed` or `[evaluation] seed`"),
          field<E>(
              "mode_points", [](auto& e) -> auto& { return e.info.mode.points; }, "-",
              "point routine it ran under (`/task/point_routines`)"),
          field<E>(
              "mode_reward", [](auto& e) -> auto& { return e.info.mode.reward; }, "-",
              "reward mode (`/task/reward_modes`)"),
          field<E>(
              "context_known", [](auto& e) -> auto& { return e.info.context_known; }, "",
              "training: the host's context before the episode is logged"),
          field<E>(
              "context_episodes", [](auto& e) -> auto& { return e.info.context.episodes; },
              "episodes", "that context: episodes played before"),
          field<E>(
              "context_sum_return", [](auto& e) -> auto& { return e.info.context.sum_return; },
              "reward", "that context: their summed return (pinball's budget, Eq. 4.1)"),
      } +
      embed<E, sbb::Outcome>(
          "", [](auto& e) -> auto& { return e.info.outcome; }, outcome_columns()) +
      C<E>{
          field<E>("final_observation", &E::final_observation, "domain",
                   "the observation after the last step", Width::state),
          field<E>("final_raw_state", &E::final_raw_state, "domain",
                   "the raw state after the last step", Width::raw),
      };
  return c;
}

const C<StepRow>& step_columns() {
  using S = StepRow;
  static const C<S> c = [] {
    C<S> c = {
        field<S>("observation", &S::observation, "domain",
                 "what the policy saw (absent when `observation_is_raw_state`)", Width::state),
        field<S>("raw_state", &S::raw_state, "domain", "the plant's state", Width::raw),
        field<S>("action", &S::action, "-", "the atomic action taken"),
        field<S>("reward", &S::reward, "reward", "the step's reward r(t)"),
        field<S>("terminated", &S::terminated, "",
                 "after the step; TRUE only on a terminated episode's last step"),
        field<S>("truncated", &S::truncated, "",
                 "after the step; TRUE only on a truncated episode's last step"),
        field<S>("path_host", &S::path_host, "-",
                 "at each level (column l), the index of the host that decided", Width::path),
        field<S>("path_host_id", &S::path_host_id, "-", "... its id", Width::path),
        field<S>("path_symbiont", &S::path_symbiont, "-",
                 "... the id of the symbiont that won the bid", Width::path),
        field<S>("path_bid", &S::path_bid, "-", "... its bid", Width::path),
    };
    c[0].optional = true;
    return c;
  }();
  return c;
}

const C<sbb::Symbiont>& symbiont_columns() {
  using S = sbb::Symbiont;
  static const C<S> c = {
      field<S>("id", &S::id, "-", "symbiont id, ascending"),
      field<S>("created", &S::created, "-", "generation it was made in"),
      field<S>("action", &S::action, "-",
               "level 0: an atomic action; above: a host index of the level below"),
      computed<S, int32_t>(
          "code_length", [](const S& s) { return static_cast<int32_t>(s.program.code.size()); },
          [](S& s, int32_t n) { s.program.code.resize(static_cast<size_t>(std::max(n, 0))); },
          "instructions", "rows of `code` it owns (the program as evolved)"),
  };
  return c;
}

const C<sbb::Host>& host_columns() {
  using H = sbb::Host;
  static const C<H> c = {
      field<H>("id", &H::id, "-", "host id, ascending"),
      field<H>("created", &H::created, "-", "generation it was made in"),
      computed<H, int32_t>(
          "member_count", [](const H& h) { return static_cast<int32_t>(h.members.size()); },
          [](H& h, int32_t n) { h.members.resize(static_cast<size_t>(std::max(n, 0))); }, "-",
          "values of `members` it owns (symbiont ids, ascending)"),
      field<H>(
          "context_episodes", [](auto& h) -> auto& { return h.context.episodes; }, "episodes",
          "its context: episodes played in this phase"),
      field<H>(
          "context_sum_return", [](auto& h) -> auto& { return h.context.sum_return; }, "reward",
          "its context: their summed return"),
      computed<H, int32_t>(
          "outcome_count", [](const H& h) { return static_cast<int32_t>(h.outcomes.size()); },
          [](H& h, int32_t n) { h.outcomes.resize(static_cast<size_t>(std::max(n, 0))); }, "-",
          "rows of the `outcome_*` columns it owns (ascending point id)"),
  };
  return c;
}

const C<sbb::PointOutcome>& host_outcome_columns() {
  using P = sbb::PointOutcome;
  static const C<P> c = embed<P, P>(
      "outcome_", [](auto& p) -> auto& { return p; }, point_outcome_columns());
  return c;
}

const C<HostPointOutcome>& host_test_columns() {
  using H = HostPointOutcome;
  static const C<H> c =
      C<H>{
          field<H>("host", &H::host, "-", "host index in the level"),
          field<H>(
              "point", &H::point, "-",
              "index in the point set (`test`: `/final/test_points`; `training`: its `points`)"),
      } +
      embed<H, sbb::Outcome>("", &H::outcome, outcome_columns());
  return c;
}

const C<PolicyNode>& policy_node_columns() {
  using P = PolicyNode;
  static const C<P> c = {
      field<P>("level", &P::level, "-", "level of the host"),
      field<P>("host", &P::host, "-", "the host's index in its level"),
      field<P>("host_id", &P::host_id, "-", "the host"),
      field<P>("symbiont_id", &P::symbiont_id, "-", "one of its members"),
      field<P>("action", &P::action, "-",
               "level 0: atomic action; above: the host index one level down it names"),
      field<P>("effective_length", &P::effective_length, "instructions",
               "the member's program after intron removal"),
      field<P>("parent", &P::parent, "-",
               "row of the symbiont naming this host (-1: the champion itself)"),
  };
  return c;
}

const C<sbb::PhaseConfig>& schedule_columns() {
  using P = sbb::PhaseConfig;
  static const std::vector<std::string> actions(std::begin(kLevelActionNames),
                                                std::end(kLevelActionNames));
  static const C<P> c = {
      field<P>("level", &P::level, "-", "what the phase does to the hierarchy", Width::one,
               actions),
      field<P>("generations", &P::generations, "-", "generations to run (0 for load phases)"),
      field<P>(
          "mode_points", [](auto& p) -> auto& { return p.mode.points; }, "-",
          "its point routine (`/task/point_routines`)"),
      field<P>(
          "mode_reward", [](auto& p) -> auto& { return p.mode.reward; }, "-",
          "its reward mode (`/task/reward_modes`)"),
      field<P>("load_levels", &P::load_levels, "-", "load: how many levels (0 = all)"),
      field<P>("points", &P::points, "", "the point routine's name, as configured"),
      field<P>("reward", &P::reward, "", "the reward mode's name, as configured"),
      field<P>("load_from", &P::load_from, "", "load: the run file (\"\" otherwise)"),
  };
  return c;
}

const Attributes<TaskShape>& task_attributes() {
  using T = TaskShape;
  static const Attributes<T> a = {
      attribute<T>("state_dim", &T::state_dim, "observation size"),
      attribute<T>("raw_dim", &T::raw_dim, "raw state size"),
      attribute<T>("point_dim", &T::point_dim, "meaningful values of a point"),
      attribute<T>("num_actions", &T::num_actions, "atomic actions"),
      attribute<T>("registers", &T::registers, "[sbb] registers (0: no programs)"),
      attribute<T>("evaluation_mode_points", [](auto& t) -> auto& { return t.evaluation_mode.points; },
                   "the validation and test sets' point routine"),
      attribute<T>("evaluation_mode_reward", [](auto& t) -> auto& { return t.evaluation_mode.reward; },
                   "their reward mode"),
  };
  return a;
}

const Attributes<sbb::RunState>& state_attributes() {
  using S = sbb::RunState;
  static const Attributes<S> a = {
      attribute<S>("next_symbiont_id", &S::next_symbiont_id, "the next new symbiont's id"),
      attribute<S>("next_host_id", &S::next_host_id, "the next new host's id"),
      attribute<S>("next_point_id", &S::next_point_id, "the next new point's id"),
      attribute<S>("phase", &S::phase, "the phase under way (0-based)"),
      attribute<S>("phase_generation", &S::phase_generation, "generations done in it"),
      attribute<S>("generation", &S::generation, "generations done in the run"),
      attribute<S>("phase_started", &S::phase_started, "the phase's level action is done"),
      computed_attribute<S, uint64_t>(
          "point_rng_state", [](const S& s) { return s.point_rng.state(); },
          [](S& s, uint64_t v) { s.point_rng.restore(v, s.point_rng.increment()); },
          "the point generator (sbb::Rng)"),
      computed_attribute<S, uint64_t>(
          "point_rng_increment", [](const S& s) { return s.point_rng.increment(); },
          [](S& s, uint64_t v) { s.point_rng.restore(s.point_rng.state(), v); }, ""),
      computed_attribute<S, uint64_t>(
          "variation_rng_state", [](const S& s) { return s.variation_rng.state(); },
          [](S& s, uint64_t v) { s.variation_rng.restore(v, s.variation_rng.increment()); },
          "the variation generator (sbb::Rng)"),
      computed_attribute<S, uint64_t>(
          "variation_rng_increment", [](const S& s) { return s.variation_rng.increment(); },
          [](S& s, uint64_t v) { s.variation_rng.restore(s.variation_rng.state(), v); }, ""),
  };
  return a;
}

const Attributes<CheckpointRows>& checkpoint_row_attributes() {
  using C = CheckpointRows;
  static const Attributes<C> a = {
      attribute<C>("generation_rows", &C::generation_rows, "rows of /generations"),
      attribute<C>("generation_host_rows", &C::generation_host_rows, "rows of /generation_hosts"),
      attribute<C>("episode_rows", &C::episode_rows, "logged episodes"),
      attribute<C>("step_rows", &C::step_rows, "logged steps"),
  };
  return a;
}

const Attributes<sbb::RunConfig>& schedule_attributes() {
  using R = sbb::RunConfig;
  static const Attributes<R> a = {
      attribute<R>("evaluation_seed", [](auto& r) -> auto& { return r.evaluation.seed; },
                   "[evaluation] seed: fixes the validation and test sets"),
      attribute<R>("validation", [](auto& r) -> auto& { return r.evaluation.validation; },
                   "validation points"),
      attribute<R>("test", [](auto& r) -> auto& { return r.evaluation.test; }, "test points"),
      attribute<R>("checkpoint_every", &R::checkpoint_every, "generations between checkpoints"),
      attribute<R>("log_training_every", &R::log_training_every,
                   "training episodes are logged every N generations (0 = never)"),
  };
  return a;
}

std::vector<DocumentedTable> documented_tables() {
  return {
      {"generations", markdown(generation_columns())},
      {"generation_hosts", markdown(generation_host_columns())},
      {"episodes", markdown(episode_columns())},
      {"steps", markdown(step_columns())},
      {"symbionts", markdown(symbiont_columns())},
      {"hosts", markdown(host_columns())},
      {"host_outcomes", markdown(host_outcome_columns())},
      {"points", markdown(point_columns())},
      {"results", markdown(point_outcome_columns())},
      {"host_tests", markdown(host_test_columns())},
      {"policy_tree", markdown(policy_node_columns())},
      {"schedule", markdown(schedule_columns())},
  };
}

}  // namespace runfile

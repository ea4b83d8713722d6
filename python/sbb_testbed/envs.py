"""sbb_testbed.envs: the testbed's domains as Gymnasium environments.

    env = PinballEnv(world="data/worlds/pinball_hard.maze", plant="box2d")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Every episode is the project's own (sbb::Task::make_episode through the
registry, as `sbb run` builds it from a configuration's [domain] table), so
the states, rewards and end tests are those of docs/pinball.md and
docs/truck.md bit for bit, and the errors are the CLI's. Episodes are the
learner's validation and test episodes: no host context (pinball's budget
is then tau = 10,000, Eq. 4.1: the step cap), the domain's evaluation
reward unless `reward=` names another.

Starts: reset() draws one with the domain's own point routine from a
generator seeded through `self.np_random` (so reset(seed=s) repeats), or
takes `options={"start": ...}` in `sbb step --start`'s order (pinball: x, y;
truck: x, y, theta_s[, theta_c]), or `options={"point": ...}`, a whole
point in the task's point_names() order.
"""

import json
import os

import numpy as np

from . import _core
from . import spaces

if spaces.HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
    import gymnasium
    _EnvBase = gymnasium.Env
else:
    gymnasium = None

    class _EnvBase:
        """What gymnasium.Env gives a subclass, for machines without gymnasium."""
        metadata = {"render_modes": []}
        render_mode = None
        spec = None
        _np_random = None
        _np_random_seed = None

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random, self._np_random_seed = spaces._rng()
            return self._np_random

        @property
        def np_random_seed(self):
            if self._np_random is None:
                self._np_random, self._np_random_seed = spaces._rng()
            return self._np_random_seed

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random, self._np_random_seed = spaces._rng(seed)

        @property
        def unwrapped(self):
            return self

        def close(self):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *args):
            self.close()
            return False

        def __str__(self):
            return f"<{type(self).__name__} instance>"


def worlds_dir():
    """The shipped worlds: beside an installed package, else the source tree's data/worlds."""
    here = os.path.join(os.path.dirname(__file__), "worlds")
    return here if os.path.isdir(here) else os.path.join(_core.source_dir, "data", "worlds")


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as a [domain] value")


def make_task(domain, world, **keys):
    """The task a configuration's [domain] table `name = domain, world =
    world, **keys` makes (physics::make_task): any key docs/pinball.md or
    docs/truck.md lists. Errors are the CLI's (sbb::ConfigError, world file
    errors with file and line), raised as RuntimeError."""
    world = os.fspath(world)
    lines = ["[domain]", f"name = {_toml_value(domain)}", f"world = {_toml_value(os.path.abspath(world))}"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in keys.items() if v is not None]
    return _core.Task("\n".join(lines) + "\n", f"<{domain} environment>", os.path.abspath(world))


class SbbEnv(_EnvBase):
    """The common part of the testbed's environments (one task, one episode)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, task, routine, reward, render_mode=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.task = task
        self._routine = task.routine_index(routine)
        self._reward = task.reward_index(reward)
        self._points = task.evaluation_mode[0]
        self._episode = _core.Episode(task)
        self._closed = False
        self._last_action = None

    # --- Gymnasium's API ----------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._check_open()
        options = dict(options or {})
        if "point" in options:
            point = [float(v) for v in options.pop("point")]
        elif "start" in options:
            point = self._point_from_start([float(v) for v in options.pop("start")])
        else:
            rng = _core.Rng(int(self.np_random.integers(0, 2**63 - 1)), 1)
            point = self.task.sample_point(self._routine, rng)
        if options:
            raise ValueError(f"reset: unknown options {sorted(options)} (expected 'start' or 'point')")
        obs = self._episode.reset(point, self._routine, self._reward)
        self._last_action = None
        return obs, {"point": np.asarray(point), "raw_state": self._episode.raw_state()}

    def step(self, action):
        self._check_open()
        obs, reward, terminated, truncated = self._step(action)
        info = {"raw_state": self._episode.raw_state()}
        if terminated or truncated:
            info["outcome"] = self._episode.outcome()
        return obs, float(reward), bool(terminated), bool(truncated), info

    def render(self):
        """The current frame (render_mode "rgb_array"): the world and the
        episode so far drawn by the domain's own drawing code (`sbb world
        draw`), with the step and the last action as its title; H x W x 3
        uint8. None when render_mode is None, as Gymnasium's rule says."""
        self._check_open()
        if self.render_mode is None:
            return None
        return self._episode.render(self._title())

    def close(self):
        """Releases the simulator; closing twice is harmless."""
        self._closed = True

    # --- extras -------------------------------------------------------------
    @property
    def raw_state(self):
        return self._episode.raw_state()

    def outcome(self):
        """The episode's outcome as the learner scores it: G, solved, steps,
        raw_return, reason."""
        return self._episode.outcome()

    def _title(self):
        """The frame's title, in `sbb replay --video`'s format: the step and
        the action that led to it."""
        names = self.task.action_names
        a = self._last_action
        what = "start" if a is None else "action " + (names[a] if isinstance(a, int) else f"steering {a:.4g} rad")
        return _core.frame_title("", self._episode.steps, -1, what, [])

    def _step(self, action):
        a = _as_int_action(action)
        self._last_action = a
        return self._episode.step(a)

    def _check_open(self):
        if self._closed:
            raise RuntimeError(f"{type(self).__name__} is closed")


def _as_int_action(action):
    a = np.asarray(action)
    if a.shape not in ((), (1,)) or not np.issubdtype(a.dtype, np.integer):
        raise ValueError(f"expected an integer action, got {action!r}")
    return int(a.reshape(()))


class PinballEnv(SbbEnv):
    """Pinball (thesis 4.1, docs/pinball.md): a ball in a polygon maze.

    Discrete(5): 0 = +x, 1 = +y, 2 = -x, 3 = -y, 4 = none. Rewards: -5 a
    thrust, -1 for none, +10,000 the step reaching the exit (terminated);
    truncated when the budget tau = 10,000 is spent (Eq. 4.1 for
    evaluation episodes). Observation: x, y, xdot, ydot (float64).

    goal: "maze" (the maze's exit), "random" (a random exit per episode,
    the thesis's goal diversity: the point routine start_exit), or (x, y),
    another global exit (thesis 5.2.5). Other [domain] keys (observation,
    box2d_world_steps, tau, ...) pass through as keyword arguments.
    """

    def __init__(self, world=None, plant="box2d", goal="maze", render_mode=None, **domain_keys):
        world = world or os.path.join(worlds_dir(), "pinball_hard.maze")
        if "exit" in domain_keys:  # the [domain] key's name for the global exit
            goal = domain_keys.pop("exit")
        exit_ = None
        routine = "start"
        if isinstance(goal, str):
            if goal == "random":
                routine = "start_exit"
            elif goal != "maze":
                raise ValueError(f"goal: expected \"maze\", \"random\" or (x, y), got {goal!r}")
        else:
            exit_ = [float(v) for v in goal]
            if len(exit_) != 2:
                raise ValueError(f"goal: expected (x, y), got {goal!r}")
        task = make_task("pinball", world, plant=plant, exit=exit_, **domain_keys)
        super().__init__(task, routine, "budget", render_mode)
        self.action_space = spaces.Discrete(task.num_actions)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(task.state_dim,), dtype=np.float64)
        # The global exit, for starts given without one.
        self._exit = task.sample_point(task.routine_index("start"), _core.Rng(1, 1))[2:4]

    def _point_from_start(self, start):
        if len(start) != 2:
            raise ValueError(f"start: expected X,Y (two numbers), got {len(start)} value(s)")
        return start + list(self._exit)


class TruckEnv(SbbEnv):
    """Truck reversal with a wall (thesis 4.2, 5.3, docs/truck.md).

    Discrete(3) steering (the world's steering_deg list: in the thesis world
    0 = straight, 1 = +30 deg, 2 = -30 deg), or with continuous=True a Box
    steering angle in rad (tree GP's action, clamped by the plant). Reward
    0 on every step but the last, which carries G (Eq. 4.2, or Eq. 5.1 with
    reward="spatiotemporal"); terminated at the dock, a wall, a jackknife,
    the field's edge; truncated at Dmax steps. Observation: x, y, theta_c,
    theta_s (float64, angles in (-pi, pi]).
    """

    def __init__(self, world=None, plant="kinematic", continuous=False, reward="standard",
                 render_mode=None, **domain_keys):
        world = world or os.path.join(worlds_dir(), "thesis.truck")
        task = make_task("truck", world, plant=plant, **domain_keys)
        super().__init__(task, "start", reward, render_mode)
        self.continuous = bool(continuous)
        if self.continuous:
            name, unit, lo, hi = task.continuous_action
            self.action_space = spaces.Box(lo, hi, shape=(1,), dtype=np.float64)
        else:
            self.action_space = spaces.Discrete(task.num_actions)
        lo = np.array([-np.inf, -np.inf, -np.pi, -np.pi])
        self.observation_space = spaces.Box(lo, -lo, shape=(4,), dtype=np.float64)

    def _point_from_start(self, start):
        if len(start) not in (3, 4):
            raise ValueError(f"start: expected X,Y,THETA_S[,THETA_C] (metres, radians), got {len(start)} values")
        x, y, theta_s = start[:3]
        theta_c = start[3] if len(start) == 4 else theta_s
        return [x, y, theta_c, theta_s]

    def _step(self, action):
        if not self.continuous:
            return super()._step(action)
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (1,) or not np.isfinite(a[0]):
            raise ValueError(f"expected one finite steering angle (rad), got {action!r}")
        self._last_action = float(a[0])
        return self._episode.step_continuous(float(a[0]))

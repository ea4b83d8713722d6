"""sbb_testbed.vector: n episodes of one environment stepped together in C++.

    envs = VectorEnv("sbb/Truck-v0", 64, threads=2)
    obs, info = envs.reset(seed=1)                 # obs: 64 x 4 float64
    obs, rew, term, trunc, info = envs.step(actions)  # actions: 64 ints

The episodes are the single environment's (the same task, point routine
and reward), stepped by C++ threads with Python's GIL released
(_core.Batch). Autoreset follows Gymnasium's vector API default,
AutoresetMode.NEXT_STEP: the step after a sub-environment's episode ended
resets it (its action is ignored) and returns its first observation, a
reward of 0 and terminated = truncated = False. Discrete actions only.
info["point"] holds each sub-environment's current start (n x point_dim).
"""

import numpy as np

from . import _core
from . import spaces
from .envs import PinballEnv, TruckEnv

# Environment ids (as registered with gymnasium) and their classes and keyword arguments.
ENV_IDS = {
    "sbb/Pinball-v0": (PinballEnv, {}),
    "sbb/PinballReference-v0": (PinballEnv, {"plant": "reference"}),
    "sbb/PinballRandomGoal-v0": (PinballEnv, {"goal": "random"}),
    "sbb/Truck-v0": (TruckEnv, {}),
    "sbb/TruckDynamic-v0": (TruckEnv, {"plant": "dynamic"}),
    "sbb/TruckContinuous-v0": (TruckEnv, {"continuous": True}),
}


def make(name, **kwargs):
    """A single environment by id (without gymnasium: gymnasium.make's
    stand-in for the ids above)."""
    if name not in ENV_IDS:
        raise ValueError(f"unknown environment {name!r} (expected one of {', '.join(ENV_IDS)})")
    cls, defaults = ENV_IDS[name]
    return cls(**{**defaults, **kwargs})


class VectorEnv:
    """n sub-environments of environment `name` (an id of ENV_IDS, or an
    environment instance to copy the task of) in `threads` C++ threads
    (default 1: a kinematic truck or reference pinball step costs well under
    a thread's wake-up, docs/performance.md "Python"; more threads pay off
    for the Bullet truck and Box2D pinball when cores are free)."""

    metadata = {"autoreset_mode": "NextStep"}

    def __init__(self, name, n, threads=None, **kwargs):
        env = make(name, **kwargs) if isinstance(name, str) else name
        if getattr(env, "continuous", False):
            raise ValueError("VectorEnv: continuous actions are not supported; use continuous=False")
        self.env = env  # the single environment the batch copies
        self.num_envs = int(n)
        self.threads = int(threads or 1)
        self._batch = _core.Batch(env.task, self.num_envs, self.threads, env._points, env._reward)
        self._routine = env._routine
        self.single_action_space = env.action_space
        self.single_observation_space = env.observation_space
        # The batched spaces, as Gymnasium's vector environments have them
        # (gymnasium.spaces.MultiDiscrete; without gymnasium, None).
        self.action_space = None
        if spaces.HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
            from gymnasium.spaces import MultiDiscrete
            self.action_space = MultiDiscrete([int(env.action_space.n)] * self.num_envs)
        dim = env.observation_space.shape[0]
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(self.num_envs, dim), dtype=np.float64)
        if spaces.HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
            try:  # gymnasium >= 1.1 names the modes
                from gymnasium.vector import AutoresetMode
                self.metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}
            except ImportError:
                pass
        self._seeded = False

    def reset(self, *, seed=None, options=None):
        """Resets every sub-environment; with `seed`, sub-environment i draws
        its starts from generator (seed + i) from now on."""
        if options:
            raise ValueError("VectorEnv.reset: options are not supported")
        if seed is not None or not self._seeded:
            self._batch.seed(int(seed) if seed is not None else int(np.random.SeedSequence().entropy % 2**63))
            self._seeded = True
        return self._batch.reset(self._routine), {"point": self._batch.points()}

    def step(self, actions):
        obs, rew, term, trunc = self._batch.step(np.asarray(actions, dtype=np.int64), self._routine)
        return obs, rew, term, trunc, {"point": self._batch.points()}

    def close(self):
        self.env.close()

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False

"""sbb_testbed.runs: run files from Python (docs/python.md, "Run files").

    run = sbb_testbed.open_run("runs/pinball-quick-seed1.h5")
    run.config["sbb"]["psize"]; run.generations["best_G"]; run.levels
    policy = run.champion()              # the C++ champion, deciding in C++
    action = policy.act(obs)             # the action `sbb replay --policy` takes
    ep = run.episode(0)                  # a logged episode as numpy arrays
    env = run.make_env()                 # an environment on the run's world and plant

The records are read by sbbruns (experiments/scripts/sbbruns.py, the
analyses' reader, shipped in this package as sbb_testbed.sbbruns): one code
path for report.py and for Python users. The champion's decisions are made
by the project's own policy graph (sbb::PolicyGraph over the levels
runfile::stored_levels reads), so they are the C++ decisions bit for bit.
"""

import os
import tempfile

from . import _core
from . import sbbruns


class Policy:
    """A stored host deciding through the C++ policy graph.

    act(obs) -> int, the atomic action; decide(obs) -> (action, path), path
    being (level, host id, winning symbiont id, bid) from the top level down."""

    def __init__(self, path, level=-1, host_id=-1):
        self._p = _core.Policy(os.fspath(path), level, host_id)
        self.level = self._p.level
        self.host_id = self._p.host_id

    def act(self, obs):
        return self._p.act(obs)

    def decide(self, obs):
        return self._p.decide(obs)

    __call__ = act

    def __repr__(self):
        return f"Policy(host {self.host_id}, level {self.level})"


class Run:
    """One run file: configuration, generation table, levels, episodes,
    champion (attributes and methods of sbbruns.Trial, plus the below)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self.trial = sbbruns.Trial(self.path)

    def __getattr__(self, name):  # run.config, run.generations, run.levels, run.seed, ...
        if name == "trial":
            raise AttributeError(name)
        return getattr(self.trial, name)

    def champion(self, level=None, host_id=None):
        """The champion (or host `host_id` of `level`) as a Policy."""
        if (level is None) != (host_id is None):
            raise ValueError("champion: give both level and host_id, or neither")
        return Policy(self.path, -1 if level is None else level, -1 if host_id is None else host_id)

    def episode(self, k):
        """Logged episode k (0-based, any set) as sbbruns.Episode: observation
        ((N+1) x state_dim), raw ((N+1) x raw_dim), action, reward,
        terminated, truncated (N), the decision path (path_host,
        path_symbiont, path_bid: N x levels), point, host_id, level, G, solved."""
        return self.trial.episode(k)

    def frames(self, k):
        """The frames of logged episode k, as `sbb replay RUN --episode k
        --video` encodes them (one per logged state, H x W x 3 uint8, drawn
        by the domain's drawing code with the step, the action and the bids
        as the title), one at a time."""
        film = _core.Film(self.path, k)
        for j in range(len(film)):
            yield film.frame(j)

    def frame_titles(self, k):
        """The titles of episode k's frames."""
        film = _core.Film(self.path, k)
        return [film.title(j) for j in range(len(film))]

    def episode_count(self):
        return self.trial.episode_count()

    def make_env(self, render_mode=None):
        """An environment on the run's logged world (a copy in a temporary
        folder, kept while the environment lives) and its [domain] keys."""
        from .envs import PinballEnv, TruckEnv
        domain = dict(self.trial.config.get("domain", {}))
        name = domain.pop("name", self.trial.domain)
        domain.pop("world", None)
        self._world_dir = tempfile.TemporaryDirectory(prefix="sbb-run-world-")
        world = os.path.join(self._world_dir.name, self.trial.world_name or "world")
        with open(world, "w") as f:
            f.write(self.trial.world_text)
        if name == "pinball":
            return PinballEnv(world=world, render_mode=render_mode, **domain)
        if name == "truck":
            return TruckEnv(world=world, render_mode=render_mode, **domain)
        raise ValueError(f"{self.path}: no environment for the {name} domain")


def open_run(path):
    """Opens a run file (docs/hdf5-layout.md) for reading."""
    return Run(path)

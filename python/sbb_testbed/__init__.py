"""sbb_testbed: the sbb-testbed's environments, run files and champions from
Python (docs/python.md).

    import sbb_testbed as sbb
    env = sbb.PinballEnv(plant="box2d")                   # Gymnasium's Env API
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(4)
    policy = sbb.open_run("runs/pinball-quick-seed1.h5").champion()
    action = policy.act(obs)

Built by the project's CMake (python/CMakeLists.txt); from a build tree:
PYTHONPATH=build/python /usr/bin/python3. With gymnasium installed the
environments subclass gymnasium.Env, their spaces are gymnasium.spaces,
and the ids of ENV_IDS are registered, so gymnasium.make("sbb/Pinball-v0")
works; without it the same classes run on small local spaces.
"""

import os as _os

# VectorEnv's threads are OpenMP's. OpenMP's default wait policy spins
# between steps, which on a machine with other work (or more threads than
# free cores) costs a scheduler time slice per step (docs/performance.md,
# "Python": 2 threads ran 20x slower than 1 on a loaded 2-core machine).
# Waiting passively costs microseconds per step. It must be set before
# libgomp loads with the module; OMP_WAIT_POLICY=active in the environment
# keeps the spinning.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from . import _core  # noqa: E402
from .envs import PinballEnv, SbbEnv, TruckEnv, make_task, worlds_dir
from .runs import Policy, Run, open_run
from .spaces import HAVE_GYMNASIUM
from .vector import ENV_IDS, VectorEnv, make

__all__ = ["PinballEnv", "TruckEnv", "SbbEnv", "VectorEnv", "make", "make_task", "open_run",
           "Run", "Policy", "ENV_IDS", "HAVE_GYMNASIUM", "worlds_dir"]

if HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
    import gymnasium as _gymnasium

    for _id, (_cls, _kwargs) in ENV_IDS.items():
        if _id not in _gymnasium.registry:
            _gymnasium.register(id=_id, entry_point=f"{_cls.__module__}:{_cls.__name__}", kwargs=_kwargs)

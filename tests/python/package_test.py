"""tests/python/package_test.py: sbb_testbed/__init__.py's wiring to
gymnasium. gymnasium is not a Debian package, so this installs a stand-in
`gymnasium` (only the names the package uses: Env, spaces.Discrete,
spaces.Box, spaces.MultiDiscrete, register, registry,
vector.AutoresetMode) in a scratch folder and checks, in a fresh
interpreter, that with it the environments subclass gymnasium.Env, their
spaces are gymnasium's classes, the ids are registered with entry points
that name the classes, and a vector environment states its autoreset mode
as gymnasium's enum; without it (this machine), the local spaces."""

import os
import subprocess
import sys
import textwrap
import unittest

from support import BINARY_DIR, scratch

FAKE = {
    "__init__.py": """
        from . import spaces, vector
        registry = {}
        class Env:
            metadata = {}
            _np_random = None
            def reset(self, *, seed=None, options=None):
                import numpy as np
                if seed is not None or self._np_random is None:
                    self._np_random = np.random.default_rng(seed)
            @property
            def np_random(self):
                if self._np_random is None:
                    self.reset()
                return self._np_random
        class _Spec:
            def __init__(self, entry_point, kwargs):
                self.entry_point, self.kwargs = entry_point, kwargs
        def register(id, entry_point, kwargs=None):
            registry[id] = _Spec(entry_point, kwargs or {})
    """,
    "spaces.py": """
        import numpy as np
        class Discrete:
            def __init__(self, n, seed=None, start=0):
                self.n, self.start, self.shape, self.dtype = np.int64(n), np.int64(start), (), np.dtype(np.int64)
        class Box:
            def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
                self.shape, self.dtype = tuple(shape), np.dtype(dtype)
                self.low = np.full(self.shape, low, dtype=dtype) if np.isscalar(low) else np.asarray(low, dtype=dtype)
                self.high = np.full(self.shape, high, dtype=dtype) if np.isscalar(high) else np.asarray(high, dtype=dtype)
        class MultiDiscrete:
            def __init__(self, nvec):
                self.nvec = np.asarray(nvec)
    """,
    "vector.py": """
        import enum
        class AutoresetMode(enum.Enum):
            NEXT_STEP = "NextStep"
            SAME_STEP = "SameStep"
            DISABLED = "Disabled"
    """,
}

CHECK = """
import importlib, gymnasium, sbb_testbed as sbb
assert sbb.HAVE_GYMNASIUM
env = sbb.PinballEnv(plant="reference")
assert isinstance(env, gymnasium.Env)
assert type(env.action_space) is gymnasium.spaces.Discrete and int(env.action_space.n) == 5
assert type(env.observation_space) is gymnasium.spaces.Box
obs, info = env.reset(seed=3)
assert obs.shape == (4,)
for id, (cls, kwargs) in sbb.ENV_IDS.items():
    spec = gymnasium.registry[id]
    module, name = spec.entry_point.split(":")
    assert getattr(importlib.import_module(module), name) is cls, id
    assert spec.kwargs == kwargs, id
made = sbb.make("sbb/TruckContinuous-v0")
assert type(made.action_space) is gymnasium.spaces.Box
v = sbb.VectorEnv("sbb/Truck-v0", 3)
assert v.metadata["autoreset_mode"] is gymnasium.vector.AutoresetMode.NEXT_STEP
assert type(v.action_space) is gymnasium.spaces.MultiDiscrete and list(v.action_space.nvec) == [3, 3, 3]
print("ok")
"""

WITHOUT = """
import sbb_testbed as sbb
from sbb_testbed import spaces
assert not sbb.HAVE_GYMNASIUM
env = sbb.TruckEnv()
assert type(env.action_space) is spaces._LocalDiscrete
assert type(env.observation_space) is spaces._LocalBox
assert sbb.VectorEnv("sbb/Truck-v0", 2).metadata["autoreset_mode"] == "NextStep"
print("ok")
"""


class PackageTest(unittest.TestCase):
    def run_python(self, code, extra_path=None):
        path = os.path.join(os.path.abspath(BINARY_DIR), "python")
        env = {**os.environ, "PYTHONPATH": path if extra_path is None else extra_path + os.pathsep + path}
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                           cwd=scratch(self))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), "ok")

    def test_with_gymnasium(self):
        d = scratch(self)
        os.makedirs(os.path.join(d, "gymnasium"))
        for name, text in FAKE.items():
            with open(os.path.join(d, "gymnasium", name), "w") as f:
                f.write(textwrap.dedent(text))
        self.run_python(CHECK, extra_path=d)

    def test_without_gymnasium(self):
        try:
            import gymnasium  # noqa: F401
            self.skipTest("gymnasium is installed here")
        except ImportError:
            pass
        self.run_python(WITHOUT)


if __name__ == "__main__":
    unittest.main()

"""tests/python/runs_test.py: sbb_testbed.runs (open_run, Run, Policy).

Each test makes its run file with a tiny `sbb run` (nothing evolved is
pinned: the bid arithmetic may change) and compares the package against
the C++ side run in the same test: the logged decisions of the C++
champion, `sbb replay --policy` and `sbb info`-free reads of the file with
h5py.
"""

import os
import tomllib
import unittest

import h5py
import numpy as np

import sbb_testbed as sbb
from support import sbb as run_sbb, tiny_run

TEST = 2  # /episodes set of test episodes (docs/hdf5-layout.md)


def bits(x):
    """A double's bits, so that NaN equals NaN and 0.0 differs from -0.0."""
    return int(np.array(x, dtype=np.float64).view(np.int64))


class PinballRunTest(unittest.TestCase):
    CONFIG = "experiments/pinball/quick.toml"

    @classmethod
    def setUpClass(cls):
        cls.holder = unittest.TestCase()
        cls.path = tiny_run(cls.holder, cls.CONFIG)

    @classmethod
    def tearDownClass(cls):
        cls.holder.doCleanups()

    def test_configuration_generations_levels(self):
        run = sbb.open_run(self.path)
        with h5py.File(self.path, "r") as f:
            text = f["config/toml"].asstr()[()]
            rows = f["generations/generation"].shape[0]
            levels = int(f["final"].attrs["levels"])
            n_episodes = f["episodes/set"].shape[0]
        self.assertEqual(run.config, tomllib.loads(text))
        self.assertEqual(run.config["sbb"]["psize"], 12)  # the --set of the tiny run
        self.assertEqual(len(run.generations["generation"]), rows)
        self.assertEqual(rows, sum(p["generations"] for p in run.config["phase"]))
        self.assertIsInstance(run.generations["generation"], np.ndarray)
        self.assertEqual(len(run.levels), levels)
        self.assertEqual(run.episode_count(), n_episodes)
        with self.assertRaisesRegex(IndexError, "out of range"):
            run.episode(n_episodes)

    def test_champion_acts_as_the_cpp_champion(self):
        """Over every logged test episode of the champion, act(obs) is the
        logged action and decide(obs) the logged decision path (host ids,
        winning symbionts, bids bit for bit), as `sbb replay --policy`
        (run here too) finds them."""
        run = sbb.open_run(self.path)
        policy = run.champion()
        self.assertEqual(policy.host_id, run.trial.champion.host_id)
        checked = 0
        for ep in run.trial.test_episodes():
            self.assertEqual(ep.host_id, policy.host_id)
            for t in range(len(ep.action)):
                obs = ep.observation[t]
                self.assertEqual(policy.act(obs), int(ep.action[t]), f"episode {ep.number}, step {t}")
                action, path = policy.decide(obs)
                self.assertEqual(action, int(ep.action[t]))
                for level, host_id, symbiont, bid in path:
                    self.assertEqual(symbiont, int(ep.path_symbiont[t][level]))
                    self.assertEqual(bits(bid), bits(ep.path_bid[t][level]), f"episode {ep.number}, step {t}")
                checked += 1
            code, out, _ = run_sbb("replay", self.path, "--episode", str(ep.number), "--policy", check=False)
            self.assertEqual(code, 0, out)
        self.assertGreater(checked, 0, "no logged test steps to compare")

    def test_champion_drives_an_environment(self):
        """The champion in a Python loop over run.make_env() replays its
        logged test episode: the same states, rewards and end."""
        run = sbb.open_run(self.path)
        policy = run.champion()
        env = run.make_env()
        ep = run.trial.test_episodes(limit=1)[0]
        obs, _ = env.reset(options={"point": ep.point[:len(run.trial.point_names)]})
        np.testing.assert_array_equal(obs, ep.observation[0])
        for t in range(len(ep.action)):
            obs, reward, terminated, truncated, info = env.step(policy.act(obs))
            self.assertEqual(obs.tolist(), ep.observation[t + 1].tolist(), f"step {t}")
            self.assertEqual(info["raw_state"].tolist(), ep.raw[t + 1].tolist())
            self.assertEqual(reward, float(ep.reward[t]))
            self.assertEqual((terminated, truncated), (bool(ep.terminated[t]), bool(ep.truncated[t])))
        self.assertTrue(terminated or truncated)
        self.assertEqual(info["outcome"]["G"], ep.G)

    def test_episode_arrays_replay_in_the_environment(self):
        """run.episode(k), the first and the last logged test episodes: its
        logged actions played in the environment from its point give its
        states and rewards (the C++ simulation against the Python reader)."""
        run = sbb.open_run(self.path)
        env = run.make_env()
        with h5py.File(self.path, "r") as f:
            sets = f["episodes/set"][()]
        tests = np.flatnonzero(sets == TEST)
        self.assertGreater(len(tests), 0)
        for k in sorted({int(tests[0]), int(tests[-1])}):
            ep = run.episode(k)
            self.assertEqual((ep.number, ep.set), (k, TEST))
            n = len(ep.action)
            self.assertEqual(ep.observation.shape, (n + 1, env.task.state_dim))
            self.assertEqual((len(ep.reward), len(ep.terminated), len(ep.truncated)), (n, n, n))
            obs, _ = env.reset(options={"point": ep.point[:len(run.trial.point_names)]})
            for t in range(n):
                obs, reward, *_ = env.step(int(ep.action[t]))
                self.assertEqual(obs.tolist(), ep.observation[t + 1].tolist())
                self.assertEqual(reward, float(ep.reward[t]))

    def test_errors(self):
        with self.assertRaises(RuntimeError):
            sbb.open_run(self.path).champion(level=0, host_id=-5)
        with self.assertRaisesRegex(ValueError, "observation of 4 values"):
            sbb.open_run(self.path).champion().act(np.zeros(3))
        missing = os.path.join(os.path.dirname(self.path), "missing.h5")
        with self.assertRaises(Exception):
            sbb.open_run(missing)


class TruckRunTest(PinballRunTest):
    CONFIG = "experiments/truck/quick.toml"


if __name__ == "__main__":
    unittest.main()

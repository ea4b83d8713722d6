"""tests/python/vector_test.py: sbb_testbed.vector (VectorEnv, make).

The batch is checked against single environments (an independent path:
one sbb::Episode each, stepped from Python) started at the batch's points
with the same actions, through several autoresets; and against itself with
another thread count."""

import unittest

import numpy as np

import sbb_testbed as sbb


def roll(envs, steps, seed, action_seed=0):
    """Steps a VectorEnv with seeded random actions: the list of
    (actions, obs, rewards, terminated, truncated, points)."""
    obs, info = envs.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    out = [(None, obs, None, None, None, info["point"])]
    n_actions = int(envs.single_action_space.n)
    for _ in range(steps):
        a = rng.integers(n_actions, size=envs.num_envs)
        obs, r, te, tr, info = envs.step(a)
        out.append((a, obs, r, te, tr, info["point"]))
    return out


class VectorEnvTest(unittest.TestCase):
    def check_against_single(self, name, n, steps, **kwargs):
        envs = sbb.VectorEnv(name, n, threads=2, **kwargs)
        trace = roll(envs, steps, seed=3)
        single = [sbb.make(name, **kwargs) for _ in range(n)]
        ended = [False] * n
        resets = 0
        for i, env in enumerate(single):
            o, _ = env.reset(options={"point": trace[0][5][i]})
            np.testing.assert_array_equal(o, trace[0][1][i])
        for k in range(1, len(trace)):
            a, obs, r, te, tr, points = trace[k]
            for i, env in enumerate(single):
                if ended[i]:  # next-step autoreset: reset, action ignored, reward 0
                    o, _ = env.reset(options={"point": points[i]})
                    np.testing.assert_array_equal(o, obs[i])
                    self.assertEqual((r[i], te[i], tr[i]), (0.0, False, False))
                    ended[i] = False
                    resets += 1
                    continue
                o, rew, t1, t2, _ = env.step(int(a[i]))
                np.testing.assert_array_equal(o, obs[i], f"sub-environment {i}, step {k}")
                self.assertEqual((rew, t1, t2), (r[i], bool(te[i]), bool(tr[i])))
                ended[i] = t1 or t2
        return trace, resets

    def test_truck_equals_single_environments(self):
        # The kinematic truck ends within Dmax = 1000 steps at the latest.
        _, resets = self.check_against_single("sbb/Truck-v0", 4, 1200)
        self.assertGreaterEqual(resets, 4, "every sub-environment should have been reset at least once")

    def test_pinball_equals_single_environments(self):
        _, resets = self.check_against_single("sbb/PinballReference-v0", 3, 2500)
        self.assertGreaterEqual(resets, 1)

    def test_threads_do_not_change_results(self):
        a = roll(sbb.VectorEnv("sbb/Truck-v0", 8, threads=1), 300, seed=5)
        b = roll(sbb.VectorEnv("sbb/Truck-v0", 8, threads=2), 300, seed=5)
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x[1], y[1])
            np.testing.assert_array_equal(x[5], y[5])

    def test_seeded_reset_repeats_and_shapes(self):
        envs = sbb.VectorEnv("sbb/Truck-v0", 5, threads=2)
        o1, i1 = envs.reset(seed=9)
        o2, i2 = envs.reset(seed=9)
        np.testing.assert_array_equal(o1, o2)
        self.assertEqual(o1.shape, (5, 4))
        self.assertEqual(o1.dtype, np.float64)
        self.assertEqual(len({tuple(p) for p in i1["point"]}), 5, "sub-environments share a start")
        obs, r, te, tr, _ = envs.step(np.zeros(5, dtype=np.int64))
        self.assertEqual((obs.shape, r.shape, te.shape, tr.shape), ((5, 4), (5,), (5,), (5,)))
        self.assertEqual((te.dtype, tr.dtype), (np.bool_, np.bool_))
        self.assertIn(str(envs.metadata["autoreset_mode"]).split(".")[-1].replace("_", "").lower(),
                      ("nextstep",))

    def test_bad_actions(self):
        envs = sbb.VectorEnv("sbb/Truck-v0", 3, threads=1)
        envs.reset(seed=1)
        with self.assertRaisesRegex(ValueError, "expected 3 actions"):
            envs.step([0, 0])
        with self.assertRaisesRegex(ValueError, "action 5 is not one of 0..2"):
            envs.step([0, 5, 0])
        with self.assertRaisesRegex(ValueError, "continuous"):
            sbb.VectorEnv("sbb/TruckContinuous-v0", 2)
        with self.assertRaisesRegex(ValueError, "unknown environment"):
            sbb.VectorEnv("sbb/Nothing-v0", 2)


if __name__ == "__main__":
    unittest.main()

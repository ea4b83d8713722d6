"""tests/python/envs_test.py: sbb_testbed.envs (PinballEnv, TruckEnv).

- The API check: Gymnasium's documented rules for Env (reset(*, seed=None,
  options=None) -> (obs, info); step(action) -> (obs, reward, terminated,
  truncated, info) with a float reward and bool flags; observations and
  sampled actions inside their spaces; a seeded reset repeats; metadata
  names the render modes and fps; render() in "rgb_array" mode is H x W x 3
  uint8; close() twice is harmless), written here, since gymnasium (and its
  env_checker) is not a Debian package.
- Episodes equal `sbb step` bit for bit for the same start and actions, on
  every plant.
- Bad input gets the CLI's messages.
"""

import inspect
import os
import unittest

import numpy as np

import sbb_testbed as sbb
from support import SOURCE_DIR, WORLDS, sbb as run_sbb, sbb_step, scratch

PINBALL = os.path.join(WORLDS, "pinball_hard.maze")
TRUCK = os.path.join(WORLDS, "thesis.truck")


def make_envs(render_mode=None):
    return [sbb.PinballEnv(world=PINBALL, plant="reference", render_mode=render_mode),
            sbb.PinballEnv(world=PINBALL, plant="box2d", render_mode=render_mode),
            sbb.TruckEnv(world=TRUCK, plant="kinematic", render_mode=render_mode),
            sbb.TruckEnv(world=TRUCK, plant="kinematic", continuous=True, render_mode=render_mode)]


def play(env, seed, steps, action_seed=0):
    """Random actions (drawn from a seeded generator, as inputs) from a
    seeded reset: (first obs, info, [(action, obs, reward, terminated,
    truncated, info)])."""
    obs, info = env.reset(seed=seed)
    env.action_space.seed(action_seed)
    out = []
    for _ in range(steps):
        a = env.action_space.sample()
        o, r, te, tr, inf = env.step(a)
        out.append((a, o, r, te, tr, inf))
        if te or tr:
            break
    return obs, info, out


class ApiTest(unittest.TestCase):
    """Gymnasium's Env rules (gymnasium.farama.org/api/env)."""

    def test_reset_and_step_signatures(self):
        for env in make_envs():
            reset = inspect.signature(env.reset).parameters
            self.assertEqual(list(reset), ["seed", "options"])
            for p in reset.values():
                self.assertEqual(p.kind, inspect.Parameter.KEYWORD_ONLY)
                self.assertIsNone(p.default)
            self.assertEqual(list(inspect.signature(env.step).parameters), ["action"])

    def test_returned_types_are_in_the_spaces(self):
        for env in make_envs():
            with self.subTest(env=type(env).__name__, space=repr(env.action_space)):
                obs, info = env.reset(seed=5)
                self.assertIsInstance(info, dict)
                self.assertIsInstance(obs, np.ndarray)
                self.assertEqual(obs.dtype, env.observation_space.dtype)
                self.assertIn(obs, env.observation_space)
                _, _, steps = play(env, 5, 300)
                self.assertGreater(len(steps), 0)
                for a, o, r, te, tr, inf in steps:
                    self.assertIn(a, env.action_space)
                    self.assertIn(o, env.observation_space, f"after action {a}")
                    self.assertEqual(o.dtype, env.observation_space.dtype)
                    self.assertIsInstance(r, float)
                    self.assertIsInstance(te, bool)
                    self.assertIsInstance(tr, bool)
                    self.assertIsInstance(inf, dict)

    def test_seeded_resets_repeat(self):
        for env in make_envs():
            a = play(env, 11, 60)
            b = play(env, 11, 60)
            np.testing.assert_array_equal(a[0], b[0])
            self.assertEqual(len(a[2]), len(b[2]))
            for x, y in zip(a[2], b[2]):
                np.testing.assert_array_equal(x[1], y[1])
                self.assertEqual(x[2:5], y[2:5])
            # Another seed, another start; an unseeded reset continues the generator.
            c, _ = env.reset(seed=12)
            self.assertFalse(np.array_equal(a[0], c))
            d, _ = env.reset()
            self.assertFalse(np.array_equal(c, d))

    def test_metadata_render_and_close(self):
        for env in make_envs(render_mode="rgb_array"):
            self.assertIn("rgb_array", env.metadata["render_modes"])
            self.assertGreater(env.metadata["render_fps"], 0)
            env.reset(seed=2)
            env.step(env.action_space.sample())
            frame = env.render()
            self.assertIsInstance(frame, np.ndarray)
            self.assertEqual(frame.dtype, np.uint8)
            self.assertEqual(frame.ndim, 3)
            self.assertEqual(frame.shape[2], 3)
            self.assertGreater(frame.shape[0], 100)
            self.assertGreater(frame.shape[1], 100)
            self.assertGreater(len(np.unique(frame.reshape(-1, 3), axis=0)), 3, "a blank frame")
            env.close()
            env.close()
        env = sbb.PinballEnv(world=PINBALL)
        env.reset(seed=1)
        self.assertIsNone(env.render(), "render_mode None renders nothing")
        with self.assertRaisesRegex(ValueError, "render_mode"):
            sbb.PinballEnv(world=PINBALL, render_mode="human")

    def test_frames_follow_the_episode(self):
        env = sbb.PinballEnv(world=PINBALL, plant="reference", render_mode="rgb_array")
        env.reset(options={"start": [0.2, 0.9]})
        first = env.render()
        for _ in range(10):
            env.step(0)
        self.assertEqual(env.render().shape, first.shape)
        self.assertFalse(np.array_equal(env.render(), first), "the frame did not change with the ball")

    def test_spaces(self):
        p = sbb.PinballEnv(world=PINBALL)
        self.assertEqual(int(p.action_space.n), 5)
        self.assertEqual(p.observation_space.shape, (4,))
        t = sbb.TruckEnv(world=TRUCK)
        self.assertEqual(int(t.action_space.n), 3)
        c = sbb.TruckEnv(world=TRUCK, continuous=True)
        self.assertEqual(c.action_space.shape, (1,))
        lo, hi = c.task.continuous_action[2:]
        self.assertEqual((float(c.action_space.low[0]), float(c.action_space.high[0])), (lo, hi))


class SbbStepTest(unittest.TestCase):
    """An episode through the environment equals `sbb step` (the CLI's
    plant-level replay) for the same start and actions, bit for bit."""

    def check_pinball(self, plant, seed):
        env = sbb.PinballEnv(world=PINBALL, plant=plant)
        obs0, info, steps = play(env, seed, 150, action_seed=seed)
        start = info["point"][:2]
        rows = sbb_step(PINBALL, start, [int(s[0]) for s in steps], plant=plant)
        self.assertEqual(len(rows), len(steps) + 1)
        cols = ["x", "y", "xdot", "ydot"]
        np.testing.assert_array_equal(obs0, [float(rows[0][c]) for c in cols])
        for k, (a, o, r, te, tr, _) in enumerate(steps, 1):
            row = rows[k]
            self.assertEqual(int(row["action"]), int(a))
            # Exact equality: sbb step prints 17 significant digits.
            self.assertEqual(o.tolist(), [float(row[c]) for c in cols], f"{plant}: step {k}")
            self.assertEqual(r, float(row["reward"]), f"{plant}: step {k}")
            self.assertEqual(te, row["terminal"] == "1", f"{plant}: step {k}")

    def test_pinball_reference(self):
        self.check_pinball("reference", 3)

    def test_pinball_box2d(self):
        self.check_pinball("box2d", 4)

    def check_truck(self, plant, seed):
        env = sbb.TruckEnv(world=TRUCK, plant=plant)
        obs0, info, steps = play(env, seed, 5000, action_seed=seed)
        self.assertTrue(steps[-1][3] or steps[-1][4], "the episode did not end within 5000 steps")
        x, y, theta_c, theta_s = info["point"]
        rows = sbb_step(TRUCK, [x, y, theta_s, theta_c], [int(s[0]) for s in steps], plant=plant)
        self.assertEqual(len(rows), len(steps) + 1)
        cols = ["x", "y", "theta_c", "theta_s"]
        np.testing.assert_array_equal(obs0, [float(rows[0][c]) for c in cols])
        for k, (a, o, r, te, tr, inf) in enumerate(steps, 1):
            row = rows[k]
            self.assertEqual(o.tolist(), [float(row[c]) for c in cols], f"{plant}: step {k}")
            self.assertEqual(r, float(row["reward"]), f"{plant}: step {k}")
        self.assertEqual(rows[-1]["terminal"], "1")
        self.assertEqual(steps[-1][5]["outcome"]["reason"], rows[-1]["reason"])
        self.assertEqual(steps[-1][5]["outcome"]["G"], float(rows[-1]["reward"]))

    def test_truck_kinematic(self):
        self.check_truck("kinematic", 6)

    def test_truck_dynamic(self):
        self.check_truck("dynamic", 7)

    def test_continuous_steering_is_the_plant_s(self):
        """A continuous action equal to an atomic one's angle steers the same
        (the plant takes the angle; the atomic action names it)."""
        atomic = sbb.TruckEnv(world=TRUCK)
        cont = sbb.TruckEnv(world=TRUCK, continuous=True)
        a, _ = atomic.reset(seed=9)
        b, _ = cont.reset(seed=9)
        np.testing.assert_array_equal(a, b)
        o1, *_ = atomic.step(0)  # straight: angle 0 in every world
        o2, *_ = cont.step(np.array([0.0]))
        np.testing.assert_array_equal(o1, o2)


class ErrorTest(unittest.TestCase):
    """Bad input: a Python exception with the CLI's message."""

    def cli_error(self, *args, stdin=None):
        code, _, err = run_sbb(*args, stdin=stdin, check=False)
        self.assertNotEqual(code, 0)
        return err.strip()

    def test_bad_world_file(self):
        d = scratch(self)
        bad = os.path.join(d, "bad.maze")
        with open(bad, "w") as f:
            f.write("polygon 0.1 0.1 0.2 0.2\nball_radius -3\n")
        err = self.cli_error("step", "--world", bad, "--start", "0.5,0.5", "--actions", "-", stdin="4\n")
        with self.assertRaises(RuntimeError) as c:
            sbb.PinballEnv(world=bad)
        message = str(c.exception)
        # The CLI's message (after its "sbb step: error: " or "error: ") is the exception's.
        core = err.split("error: ", 1)[-1]
        self.assertIn(core, message)
        self.assertIn("bad.maze:", message)

        badt = os.path.join(d, "bad.truck")
        with open(badt, "w") as f:
            f.write("[field]\nx = [0, 200]\n")
        err = self.cli_error("step", "--world", badt, "--start", "10,0,0", "--actions", "-", stdin="0\n")
        with self.assertRaises(RuntimeError) as c:
            sbb.TruckEnv(world=badt)
        self.assertIn(err.split("error: ", 1)[-1], str(c.exception))

    def test_missing_world_file(self):
        with self.assertRaisesRegex(RuntimeError, "cannot find the maze file"):
            sbb.PinballEnv(world=os.path.join(scratch(self), "nowhere.maze"))

    def test_action_outside_the_space(self):
        pinball_start = lambda p: p[:2]                   # sbb step --start X,Y
        truck_start = lambda p: [p[0], p[1], p[3], p[2]]  # X,Y,THETA_S,THETA_C
        for env, world, to_start, bad in [
                (sbb.PinballEnv(world=PINBALL, plant="reference"), PINBALL, pinball_start, 7),
                (sbb.TruckEnv(world=TRUCK), TRUCK, truck_start, 3),
                (sbb.TruckEnv(world=TRUCK), TRUCK, truck_start, -1)]:
            _, info = env.reset(seed=1)
            start = ",".join(repr(float(v)) for v in to_start(info["point"]))
            err = self.cli_error("step", "--world", world, "--start", start, "--actions", "-",
                                 stdin=f"{bad}\n")
            self.assertIn(f"action {bad} is not one of", err)
            with self.assertRaises(ValueError) as c:
                env.step(bad)
            self.assertIn(str(c.exception), err, "not the CLI's message")
            self.assertNotIn(bad, env.action_space)
            with self.assertRaisesRegex(ValueError, "integer action"):
                env.step(0.5)

    def test_step_after_the_end_without_reset(self):
        env = sbb.PinballEnv(world=PINBALL, plant="reference")
        with self.assertRaisesRegex(RuntimeError, "reset"):
            env.step(4)
        env.reset(seed=1)
        truncated = False
        for _ in range(20000):
            *_, terminated, truncated, info = env.step(4)  # "none" costs 1: the budget ends it
            if terminated or truncated:
                break
        self.assertTrue(truncated)
        self.assertEqual(info["outcome"]["reason"], "budget")
        with self.assertRaisesRegex(RuntimeError, "after the episode ended.*reset"):
            env.step(4)
        env.reset(seed=1)
        env.step(4)  # a reset makes it steppable again

    def test_bad_start_and_options(self):
        env = sbb.PinballEnv(world=PINBALL)
        with self.assertRaisesRegex(ValueError, "X,Y"):
            env.reset(options={"start": [0.5]})
        with self.assertRaisesRegex(ValueError, "unknown options"):
            env.reset(options={"speed": 3})
        with self.assertRaisesRegex(ValueError, "point routine|goal"):
            sbb.PinballEnv(world=PINBALL, goal="elsewhere")


class RewardTest(unittest.TestCase):
    """The thesis's rewards (4.1.5, Eq. 4.2) as docs/pinball.md and
    docs/truck.md state them."""

    def test_pinball_costs_and_goal(self):
        env = sbb.PinballEnv(world=PINBALL, plant="reference")
        env.reset(options={"start": [0.2, 0.9]})
        self.assertEqual(env.step(4)[1], -1.0)
        self.assertEqual(env.step(0)[1], -5.0)
        # A start beside the exit, pushed into it: +10,000 and terminated.
        _, info = env.reset(seed=1)
        ex, ey = info["point"][2:]
        env.reset(options={"start": [ex, ey + 0.05]})
        for _ in range(50):
            obs, r, terminated, truncated, info = env.step(3)  # -y, towards the exit
            if terminated or truncated:
                break
        self.assertTrue(terminated)
        self.assertEqual(r, 10000.0)
        self.assertEqual(info["outcome"]["reason"], "exit")
        self.assertTrue(info["outcome"]["solved"])

    def test_truck_pays_at_the_end(self):
        env = sbb.TruckEnv(world=TRUCK)
        _, _, steps = play(env, 2, 5000)
        self.assertTrue(all(s[2] == 0.0 for s in steps[:-1]))
        self.assertEqual(steps[-1][2], steps[-1][5]["outcome"]["G"])
        self.assertGreaterEqual(steps[-1][2], 0.0)


class GoalTest(unittest.TestCase):
    def test_goals(self):
        maze = sbb.PinballEnv(world=PINBALL)
        _, info = maze.reset(seed=1)
        alt = sbb.PinballEnv(world=PINBALL, goal=(0.9, 0.9))
        _, alt_info = alt.reset(seed=1)
        self.assertEqual(alt_info["point"][2:].tolist(), [0.9, 0.9])
        self.assertNotEqual(info["point"][2:].tolist(), [0.9, 0.9])
        rnd = sbb.PinballEnv(world=PINBALL, goal="random")
        exits = {tuple(rnd.reset(seed=s)[1]["point"][2:]) for s in range(4)}
        self.assertEqual(len(exits), 4, "goal='random' should draw an exit per episode")


if __name__ == "__main__":
    unittest.main()

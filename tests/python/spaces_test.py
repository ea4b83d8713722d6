"""tests/python/spaces_test.py: sbb_testbed.spaces, the local Discrete and
Box used without gymnasium (with gymnasium, gymnasium's own: the same
checks then hold for them). Gymnasium's rules: contains() accepts exactly
the space's members (integers in range for Discrete; arrays of the shape,
a castable dtype and within the bounds for Box), sample() is a member,
seed(s) makes sample() repeat and returns [s]."""

import unittest

import numpy as np

from sbb_testbed import spaces


class DiscreteTest(unittest.TestCase):
    def test_members(self):
        d = spaces.Discrete(5)
        self.assertEqual(int(d.n), 5)
        self.assertEqual(d.shape, ())
        self.assertEqual(d.dtype, np.int64)
        for x in (0, 4, np.int64(2), np.array(3)):
            self.assertIn(x, d)
        for x in (-1, 5, 2.0, "1", np.array([1]), None):
            self.assertNotIn(x, d)

    def test_sample_and_seed(self):
        d = spaces.Discrete(5)
        self.assertEqual(d.seed(42), [42])
        a = [d.sample() for _ in range(50)]
        d.seed(42)
        self.assertEqual(a, [d.sample() for _ in range(50)])
        self.assertTrue(all(x in d for x in a))
        self.assertEqual(set(int(x) for x in a), set(range(5)), "50 draws should reach every action")
        self.assertEqual(int(d.sample(mask=np.array([0, 0, 1, 0, 0], dtype=np.int8))), 2)


class BoxTest(unittest.TestCase):
    def test_members(self):
        b = spaces.Box(np.array([-1.0, 0.0]), np.array([1.0, np.inf]), shape=(2,), dtype=np.float64)
        self.assertEqual(b.shape, (2,))
        self.assertEqual(b.dtype, np.float64)
        np.testing.assert_array_equal(b.low, [-1.0, 0.0])
        np.testing.assert_array_equal(b.high, [1.0, np.inf])
        self.assertIn(np.array([0.5, 1e9]), b)
        self.assertIn(np.array([1.0, 0.0]), b)  # bounds are inside
        self.assertNotIn(np.array([1.5, 0.0]), b)
        self.assertNotIn(np.array([0.0, -0.1]), b)
        self.assertNotIn(np.array([0.0, 0.0, 0.0]), b)
        self.assertNotIn(np.array([0.0 + 1j, 0.0]), b)  # complex does not cast to float64

    def test_scalar_bounds_and_sampling(self):
        b = spaces.Box(-2.0, 3.0, shape=(3,), dtype=np.float64)
        np.testing.assert_array_equal(b.low, [-2.0] * 3)
        self.assertEqual(b.seed(7), [7])
        a = [b.sample() for _ in range(100)]
        b.seed(7)
        for x, y in zip(a, [b.sample() for _ in range(100)]):
            np.testing.assert_array_equal(x, y)
        for x in a:
            self.assertIn(x, b)
        u = spaces.Box(-np.inf, np.inf, shape=(2,), dtype=np.float64)
        self.assertTrue(all(np.all(np.isfinite(u.sample())) for _ in range(20)))

    def test_bad_bounds(self):
        with self.assertRaises(ValueError):
            spaces.Box(np.array([1.0]), np.array([0.0]), dtype=np.float64)


if __name__ == "__main__":
    unittest.main()

"""sbb_testbed.spaces: the action and observation spaces of the environments.

When gymnasium can be imported these are gymnasium.spaces.Discrete and
gymnasium.spaces.Box themselves. Otherwise (gymnasium is not a Debian
package, and the test suite runs without it) they are the small classes
below, with the attributes and methods of Gymnasium's that the environments
and their users need: `n`, `start`, `shape`, `dtype`, `low`, `high`,
`sample()`, `contains()` (and `in`), `seed()` and `np_random`.
"""

import numpy as np

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym
    from gymnasium.spaces import Box, Discrete  # noqa: F401
    HAVE_GYMNASIUM = True
except ImportError:
    _gym = None
    HAVE_GYMNASIUM = False


def _rng(seed=None):
    """A numpy Generator as gymnasium.utils.seeding.np_random makes it
    (PCG64 from a SeedSequence), and the seed it used."""
    if seed is not None and not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
    ss = np.random.SeedSequence(None if seed is None else int(seed))
    return np.random.Generator(np.random.PCG64(ss)), ss.entropy


class _Space:
    def __init__(self, shape, dtype, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds the space's generator; returns [the seed used], as Gymnasium does."""
        self._np_random, used = _rng(seed)
        return [used]

    def __contains__(self, x):
        return self.contains(x)


class _LocalDiscrete(_Space):
    """{start, ..., start + n - 1}, as gymnasium.spaces.Discrete."""

    def __init__(self, n, seed=None, start=0):
        if int(n) <= 0:
            raise ValueError(f"Discrete: n must be positive, got {n}")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask=None):
        if mask is not None:
            mask = np.asarray(mask, dtype=np.int8)
            if mask.shape != (int(self.n),):
                raise ValueError(f"Discrete.sample: mask must have shape ({int(self.n)},)")
            allowed = np.flatnonzero(mask == 1)
            if len(allowed) == 0:
                return self.start
            return self.start + np.int64(self.np_random.choice(allowed))
        return self.start + np.int64(self.np_random.integers(int(self.n)))

    def contains(self, x):
        if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return int(self.start) <= v < int(self.start + self.n)

    def __repr__(self):
        return f"Discrete({int(self.n)})" if self.start == 0 else f"Discrete({int(self.n)}, start={int(self.start)})"

    def __eq__(self, other):
        return isinstance(other, _LocalDiscrete) and self.n == other.n and self.start == other.start


class _LocalBox(_Space):
    """A box in R^shape with bounds low and high (either may be infinite),
    as gymnasium.spaces.Box."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.shape(low) != () else np.shape(high)
        shape = tuple(int(s) for s in shape)
        self.low = np.full(shape, low, dtype=dtype) if np.isscalar(low) else np.asarray(low, dtype=dtype)
        self.high = np.full(shape, high, dtype=dtype) if np.isscalar(high) else np.asarray(high, dtype=dtype)
        if self.low.shape != shape or self.high.shape != shape:
            raise ValueError(f"Box: low {self.low.shape} and high {self.high.shape} must have shape {shape}")
        if np.any(self.low > self.high):
            raise ValueError("Box: low must not exceed high")
        super().__init__(shape, dtype, seed)

    def is_bounded(self, manner="both"):
        below = bool(np.all(np.isfinite(self.low)))
        above = bool(np.all(np.isfinite(self.high)))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self, mask=None):
        """Uniform where both bounds are finite, exponential or normal where
        one or none is (Gymnasium's rule)."""
        if mask is not None:
            raise ValueError("Box.sample: masks are not supported")
        r = self.np_random
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        both = np.isfinite(lo) & np.isfinite(hi)
        only_lo = np.isfinite(lo) & ~np.isfinite(hi)
        only_hi = ~np.isfinite(lo) & np.isfinite(hi)
        neither = ~np.isfinite(lo) & ~np.isfinite(hi)
        out[both] = r.uniform(lo[both], hi[both])
        out[only_lo] = lo[only_lo] + r.exponential(size=only_lo.sum())
        out[only_hi] = hi[only_hi] - r.exponential(size=only_hi.sum())
        out[neither] = r.normal(size=neither.sum())
        return out.astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


if not HAVE_GYMNASIUM:
    Discrete = _LocalDiscrete
    Box = _LocalBox

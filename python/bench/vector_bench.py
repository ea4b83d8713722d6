#!/usr/bin/python3
"""python/bench/vector_bench.py: VectorEnv against a Python loop over n
single environments (docs/performance.md, "Python"): steps a second of each,
over the same number of steps with the same pre-drawn random actions,
autoresetting ended episodes in both. Medians over --rounds interleaved
rounds.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/vector_bench.py --env sbb/Truck-v0 --n 64 --threads 2
"""

import argparse
import statistics
import time

import numpy as np

import sbb_testbed as sbb


def python_loop(name, n, steps, actions):
    envs = [sbb.make(name) for _ in range(n)]
    for i, e in enumerate(envs):
        e.reset(seed=i)
    t = time.perf_counter()
    for k in range(steps):
        for i, e in enumerate(envs):
            _, _, te, tr, _ = e.step(int(actions[k, i]))
            if te or tr:
                e.reset()
    return n * steps / (time.perf_counter() - t)


def vector(name, n, threads, steps, actions):
    envs = sbb.VectorEnv(name, n, threads=threads)
    envs.reset(seed=0)
    t = time.perf_counter()
    for k in range(steps):
        envs.step(actions[k])
    return n * steps / (time.perf_counter() - t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--env", default="sbb/Truck-v0")
    ap.add_argument("--n", type=int, default=64)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--steps", type=int, default=1000, help="steps of every sub-environment")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    n_actions = int(sbb.make(a.env).action_space.n)
    actions = np.random.default_rng(1).integers(n_actions, size=(a.steps, a.n))
    loop, vec = [], {t: [] for t in a.threads}
    for _ in range(a.rounds):
        loop.append(python_loop(a.env, a.n, a.steps, actions))
        for t in a.threads:
            vec[t].append(vector(a.env, a.n, t, a.steps, actions))
    base = statistics.median(loop)
    print(f"{a.env}, n = {a.n}, {a.steps} steps each, median of {a.rounds} rounds")
    print(f"  Python loop over {a.n} environments: {base:,.0f} steps/s")
    for t in a.threads:
        m = statistics.median(vec[t])
        print(f"  VectorEnv, {t} thread(s): {m:,.0f} steps/s ({m / base:.1f}x)")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""experiments/scripts/plot_run.py: plot the learning curves of a run file and
one of its logged episodes, with h5py and matplotlib alone (no sbb code), to
show the run-file format works outside C++ (docs/hdf5-layout.md).

    /usr/bin/python3 experiments/scripts/plot_run.py RUN.h5 [--episode N] [--out DIR]

Writes DIR/curves.png (raw and shared host fitness per generation, phase
boundaries marked) and, with --episode, DIR/episode_N.png: the first two raw
state variables of the episode's states, coloured by the meta action in use
(the level top-1 host the top level chose; the atomic action for a level-0
policy), above the reward and the winning top-level bid per step.
"""

import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_curves(f, out):
    g = f["generations"]
    gen = g["generation"][()]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    top.plot(gen, g["raw_max"][()], label="max")
    top.plot(gen, g["raw_mean"][()], label="mean")
    top.plot(gen, g["raw_min"][()], label="min")
    top.plot(gen, g["solved_max"][()], "--", label="best host: fraction solved")
    top.set_ylabel("mean G over points")
    top.legend(loc="best", fontsize="small")
    bottom.plot(gen, g["shared_max"][()], label="max")
    bottom.plot(gen, g["shared_mean"][()], label="mean")
    bottom.set_ylabel("shared fitness (Eq. 3.1)")
    bottom.set_xlabel("generation")
    bottom.legend(loc="best", fontsize="small")
    phase = g["phase"][()]
    for k in np.flatnonzero(np.diff(phase)) + 1:
        for ax in (top, bottom):
            ax.axvline(gen[k] - 0.5, color="grey", lw=0.8, ls=":")
    fig.suptitle(f"{f.attrs['run_name']} ({f.attrs['domain']}, seed {f.attrs['seed']})")
    fig.tight_layout()
    path = os.path.join(out, "curves.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_episode(f, n, out):
    ep, st = f["episodes"], f["steps"]
    if not 0 <= n < ep["length"].shape[0]:
        raise SystemExit(f"episode {n} is out of range: the file holds {ep['length'].shape[0]}")
    a, length, top = int(ep["start"][n]), int(ep["length"][n]), int(ep["level"][n])
    raw = np.vstack([st["raw_state"][a:a + length], ep["final_raw_state"][n]])
    names = [s.decode() if isinstance(s, bytes) else s for s in f["task/raw_state_names"][()]]
    actions = [s.decode() if isinstance(s, bytes) else s for s in f["task/action_names"][()]]
    if top >= 1:
        in_use = st["path_host_id"][a:a + length, top - 1]
        label = lambda k: f"meta action: host {k}"  # noqa: E731
    else:
        in_use = st["action"][a:a + length]
        label = lambda k: f"action {actions[k] if k < len(actions) else k}"  # noqa: E731
    fig, (traj, series) = plt.subplots(2, 1, figsize=(7, 8), gridspec_kw={"height_ratios": [3, 1]})
    cmap = plt.get_cmap("tab10")
    for i, key in enumerate(dict.fromkeys(in_use.tolist())):
        steps = np.flatnonzero(in_use == key)
        for s in steps:  # each step is a segment from its state to the next
            traj.plot(raw[s:s + 2, 0], raw[s:s + 2, 1], color=cmap(i % 10), lw=2)
        traj.plot([], [], color=cmap(i % 10), lw=2, label=label(key))
    traj.plot(raw[0, 0], raw[0, 1], "ko", label="start")
    traj.plot(raw[-1, 0], raw[-1, 1], "k*", markersize=12, label="end")
    traj.set_xlabel(names[0] if names else "raw state 0")
    traj.set_ylabel(names[1] if len(names) > 1 else "raw state 1")
    traj.set_aspect("equal", adjustable="datalim")
    traj.legend(loc="best", fontsize="small")
    kinds = {0: "training", 1: "validation", 2: "test"}
    traj.set_title(f"episode {n}: {kinds.get(int(ep['set'][n]), '?')}, host {ep['host_id'][n]} "
                   f"(level {top}), G {ep['G'][n]:.4g}, {'solved' if ep['solved'][n] else 'not solved'}")
    t = np.arange(length)
    series.step(t, st["reward"][a:a + length], where="post", label="reward")
    series.plot(t, st["path_bid"][a:a + length, top], label="winning bid (top level)")
    series.set_xlabel("step")
    series.legend(loc="best", fontsize="small")
    fig.tight_layout()
    path = os.path.join(out, f"episode_{n}.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_file")
    p.add_argument("--episode", type=int, help="logged episode to draw (0-based)")
    p.add_argument("--out", default=".", help="folder for the PNG files (default: .)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with h5py.File(args.run_file, "r") as f:
        print("wrote", plot_curves(f, args.out))
        if args.episode is not None:
            print("wrote", plot_episode(f, args.episode, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""experiments/scripts/plot_run.py: plot the learning curves of a run file and
one of its logged episodes, with h5py and matplotlib alone (no sbb code), to
show the run-file format works outside C++ (docs/hdf5-layout.md).

    /usr/bin/python3 experiments/scripts/plot_run.py RUN.h5 [--episode N] [--out DIR] [--csv FILE]

Writes DIR/curves.png (per generation: the hosts' mean G over the training
points, the best host's fraction solved, shared fitness; one line per phase,
each phase named with its reward), with --csv FILE the same table as CSV,
and, with --episode, DIR/episode_N.png: the first two raw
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


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def phase_labels(f):
    """One label per phase: its index, what it does to the hierarchy, and
    the reward it is evolved under (rewards differ between phases, so their
    curves are not comparable across a boundary)."""
    sch = f["schedule"]
    kinds = {0: "new level", 1: "continue", 2: "load"}
    out = []
    for k in range(sch["generations"].shape[0]):
        level = int(sch["level"][k])
        if kinds.get(level) == "load":
            out.append(f"phase {k}: load levels")
        else:
            out.append(f"phase {k}: {kinds.get(level, '?')}, points {_text(sch['points'][k])}, "
                       f"reward {_text(sch['reward'][k])}")
    return out


CURVE_COLUMNS = ["phase", "level", "phase_generation", "generation", "shared_max", "shared_mean",
                 "shared_min", "raw_max", "raw_mean", "raw_min", "solved_max", "mean_host_size",
                 "symbionts", "mean_effective_length", "episodes", "steps", "seconds"]


def write_curves_csv(f, path):
    """The /generations table as CSV, one row per generation, with a header;
    floats in the shortest form that reads back (Python's repr)."""
    g = f["generations"]
    cols = [c for c in CURVE_COLUMNS if c in g]
    data = [g[c][()] for c in cols]
    with open(path, "w") as out:
        out.write(",".join(cols) + "\n")
        for row in zip(*data):
            out.write(",".join(repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
                               for v in row) + "\n")
    return path


def plot_curves(f, out):
    from matplotlib.ticker import MaxNLocator

    g = f["generations"]
    gen = g["generation"][()]
    phase = g["phase"][()]
    labels = phase_labels(f)
    fig, (top, mid, bottom) = plt.subplots(3, 1, figsize=(9, 8.5), sharex=True)
    colours = {"max": "C0", "mean": "C1", "min": "C2"}
    # One line per phase: the reward (and the points) change at a boundary,
    # so a line across it would join values of different measures.
    for k in np.unique(phase):
        sel = phase == k
        first = k == phase[0]
        for stat in ("max", "mean", "min"):
            top.plot(gen[sel], g["raw_" + stat][()][sel], color=colours[stat],
                     label=f"{stat} over hosts" if first else None)
        mid.plot(gen[sel], g["solved_max"][()][sel], color="C3",
                 label="best host" if first else None)
        for stat in ("max", "mean"):
            bottom.plot(gen[sel], g["shared_" + stat][()][sel], color=colours[stat],
                        label=f"{stat} over hosts" if first else None)
    top.set_ylabel("host's mean G\nover the points")
    mid.set_ylabel("fraction of the\npoints solved")
    mid.set_ylim(-0.02, 1.02)
    bottom.set_ylabel("shared fitness\n(Eq. 3.1)")
    bottom.set_xlabel("generation")
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in (top, mid, bottom):
        ax.legend(loc="upper left", fontsize="small")
    # Phase boundaries, each phase named (with its reward) above the plot.
    starts = [0] + list(np.flatnonzero(np.diff(phase)) + 1)
    for i, k in enumerate(starts):
        if i > 0:
            for ax in (top, mid, bottom):
                ax.axvline(gen[k] - 0.5, color="grey", lw=0.8, ls=":")
        p = int(phase[k])
        top.annotate(labels[p] if p < len(labels) else f"phase {p}", xy=(gen[k] - 0.5, 1.0),
                     xycoords=("data", "axes fraction"), xytext=(3, 3), textcoords="offset points",
                     fontsize="x-small", va="bottom")
    fig.suptitle(f"{_text(f.attrs['run_name'])} ({_text(f.attrs['domain'])}, seed {f.attrs['seed']}): "
                 f"learning curves on the training points", y=0.995)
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
    p.add_argument("--csv", metavar="FILE",
                   help="also write the learning curves (/generations) as CSV to FILE")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with h5py.File(args.run_file, "r") as f:
        if args.csv:
            print("wrote", write_curves_csv(f, args.csv))
        print("wrote", plot_curves(f, args.out))
        if args.episode is not None:
            print("wrote", plot_episode(f, args.episode, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

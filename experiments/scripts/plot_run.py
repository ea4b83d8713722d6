#!/usr/bin/python3
"""experiments/scripts/plot_run.py: plot the learning curves of a run file and
one of its logged episodes, with h5py and matplotlib alone (no sbb code), to
show the run-file format works outside C++ (docs/hdf5-layout.md).

    /usr/bin/python3 experiments/scripts/plot_run.py RUN.h5 [--episode N] [--out DIR] [--csv FILE]

Writes DIR/curves.png (per generation: the hosts' mean G over the training
points (max/mean/min over hosts) and the best host's median G over them, the
best host's fraction solved, shared fitness; one line per phase, each phase
numbered from 1 as `sbb run` does and named with its reward; for a
baseline's run file, its /training_curve instead), with --csv FILE the same
table as CSV,
and, with --episode, DIR/episode_N.png: the first two raw
state variables of the episode's states, coloured by the meta action in use
(the level top-1 host the top level chose; the atomic action for a level-0
policy), over the run's logged world (pinball: the maze's obstacles and exit,
+y down as in `sbb replay --draw`; truck: the walls, start field and dock,
+y up), at equal aspect; below it the return so far (the cumulative reward)
and, on its own panel with a symlog scale, the winning top-level bid.

A file that cannot be read, or holds nothing to draw, ends in one line
saying why (exit 2), not a traceback.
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
            out.append(f"phase {k + 1}: load levels")
        else:
            out.append(f"phase {k + 1}: {kinds.get(level, '?')}, points {_text(sch['points'][k])}, "
                       f"reward {_text(sch['reward'][k])}")
    return out


CURVE_COLUMNS = ["phase", "level", "phase_generation", "generation", "shared_max", "shared_mean",
                 "shared_min", "raw_max", "raw_mean", "raw_min", "solved_max", "mean_host_size",
                 "symbionts", "mean_effective_length", "episodes", "steps", "seconds"]


def has_generations(f):
    """True if the file has SBB's per-generation table (a baseline's has an
    empty /generations and a /training_curve)."""
    return "generations" in f and "generation" in f["generations"]


def curve_x(tc):
    """The x column of a baseline's /training_curve: `episode` (Sarsa) or
    `generation` (tree GP)."""
    return "episode" if "episode" in tc else "generation"


def write_curves_csv(f, path):
    """The /generations table (a baseline's /training_curve) as CSV, one row
    per generation (training episode), with a header; floats in the
    shortest form that reads back (Python's repr)."""
    if not has_generations(f):
        tc = f["training_curve"]
        x = curve_x(tc)
        cols = [x] + [c for c in tc if c != x]
        data = [tc[c][()] for c in cols]
        with open(path, "w") as out:
            out.write(",".join(cols) + "\n")
            for row in zip(*data):
                out.write(",".join(repr(float(v)) for v in row) + "\n")
        return path
    g = f["generations"]
    cols = [c for c in CURVE_COLUMNS if c in g] + [c for c in median_columns(g) if c not in CURVE_COLUMNS]
    data = [g[c][()] for c in cols]
    with open(path, "w") as out:
        out.write(",".join(cols) + "\n")
        for row in zip(*data):
            out.write(",".join(repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
                               for v in row) + "\n")
    return path


MEDIAN_LABELS = {"raw_median_max": "max over hosts of the median G over the points"}


def median_columns(g):
    """The /generations columns that hold a median over points
    (raw_median_max, docs/hdf5-layout.md; older files have only means)."""
    return [c for c in g if "median" in c]


def plot_curves(f, out):
    fig = curves_figure(f)
    path = os.path.join(out, "curves.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def training_curve_figure(f):
    """A baseline's training curve (/training_curve: each series against
    its x, with a moving mean over 1/20 of the run), not yet saved."""
    tc = f["training_curve"]
    x_name = curve_x(tc)
    x = tc[x_name][()]
    # `reason` is a code (why each episode ended), not a quantity to average.
    series = [c for c in tc if c not in (x_name, "reason")]
    fig, axes = plt.subplots(len(series), 1, figsize=(9, 2.6 * len(series) + 1), sharex=True,
                             squeeze=False)
    for ax, name in zip(axes[:, 0], series):
        y = tc[name][()]
        window = max(1, len(y) // 20)
        ax.plot(x, y, color="C0", lw=0.6, alpha=0.4, label=f"{name} per {x_name}")
        if window > 1:
            smooth = np.convolve(y, np.ones(window) / window, mode="valid")
            ax.plot(x[window - 1:], smooth, color="C0", lw=1.8,
                    label=f"moving mean over {window} {x_name}s (1/20 of the run)")
        ax.set_ylabel(name)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", borderaxespad=0)
    axes[-1, 0].set_xlabel(x_name)
    learner = _text(f.attrs["learner"]) if "learner" in f.attrs else "baseline"
    fig.suptitle(f"{_text(f.attrs['run_name'])} ({learner}, {_text(f.attrs['domain'])}, "
                 f"seed {f.attrs['seed']}): training curve")
    fig.tight_layout()
    return fig


def curves_figure(f):
    """The learning-curve figure (three panels; a baseline's training curve
    for a baseline's file), not yet saved."""
    from matplotlib.ticker import MaxNLocator

    if not has_generations(f):
        if "training_curve" in f:
            return training_curve_figure(f)
        raise Unreadable("it has no learning curves yet (no /generations rows and no "
                         "/training_curve: an unfinished baseline run?)")
    g = f["generations"]
    gen = g["generation"][()]
    phase = g["phase"][()]
    labels = phase_labels(f)
    if gen.shape[0] == 0:
        raise Unreadable("it has no generations yet (the run stopped before its first)")
    fig, (top, mid, bottom) = plt.subplots(3, 1, figsize=(11, 8.5), sharex=True)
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
    # Columns over points other than the mean (a median, if the run file has
    # one): drawn as they are named. Without one, the top panel says that its
    # value is a mean over points, which a few points every host solves can
    # dominate.
    for name in median_columns(g):
        for k in np.unique(phase):
            sel = phase == k
            top.plot(gen[sel], g[name][()][sel], color="C4", ls="--",
                     label=MEDIAN_LABELS.get(name, name) if k == phase[0] else None, gid=name)
    top.set_ylabel("host's mean G over the points\n(max/mean/min over hosts)")
    if not median_columns(g):
        top.text(0.99, 0.02, "a mean over points: rare points that every host solves can\n"
                 "dominate it (this run file has no median column)", transform=top.transAxes,
                 ha="right", va="bottom", fontsize="x-small", color="dimgrey")
    mid.set_ylabel("fraction of the\npoints solved")
    mid.set_ylim(-0.02, 1.02)
    bottom.set_ylabel("shared fitness\n(Eq. 3.1)")
    bottom.set_xlabel("generation")
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in (top, mid, bottom):  # beside the plot: inside, it hides the curves
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", borderaxespad=0)
    # Phase boundaries, each phase named (with its reward) above the plot.
    starts = [0] + list(np.flatnonzero(np.diff(phase)) + 1)
    for i, k in enumerate(starts):
        if i > 0:
            for ax in (top, mid, bottom):
                ax.axvline(gen[k] - 0.5, color="grey", lw=0.8, ls=":")
        p = int(phase[k])
        top.annotate(labels[p] if p < len(labels) else f"phase {p + 1}", xy=(gen[k] - 0.5, 1.0),
                     xycoords=("data", "axes fraction"), xytext=(3, 3), textcoords="offset points",
                     fontsize="x-small", va="bottom")
    fig.suptitle(f"{_text(f.attrs['run_name'])} ({_text(f.attrs['domain'])}, seed {f.attrs['seed']}): "
                 f"learning curves on the training points", y=0.995)
    fig.tight_layout()
    return fig


def parse_maze_text(text):
    """A pinball maze file's obstacles and exit: (polygons, (x, y, radius)),
    read as the maze format of docs/pinball.md (keyword lines; '#' comments)."""
    polygons, target = [], None
    for line in text.splitlines():
        tok = line.split()
        if not tok or tok[0].startswith("#"):
            continue
        if tok[0] == "polygon":
            v = [float(t) for t in tok[1:]]
            polygons.append(list(zip(v[0::2], v[1::2])))
        elif tok[0] == "target":
            target = tuple(float(t) for t in tok[1:4])
    return polygons, target


def parse_truck_text(text):
    """A truck world's walls (each a list of vertices) and start field
    ((x0, x1), (y0, y1)) from its TOML (docs/truck.md): a wall is either
    x = [X0, X1], y = [Y0, Y1] (a rectangle) or polygon = [[x, y], ...]."""
    import tomllib

    doc = tomllib.loads(text)
    walls = []
    for w in doc.get("wall", []):
        if "polygon" in w:
            walls.append([tuple(v) for v in w["polygon"]])
        else:
            (x0, x1), (y0, y1) = w["x"], w["y"]
            walls.append([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
    field = doc.get("field", {})
    return walls, (field.get("x"), field.get("y"))


TRUCK_DOCK_TOLERANCE = 0.5  # m: the solved square around the dock (docs/truck.md)


def draw_world(f, ax):
    """Draws the run's logged world (/world/text) under the trajectory, in
    the orientation of sbb's own drawings: pinball with +y down (the
    original viewer, physics/pinball/maze_drawing.cpp), truck with +y up
    (physics/truck/truck_draw.cpp). Returns what was drawn, for the legend
    and the tests: {"walls": n, "exit": bool, "y_down": bool}."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    domain = _text(f.attrs["domain"])
    text = _text(f["world/text"][()]) if "world" in f and "text" in f["world"] else ""
    drawn = {"walls": 0, "exit": False, "y_down": domain == "pinball"}
    wall_style = dict(facecolor="#40404c", edgecolor="#40404c", alpha=0.85, zorder=0)
    if domain == "pinball":
        polygons, target = parse_maze_text(text)
        ax.add_patch(Rectangle((0, 0), 1, 1, fill=False, edgecolor="grey", lw=0.8, zorder=0))
        for i, poly in enumerate(polygons):
            ax.add_patch(Polygon(poly, closed=True, label="obstacle" if i == 0 else None, **wall_style))
        drawn["walls"] = len(polygons)
        if target:
            ax.add_patch(Circle(target[:2], target[2], facecolor="tab:red", alpha=0.35,
                                edgecolor="tab:red", label="exit (target)", zorder=0))
            drawn["exit"] = True
        ax.set_xlim(0, 1)
        ax.set_ylim(1, 0)  # +y down
    elif domain == "truck" and text:
        walls, (fx, fy) = parse_truck_text(text)
        for i, poly in enumerate(walls):
            ax.add_patch(Polygon(poly, closed=True, label="wall" if i == 0 else None, **wall_style))
        drawn["walls"] = len(walls)
        if fx and fy:
            ax.add_patch(Rectangle((fx[0], fy[0]), fx[1] - fx[0], fy[1] - fy[0], fill=False,
                                   edgecolor="dimgrey", ls="--", lw=0.8, label="start field", zorder=0))
        # The world in black and greys: the trajectory's colours (one per
        # action or meta action) must not be taken for a part of it.
        ax.axvline(0, color="black", lw=1.5, label="dock: the y-axis", zorder=0)
        t = TRUCK_DOCK_TOLERANCE
        ax.add_patch(Rectangle((-t, -t), 2 * t, 2 * t, facecolor="none", edgecolor="black",
                               hatch="////", label="solved square", zorder=0))
        drawn["exit"] = True
    return drawn


def plot_episode(f, n, out):
    fig = episode_figure(f, n)
    path = os.path.join(out, f"episode_{n}.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def episode_figure(f, n):
    """The figure of logged episode `n` (trajectory over the world, reward,
    bid: three panels), not yet saved."""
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
    fig, (traj, reward_ax, bid_ax) = plt.subplots(
        3, 1, figsize=(7, 10), gridspec_kw={"height_ratios": [4, 1, 1]})
    drawn = draw_world(f, traj)
    # tab10 without its grey (index 7), which the walls' colour is close to.
    palette = [plt.get_cmap("tab10")(k) for k in range(10) if k != 7]
    for i, key in enumerate(dict.fromkeys(in_use.tolist())):
        steps = np.flatnonzero(in_use == key)
        colour = palette[i % len(palette)]
        for s in steps:  # each step is a segment from its state to the next
            traj.plot(raw[s:s + 2, 0], raw[s:s + 2, 1], color=colour, lw=2)
        traj.plot([], [], color=colour, lw=2, label=label(key))
    traj.plot(raw[0, 0], raw[0, 1], "ko", label="start")
    traj.plot(raw[-1, 0], raw[-1, 1], "k*", markersize=12, label="end")
    traj.set_xlabel(names[0] if names else "raw state 0")
    traj.set_ylabel(names[1] if len(names) > 1 else "raw state 1")
    if drawn["y_down"] and not traj.yaxis_inverted():
        traj.invert_yaxis()
    traj.set_aspect("equal", adjustable="datalim")
    traj.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", borderaxespad=0)
    kinds = {0: "training", 1: "validation", 2: "test"}
    traj.set_title(f"episode {n}: {kinds.get(int(ep['set'][n]), '?')}, host {ep['host_id'][n]} "
                   f"(level {top}), G {ep['G'][n]:.4g}, {'solved' if ep['solved'][n] else 'not solved'}")
    if drawn["y_down"]:
        traj.set_ylabel(traj.get_ylabel() + " (+y down, as in sbb replay --draw)")
    elif _text(f.attrs["domain"]) == "truck":
        traj.set_xlabel(traj.get_xlabel() + " (m)")
        traj.set_ylabel(traj.get_ylabel() + " (m)")
    # Return and bids on their own panels: bids reach 1e21 and would flatten
    # the return; they are drawn on a symmetric log scale (they can be < 0).
    # The reward itself is often 0 but at the last step (one spike): its
    # running sum shows when it came.
    t = np.arange(length)
    reward_ax.step(t, np.cumsum(st["reward"][a:a + length]), where="post", color="black")
    reward_ax.set_ylabel("return so far\n(cumulative reward)")
    reward_ax.sharex(bid_ax)
    reward_ax.tick_params(labelbottom=False)
    bid = st["path_bid"][a:a + length, top]
    bid_ax.plot(t, bid, color="black", lw=1)  # no host's colour: every host's bid
    bid_ax.set_yscale("symlog", linthresh=1.0)
    bid_ax.set_ylabel("winning bid\n(top level, symlog)")
    bid_ax.set_xlabel("step")
    fig.tight_layout()
    return fig


class Unreadable(Exception):
    """The run file holds nothing this script can draw; the message says why."""


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_file")
    p.add_argument("--episode", type=int, help="logged episode to draw (0-based)")
    p.add_argument("--out", default=".", help="folder for the PNG files (default: .)")
    p.add_argument("--csv", metavar="FILE",
                   help="also write the learning curves (/generations) as CSV to FILE")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    try:
        f = h5py.File(args.run_file, "r")
    except OSError as e:
        size = os.path.getsize(args.run_file) if os.path.exists(args.run_file) else None
        why = "no such file" if size is None else f"not a readable HDF5 file ({size} bytes; " \
              f"truncated or damaged?): {str(e).splitlines()[0]}"
        print(f"plot_run.py: {args.run_file}: {why}", file=sys.stderr)
        return 2
    with f:
        try:
            if args.csv:
                print("wrote", write_curves_csv(f, args.csv))
            print("wrote", plot_curves(f, args.out))
            if args.episode is not None:
                print("wrote", plot_episode(f, args.episode, args.out))
        except Unreadable as e:
            print(f"plot_run.py: {args.run_file}: {e}", file=sys.stderr)
            return 2
        except KeyError as e:
            print(f"plot_run.py: {args.run_file}: not a complete sbb run file (missing {e})",
                  file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""tests/experiments/scripts/plot_run_test.py: experiments/scripts/plot_run.py
on tiny pinball and truck runs made here with the built `sbb`.

    /usr/bin/python3 plot_run_test.py --sbb build/bin/sbb --source .

Checks the figures by their content, read back from the matplotlib objects
(not by their files): the episode plot's panels, its +y orientation (pinball
down, as `sbb replay --draw`; truck up), equal aspect, the world's walls and
exit drawn (counted here from /world/text independently of the script), the
bids on their own symlog panel; the curves' labels say what the run file
holds (a mean over points) and the median column (raw_median_max) is drawn when
the file has it.
"""

import argparse
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib
import unittest

import h5py
import matplotlib
import matplotlib.colors

matplotlib.use("Agg")
from matplotlib.patches import Circle, Polygon  # noqa: E402

SBB = None
SOURCE = None
TMP = None
RUNS = {}

SMALL = ["--set", "sbb.psize=12", "--set", "sbb.pgap=4", "--set", "sbb.hsize=12", "--set", "sbb.hgap=6",
         "--set", "evaluation.validation=4", "--set", "evaluation.test=4", "--generations", "1"]
EXTRA = {"pinball": ["--set", "domain.plant=reference", "--set", "domain.tau=300",
                     "--set", "domain.first_budget=150"],
         "truck": []}


def load_script():
    path = os.path.join(SOURCE, "experiments", "scripts", "plot_run.py")
    spec = importlib.util.spec_from_file_location("plot_run", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_run(domain):
    if domain not in RUNS:
        out = os.path.join(TMP, f"{domain}.h5")
        cmd = [SBB, "run", "-c", os.path.join(SOURCE, "experiments", domain, "quick.toml"), "--out", out,
               "--threads", "1", "-q"] + SMALL + EXTRA[domain]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        RUNS[domain] = out
    return RUNS[domain]


def world_text(f):
    v = f["world/text"][()]
    return v.decode() if isinstance(v, bytes) else str(v)


class EpisodePlotTest(unittest.TestCase):
    def figure(self, domain):
        self.f = h5py.File(make_run(domain), "r")
        self.addCleanup(self.f.close)
        self.assertGreater(self.f["episodes/length"].shape[0], 0)
        fig = load_script().episode_figure(self.f, 0)
        self.addCleanup(matplotlib.pyplot.close, fig)
        return fig

    def check_panels(self, fig):
        traj, reward, bid = fig.axes[:3]
        self.assertEqual(len(fig.axes), 3)  # the bids on their own panel, not the reward's
        self.assertEqual(traj.get_aspect(), 1.0)  # equal aspect
        self.assertEqual(bid.get_yscale(), "symlog")
        self.assertEqual(reward.get_yscale(), "linear")
        self.assertIn("bid", bid.get_ylabel())
        self.assertIn("reward", reward.get_ylabel())
        return traj

    def test_pinball_maze_drawn_with_y_down(self):
        fig = self.figure("pinball")
        traj = self.check_panels(fig)
        self.assertTrue(traj.yaxis_inverted())  # +y down, as maze_drawing.cpp draws by default
        text = world_text(self.f)
        lines = [ln.split() for ln in text.splitlines()]
        obstacles = [ln for ln in lines if ln and ln[0] == "polygon"]
        target = [float(v) for v in next(ln for ln in lines if ln and ln[0] == "target")[1:4]]
        polys = [p for p in traj.patches if isinstance(p, Polygon)]
        self.assertEqual(len(polys), len(obstacles))
        self.assertGreater(len(polys), 0)
        first = [float(v) for v in obstacles[0][1:]]
        self.assertEqual([tuple(xy) for xy in polys[0].get_xy()[:-1]], list(zip(first[0::2], first[1::2])))
        circles = [p for p in traj.patches if isinstance(p, Circle)]
        self.assertEqual(len(circles), 1)  # the exit
        self.assertEqual((*circles[0].center, circles[0].radius), tuple(target))

    def test_truck_walls_and_dock_drawn_with_y_up(self):
        fig = self.figure("truck")
        traj = self.check_panels(fig)
        self.assertFalse(traj.yaxis_inverted())  # +y up, as truck_draw.cpp
        walls = tomllib.loads(world_text(self.f)).get("wall", [])
        self.assertGreater(len(walls), 0)
        polys = [p for p in traj.patches if isinstance(p, Polygon)]
        self.assertEqual(len(polys), len(walls))
        xs = [x for x, _ in polys[0].get_xy()]
        if "x" in walls[0]:
            self.assertEqual((min(xs), max(xs)), tuple(walls[0]["x"]))
        labels = [t.get_text() for t in traj.get_legend().get_texts()]
        self.assertIn("dock: the y-axis", labels)
        self.assertIn("solved square", labels)
        self.assertIn("(m)", traj.get_xlabel())


class CurvesTest(unittest.TestCase):
    def test_labels_say_mean_over_points(self):
        # A file without a median column (an older file) says so on the plot.
        path = os.path.join(TMP, "without_median.h5")
        shutil.copy(make_run("truck"), path)
        with h5py.File(path, "r+") as f:
            for c in [c for c in f["generations"] if "median" in c]:
                del f["generations"][c]
        with h5py.File(path, "r") as f:
            fig = load_script().curves_figure(f)
        top = fig.axes[0]
        self.assertIn("mean G over the points", top.get_ylabel())
        self.assertTrue(any("no median column" in t.get_text() for t in top.texts))
        matplotlib.pyplot.close(fig)

    def test_the_median_column_is_drawn(self):
        with h5py.File(make_run("truck"), "r") as f:
            self.assertIn("raw_median_max", f["generations"])
            script = load_script()
            fig = script.curves_figure(f)
            top = fig.axes[0]
            # One line per phase, labelled once.
            lines = [ln for ln in top.get_lines() if ln.get_gid() == "raw_median_max"
                     and not ln.get_label().startswith("_")]
            self.assertEqual(len(lines), 1)
            # Said in words in the legend, not by its column name.
            self.assertNotIn("raw_", lines[0].get_label())
            self.assertIn("median", lines[0].get_label())
            self.assertFalse(any("no median column" in t.get_text() for t in top.texts))
            csv = os.path.join(TMP, "curves.csv")
            script.write_curves_csv(f, csv)
            with open(csv) as c:
                self.assertIn("raw_median_max", c.readline().strip().split(","))
        matplotlib.pyplot.close(fig)


class Issue20Test(unittest.TestCase):
    """What a new user met (issue 20): Sarsa files, broken files, phase
    numbers, the legend over the curves, the episode's reward and bid."""

    def run_script(self, *args):
        path = os.path.join(SOURCE, "experiments", "scripts", "plot_run.py")
        return subprocess.run([sys.executable, path, *args], capture_output=True, text=True)

    def test_a_sarsa_file_draws_its_training_curve(self):
        out = os.path.join(TMP, "sarsa.h5")
        subprocess.run([SBB, "run", "-q", "-c", os.path.join(SOURCE, "experiments", "truck", "sarsa.toml"),
                        "--set", "sarsa.episodes=40", "--set", "evaluation.validation=3",
                        "--set", "evaluation.test=3", "--threads", "1", "--out", out],
                       check=True, stdout=subprocess.DEVNULL)
        folder = os.path.join(TMP, "sarsa-plots")
        r = self.run_script(out, "--out", folder, "--csv", os.path.join(folder, "c.csv"), "--episode", "0")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(folder, "curves.png")))
        self.assertTrue(os.path.exists(os.path.join(folder, "episode_0.png")))
        with h5py.File(out, "r") as f:
            returns = f["training_curve/return"][()]
            fig = load_script().curves_figure(f)
        # The per-episode series, drawn as stored.
        drawn = [ln for ax in fig.axes for ln in ax.get_lines() if len(ln.get_ydata()) == len(returns)]
        self.assertTrue(any(list(ln.get_ydata()) == list(returns) for ln in drawn))
        matplotlib.pyplot.close(fig)
        with open(os.path.join(folder, "c.csv")) as c:
            self.assertEqual(c.readline().split(",")[0], "episode")
            self.assertEqual(len(c.readlines()), len(returns))

    def test_a_truncated_file_is_said_in_one_line(self):
        path = os.path.join(TMP, "truncated.h5")
        with open(make_run("truck"), "rb") as src, open(path, "wb") as dst:
            data = src.read()
            dst.write(data[: len(data) // 2])
        r = self.run_script(path, "--out", os.path.join(TMP, "t-plots"))
        self.assertEqual(r.returncode, 2)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("truncated or damaged", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_phases_are_numbered_from_one_and_legends_stay_beside_the_plot(self):
        with h5py.File(make_run("pinball"), "r") as f:
            phases = f["schedule/generations"].shape[0]
            fig = load_script().curves_figure(f)
        top = fig.axes[0]
        names = [t.get_text() for t in top.texts if t.get_text().startswith("phase ")]
        self.assertEqual([n.split(":")[0] for n in names], [f"phase {k + 1}" for k in range(phases)])
        fig.canvas.draw()
        for ax in fig.axes:
            legend, box = ax.get_legend(), ax.get_window_extent()
            self.assertGreaterEqual(legend.get_window_extent().x0, box.x1)  # right of the axes
        matplotlib.pyplot.close(fig)

    def test_the_episode_shows_the_return_so_far_and_a_neutral_bid_line(self):
        with h5py.File(make_run("truck"), "r") as f:
            a, n = int(f["episodes/start"][0]), int(f["episodes/length"][0])
            rewards = f["steps/reward"][a:a + n]
            fig = load_script().episode_figure(f, 0)
        _, reward_ax, bid_ax = fig.axes[:3]
        y = reward_ax.get_lines()[0].get_ydata()
        self.assertAlmostEqual(float(y[-1]), float(sum(rewards)), places=9)
        self.assertIn("return", reward_ax.get_ylabel())
        self.assertEqual(matplotlib.colors.to_hex(bid_ax.get_lines()[0].get_color()), "#000000")
        matplotlib.pyplot.close(fig)


def main():
    global SBB, SOURCE, TMP
    p = argparse.ArgumentParser()
    p.add_argument("--sbb", required=True)
    p.add_argument("--source", required=True)
    args, rest = p.parse_known_args()
    SBB, SOURCE = os.path.abspath(args.sbb), os.path.abspath(args.source)
    TMP = tempfile.mkdtemp(prefix="plot_run_test_")
    try:
        unittest.main(argv=[sys.argv[0]] + rest)
    finally:
        shutil.rmtree(TMP, ignore_errors=True)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""tests/experiments/scripts/report_test.py: experiments/scripts/report.py on
a CI-sized batch made here with the built `sbb`.

    /usr/bin/python3 report_test.py --sbb build/bin/sbb --source .

Makes tiny runs (corridor, truck, pinball; two styles each, several seeds),
runs the report, and checks results.json against values computed here from
the run files with h5py alone (not with the report's loader), the figures by
their content (figures.json, read back from the matplotlib objects: panels,
axes, plotted points), and that missing experiments and records are named.
"""

import argparse
import collections
import itertools
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import unittest

import h5py
import numpy as np
from scipy import stats

SBB = None
SOURCE = None

# Tiny runs: (config, run name, extra --set, seeds). The corridor is cheap and
# solves test points; truck and pinball are shrunk to a second or so.
SMALL = ["--set", "sbb.psize=12", "--set", "sbb.pgap=4", "--set", "sbb.hsize=12", "--set", "sbb.hgap=6"]
PINBALL = ["--set", "domain.plant=reference", "--set", "domain.tau=300", "--set", "domain.first_budget=150",
           "--set", "evaluation.validation=10", "--set", "evaluation.test=16"]
# Every truck test episode logged step by step: Table 5.3 and Figure 5.21 need them all.
TRUCK = ["--set", "evaluation.validation=10", "--set", "evaluation.test=40", "--set", "run.test_episodes=-1"]
RUNS = [
    ("corridor/quick.toml", "corridor-layered", ["--generations", "6"], [1, 2, 3, 4]),
    ("corridor/quick.toml", "corridor-incremental", ["--generations", "6", "--set", "phase.1.level=continue"],
     [1, 2, 3, 4]),
    ("truck/layered.toml", "truck-layered", ["--generations", "3"] + SMALL + TRUCK, [1, 2]),
    ("truck/monolithic.toml", "truck-monolithic", ["--generations", "3"] + SMALL + TRUCK, [1, 2]),
    ("pinball/layered.toml", "pinball-layered", ["--generations", "2"] + SMALL + PINBALL, [1, 2]),
    ("pinball/incremental.toml", "pinball-incremental", ["--generations", "2"] + SMALL + PINBALL, [1, 2]),
]
# A family (run name TWIN--VARIANT): the alternate world's files of two of the styles above.
FAMILY_RUNS = [
    ("pinball/alternate_world/layered.toml", "pinball-layered--alternate-world",
     ["--generations", "2"] + SMALL + PINBALL, [1, 2, 3]),
    ("pinball/alternate_world/incremental.toml", "pinball-incremental--alternate-world",
     ["--generations", "2"] + SMALL + PINBALL, [1, 2, 3]),
]


def load_report():
    """experiments/scripts/report.py as a module (for its pure functions)."""
    import importlib.util
    sys.path.insert(0, os.path.join(SOURCE, "experiments", "scripts"))
    spec = importlib.util.spec_from_file_location("report", os.path.join(SOURCE, "experiments", "scripts",
                                                                          "report.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_sbb(config, name, extra, seed, folder):
    out = os.path.join(folder, f"{name}-seed{seed}.h5")
    cmd = [SBB, "run", "-c", os.path.join(SOURCE, "experiments", config), "--seed", str(seed), "--out", out,
           "--set", f"run.name={name}", "--threads", "1", "-q"] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return out


def report(batches, out, *extra):
    script = os.path.join(SOURCE, "experiments", "scripts", "report.py")
    r = subprocess.run(["/usr/bin/python3", script, *batches, "--out", out, "--bootstrap", "500", *extra],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"report.py failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    with open(os.path.join(out, "results.json")) as fh:
        results = json.load(fh)
    with open(os.path.join(out, "figures.json")) as fh:
        figures = json.load(fh)
    with open(os.path.join(out, "report.md")) as fh:
        md = fh.read()
    return results, figures, md


# ---- independent reading of run files (h5py only) -------------------------

def champion_counts(folder, name):
    """{seed: test points solved by the champion} for one experiment."""
    out = {}
    for fn in sorted(os.listdir(folder)):
        if not fn.startswith(name + "-seed") or not fn.endswith(".h5"):
            continue
        with h5py.File(os.path.join(folder, fn), "r") as f:
            out[int(f.attrs["seed"])] = int(np.count_nonzero(f["final/champion/test/solved"][()]))
    return out


def tree(f):
    """The champion's level-1 symbionts' level-0 hosts, and the hosts' sizes."""
    c = f["final/champion"].attrs
    lv = int(c["level"])
    top = f[f"final/levels/level_{lv}"]
    counts = top["hosts/member_count"][()]
    start = int(counts[: c["host"]].sum())
    members = top["hosts/members"][start:start + counts[c["host"]]]
    ids = list(top["symbionts/id"][()])
    actions = [int(top["symbionts/action"][ids.index(m)]) for m in members]
    sizes = {lv: [len(members)]}
    if lv > 0:
        below = list(dict.fromkeys(actions))
        c0 = f["final/levels/level_0/hosts/member_count"][()]
        sizes[0] = [int(c0[h]) for h in below]
    return sizes


def level0_hosts(f):
    """The level-0 host indices the champion's policy tree reaches, from the
    level tables (down from the champion, level by level)."""
    c = f["final/champion"].attrs
    hosts = [int(c["host"])]
    for lv in range(int(c["level"]), 0, -1):
        g = f[f"final/levels/level_{lv}"]
        counts = g["hosts/member_count"][()]
        ids = list(g["symbionts/id"][()])
        below = []
        for h in hosts:
            start = int(counts[:h].sum())
            for m in g["hosts/members"][start:start + counts[h]]:
                a = int(g["symbionts/action"][ids.index(m)])
                if a not in below:
                    below.append(a)
        hosts = below
    return hosts


def categories(folder, domain):
    """{category: {seed: test points solved}} of a domain's generalisation
    figure: each experiment's top-level champion, and for a multi-level
    champion '(meta)', the test points one of the tree's level-0 hosts
    solves alone (from the host tests record), and 'L0', the test points the
    level-0 champion solves: the level-0 host the domain's champion rule
    picks from the level validation record (checked against the record's
    own `champion`)."""
    out = {}
    for config, name, extra, seeds in RUNS:
        if not name.startswith(domain + "-"):
            continue
        label = name.split("-")[1].capitalize()
        out[label] = champion_counts(folder, name)
        for s in seeds:
            with h5py.File(os.path.join(folder, f"{name}-seed{s}.h5"), "r") as f:
                if int(f["final/champion"].attrs["level"]) == 0:
                    continue
                t = f["final/levels/level_0/test"]
                points = f["final/test_points/id"].shape[0]
                solved = t["solved"][()].astype(bool).reshape(-1, points)  # host-major
                out.setdefault(f"{label} (meta)", {})[s] = int(solved[level0_hosts(f)].any(axis=0).sum())
                champ = level_champion(f, 0, domain)
                out.setdefault(f"{label} L0", {})[s] = int(solved[champ].sum())
    return out


def level_champion(f, level, domain):
    """A level's own champion by the domain's rule (truck: highest mean G on
    the validation set, ties most solved; else most solved, ties mean G;
    then the lowest index), from /final/levels/level_L/validation; asserts
    the record's `champion` attribute names the same host."""
    v = f[f"final/levels/level_{level}/validation"]
    solved, mean_G = v["solved"][()], v["mean_G"][()]
    key = (lambda i: (mean_G[i], solved[i], -i)) if domain == "truck" else (lambda i: (solved[i], mean_G[i], -i))
    best = max(range(len(solved)), key=key)
    assert best == int(v.attrs["champion"]), (f.filename, level, best, int(v.attrs["champion"]))
    return best


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="report_test_")
        cls.batch = os.path.join(cls.tmp, "batch")
        cls.truck_only = os.path.join(cls.tmp, "truck_only")
        os.makedirs(cls.batch)
        os.makedirs(cls.truck_only)
        for config, name, extra, seeds in RUNS + FAMILY_RUNS:
            for s in seeds:
                run_sbb(config, name, extra, s, cls.batch)
        # A second batch: the truck runs alone, with a manifest naming a failed trial.
        for fn in os.listdir(cls.batch):
            if fn.startswith("truck-"):
                shutil.copy(os.path.join(cls.batch, fn), cls.truck_only)
        with open(os.path.join(cls.truck_only, "batch.toml"), "w") as fh:
            fh.write('format = 1\ncommand = "sbb batch"\n\n[[trial]]\nconfig = "truck-layered"\nseed = 1\n'
                     'state = "done"\nrun_file = "truck-layered-seed1.h5"\ntest_solved = 99999\n\n[[trial]]\nconfig = "truck-modular"\n'
                     'seed = 7\nstate = "failed"\nreason = "killed by the test"\nrun_file = "truck-modular-seed7.h5"\n')
        cls.out = os.path.join(cls.tmp, "report")
        cls.results, cls.figures, cls.md = report([cls.batch], cls.out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def experiment(self, domain, name):
        return self.results["experiments"][f"{domain}/{name}"]

    def test_champion_counts_and_summaries(self):
        for config, name, extra, seeds in RUNS:
            domain = name.split("-")[0]
            e = self.experiment(domain, name)
            want = champion_counts(self.batch, name)
            self.assertEqual(sorted(want), seeds)
            top = max(e["levels"], key=int)
            got = e["levels"][top]["champion_test_solved"]
            self.assertEqual({int(k): v for k, v in got["by_seed"].items()}, want, name)
            vals = np.array([want[s] for s in sorted(want)], dtype=float)
            self.assertEqual(got["median"], float(np.median(vals)))
            # Quartiles as R's default (type 7): by hand, h = (n - 1) p.
            srt = np.sort(vals)
            for key, p in (("q1", 0.25), ("q3", 0.75)):
                h = (len(srt) - 1) * p
                lo = int(math.floor(h))
                hand = srt[lo] + (h - lo) * (srt[min(lo + 1, len(srt) - 1)] - srt[lo])
                self.assertAlmostEqual(got[key], hand, places=12, msg=f"{name} {key}")
            lo, hi = got["median_ci95"]
            self.assertLessEqual(srt[0], lo)
            self.assertLessEqual(lo, hi)
            self.assertLessEqual(hi, srt[-1])
            rng = np.random.default_rng(self.results["settings"]["bootstrap_seed"])
            idx = rng.integers(0, len(vals), size=(self.results["settings"]["bootstrap_resamples"], len(vals)))
            self.assertEqual([lo, hi], list(np.percentile(np.median(vals[idx], axis=1), [2.5, 97.5])))

    def test_mann_whitney_every_pair(self):
        for domain in ("corridor", "truck", "pinball"):
            counts = categories(self.batch, domain)
            rows = self.results["tests"][domain]
            # Every pair of categories once: the two experiments and (meta) of a multi-level one.
            self.assertEqual(sorted(tuple(sorted((r["a"], r["b"]))) for r in rows),
                             sorted(tuple(sorted(p)) for p in itertools.combinations(counts, 2)), domain)
            for r in rows:
                self.check_mann_whitney(r, counts)

    def check_mann_whitney(self, r, counts):
        """One row of results.json tests against the counts: U by hand, the method by R's rule."""
        a = [counts[r["a"]][s] for s in sorted(counts[r["a"]])]
        b = [counts[r["b"]][s] for s in sorted(counts[r["b"]])]
        # U of a: pairs a > b plus half the ties, counted by hand.
        u = sum((x > y) + 0.5 * (x == y) for x, y in itertools.product(a, b))
        self.assertEqual(r["U"], u)
        ties = len(set(a + b)) < len(a) + len(b)
        method = "asymptotic" if ties else "exact"
        self.assertEqual(r["method"], method)
        p = stats.mannwhitneyu(a, b, alternative="two-sided", method=method).pvalue
        self.assertEqual(r["p"], float(p) if not math.isnan(p) else r["p"])
        self.assertTrue(0 <= r["p"] <= 1 or math.isnan(r["p"]))

    def test_generalisation_figure(self):
        for domain in ("corridor", "truck", "pinball"):
            fig = self.figures[f"{domain}-generalisation"]
            self.assertEqual(len(fig["panels"]), 1)
            panel = fig["panels"][0]
            cats = fig["data"]["categories"]
            self.assertEqual(panel["xticklabels"], cats)
            want = categories(self.batch, domain)
            self.assertEqual(sorted(cats), sorted(want))
            # One point per trial and category.
            self.assertEqual(panel["scatter_points"], sum(len(v) for v in want.values()))
            self.assertIn("test points solved", panel["ylabel"])
            # Test sets of another size than the thesis's (pinball 500, truck
            # 1000; the corridor has none): fractions (issue 20).
            if domain != "corridor":
                self.assertIn("fraction of the test points solved", panel["ylabel"])
            for f in fig["files"]:
                self.assertTrue(os.path.exists(os.path.join(self.out, f)), f)

    def test_tree_sizes_figure(self):
        """Figure 5.9: one value per host of each champion's tree, per level;
        a lower level's category says it is the tree's hosts ("L0 tree"),
        not level 0's own champion ("L0" in Figures 5.1 and 5.11)."""
        got = self.results["per_level"]["corridor"]["symbionts"]
        want = {}
        for fn in sorted(os.listdir(self.batch)):
            if not fn.startswith("corridor-"):
                continue
            with h5py.File(os.path.join(self.batch, fn), "r") as f:
                label = str(f.attrs["run_name"]).split("-")[1].capitalize()
                top = int(f["final/champion"].attrs["level"])
                for lv, vals in tree(f).items():
                    key = label if lv == top else f"{label} L{lv} tree"
                    want.setdefault(key, []).extend(vals)
        self.assertEqual({k: v["values"] for k, v in got.items()}, want)
        panel = self.figures["corridor-symbionts"]["panels"][0]
        self.assertEqual(panel["scatter_points"], sum(len(v) for v in want.values()))
        self.assertEqual(sorted(panel["xticklabels"]), sorted(want))

    def test_effective_instructions(self):
        """Intron removal in sbbruns agrees with the learner's: the top level's
        mean effective length is the last generation's logged one."""
        sys.path.insert(0, os.path.join(SOURCE, "experiments", "scripts"))
        import sbbruns
        got = self.results["per_level"]["corridor"]["instructions"]
        want = {}
        for fn in sorted(os.listdir(self.batch)):
            with h5py.File(os.path.join(self.batch, fn), "r") as f:
                reg, dim = int(f["task"].attrs["registers"]), int(f["task"].attrs["state_dim"])
                n = int(f["final"].attrs["levels"])
                lv = f[f"final/levels/level_{n - 1}/symbionts"]
                code = lv["code"][()]
                ends = np.cumsum(lv["code_length"][()])
                eff = [int(sbbruns.effective_mask(code[e - k:e], reg, dim).sum())
                       for e, k in zip(ends, lv["code_length"][()])]
                self.assertEqual(np.mean(eff), f["generations/mean_effective_length"][-1], fn)
                if fn.startswith("corridor-") and n == 1:  # single level: the champion's own members
                    c = f["final/champion"].attrs
                    counts = f["final/levels/level_0/hosts/member_count"][()]
                    start = int(counts[:c["host"]].sum())
                    members = f["final/levels/level_0/hosts/members"][start:start + counts[c["host"]]]
                    ids = list(lv["id"][()])
                    want.setdefault("Incremental", []).append(float(np.mean([eff[ids.index(m)] for m in members])))
                # The policy tree record's effective lengths are the learner's: intron removal agrees.
                t = f["final/champion/tree"]
                for lvl, sid, length in zip(t["level"][()], t["symbiont_id"][()], t["effective_length"][()]):
                    sy = f[f"final/levels/level_{lvl}/symbionts"]
                    k = list(sy["id"][()]).index(sid)
                    start = int(sy["code_length"][:k].sum())
                    code = sy["code"][start:start + sy["code_length"][k]]
                    self.assertEqual(int(sbbruns.effective_mask(code, reg, dim).sum()), int(length), fn)
        self.assertEqual(got["Incremental"]["values"], want["Incremental"])

    def test_trajectory_and_winning_bids(self):
        fig = self.figures.get("corridor-trajectory-meta")
        self.assertIsNotNone(fig, "the corridor's Layered champion solves test points: a trajectory is drawn")
        t = self.results["experiments"]["corridor/corridor-layered"]["levels"]["1"]["champion_test_solved"]
        best = max(t["by_seed"], key=lambda s: (t["by_seed"][s], -int(s)))
        with h5py.File(os.path.join(self.batch, f"corridor-layered-seed{best}.h5"), "r") as f:
            ep, st = f["episodes"], f["steps"]
            test = np.flatnonzero(ep["set"][()] == 2)
            for e, panel in zip(fig["data"]["episodes"], fig["panels"]):
                row = test[e["point_id"]]
                self.assertEqual(int(ep["point_id"][row]), e["point_id"])
                a, n = int(ep["start"][row]), int(ep["length"][row])
                meta = st["path_host"][a:a + n, 0]
                want = {str(k): int(c) for k, c in zip(*np.unique(meta, return_counts=True))}
                self.assertEqual(e["markers"], want)
                self.assertEqual(panel["scatter_points"], n + 1)  # every step, and the start
            # Figure 5.5: the steps each level-1 symbiont won, over every test episode.
            bids = self.figures["corridor-winning-bids"]
            sym = np.concatenate([st["path_symbiont"][int(ep["start"][r]):int(ep["start"][r] + ep["length"][r]), 1]
                                  for r in test])
            want = {str(k): int(c) for k, c in zip(*np.unique(sym, return_counts=True))}
            self.assertEqual(bids["data"]["steps"], want)
            self.assertEqual(len(bids["panels"]), len(want))
            self.assertEqual([p["scatter_points"] for p in bids["panels"]],
                             [want[str(k)] for k in bids["data"]["symbionts"]])

    def test_policy_graph(self):
        fig = self.figures["corridor-policy"]
        with h5py.File(os.path.join(self.batch, f"corridor-layered-seed{fig['data']['seed']}.h5"), "r") as f:
            sizes = tree(f)
        self.assertEqual(fig["data"]["hosts"], {"1": 1, "0": len(sizes[0])})
        self.assertEqual(fig["data"]["symbionts"], {"1": sizes[1][0], "0": sum(sizes[0])})
        with open(os.path.join(self.out, "corridor-policy.dot")) as fh:
            dot = fh.read()
        self.assertEqual(dot.count("shape=doublecircle"), 1)
        self.assertEqual(dot.count("shape=ellipse"), len(sizes[0]))
        self.assertTrue(os.path.exists(os.path.join(self.out, "corridor-policy.svg")))

    def test_training_curves(self):
        fig = self.figures["corridor-curves"]
        self.assertEqual(len(fig["panels"]), 3)  # two experiments and the medians
        for name, panel in zip(("Incremental", "Layered"), fig["panels"]):
            with h5py.File(os.path.join(self.batch, f"corridor-{name.lower()}-seed1.h5"), "r") as f:
                gens = f["generations/raw_max"].shape[0]
            d = fig["data"][name]
            self.assertEqual(d["generations"], gens)
            self.assertEqual(panel["boxes"], len(range(0, gens, 20)))
            self.assertEqual(panel["line_points"], gens)  # the median curve
            self.assertEqual(panel["xlabel"], "generation")
        curves = []
        for s in (1, 2, 3, 4):
            with h5py.File(os.path.join(self.batch, f"corridor-layered-seed{s}.h5"), "r") as f:
                curves.append(f["generations/raw_max"][()])
        self.assertEqual(self.results["curves"]["corridor"]["Layered"]["median"],
                         list(np.median(np.array(curves), axis=0)))

    def test_truck_snapshot_and_symmetry(self):
        fig = self.figures["truck-snapshot"]
        self.assertEqual(fig["data"]["episodes"], 40)
        self.assertEqual(fig["panels"][0]["scatter_points"], 40)
        sym = self.results["symmetry"]["truck"]
        self.assertEqual(sorted(sym), ["Layered", "Monolithic"])
        for per in sym.values():
            self.assertEqual(sorted(per), ["1", "2"])
            for r in per.values():
                self.assertLessEqual(r["mirrored"], r["pairs_with_a_solved_start"])
                self.assertLessEqual(r["pairs_with_a_solved_start"], r["pairs"])

    def test_missing_is_said(self):
        # The thesis's truck batch has four styles and baselines; this one has two.
        for style in ("Incremental", "Modular", "SARSA"):
            self.assertIn(f"truck: no {style} experiment", self.md)
        # Every host's test outcomes and each level's own champion are recorded: neither is missing.
        self.assertFalse(any("level 0 champion" in m for m in self.results["missing"]), self.results["missing"])
        self.assertFalse(any("/final/levels/level_0/test" in m for m in self.results["missing"]),
                         self.results["missing"])
        claims = [c for c in self.results["claims"] if c["source"] == "Table 5.2" and "Modular" in c["claim"]]
        self.assertTrue(claims and all(c["holds"] is None for c in claims))

    def test_manifest_and_missing_batch(self):
        out = os.path.join(self.tmp, "report_truck")
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        results, figures, md = report([self.truck_only, empty], out)
        self.assertIn("trial truck-modular seed 7 is failed: killed by the test", md)
        self.assertIn("empty: holds no run file", md)
        self.assertIn("truck-layered-seed1.h5: the manifest says 99999 test points solved", md)
        self.assertEqual(sorted(results["experiments"]), ["truck/truck-layered", "truck/truck-monolithic"])
        self.assertNotIn("corridor-generalisation", figures)
        self.assertIn("truck-generalisation", figures)

    def test_issue20_a_batch_folder_that_is_not_there_is_refused(self):
        out = os.path.join(self.tmp, "report_nonexistent")
        script = os.path.join(SOURCE, "experiments", "scripts", "report.py")
        r = subprocess.run(["/usr/bin/python3", script, os.path.join(self.tmp, "nonexistent"), "--out", out],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("nonexistent: no such folder", r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "report.md")))

    def test_issue20_captions_numbers_and_missing_lines(self):
        # Truck points are poses with no goal: no training-points figure.
        self.assertFalse([k for k in self.figures if k.startswith("truck-") and "training-points" in k])
        # A caption is "*Figure ...*", never "* ..." (a Markdown bullet).
        self.assertIsNone(re.search(r"^\* ", self.md, re.M))
        levels = re.findall(r"^\*(.*)\* \(\[SVG\]\(truck-[^)]*-levels\.svg\)\)$", self.md, re.M)
        self.assertTrue(levels, "no truck levels figure")
        for caption in levels:
            self.assertTrue(caption.startswith("Figure 5.2"), caption)
        # "Missing" lines name what is missing, not the project's issue numbers.
        for m in self.results["missing"]:
            self.assertIsNone(re.search(r"issue \d+", m), m)

    def test_issue20_no_pair_with_a_solved_start_is_undetermined(self):
        report_py = load_report()
        Ep = collections.namedtuple("Ep", "point_id raw solved")
        # Two mirrored starts, neither solved; then the same, both solved
        # along mirrored paths.
        north = np.array([[50.0, 20.0, 0.0, 0.3], [40.0, 15.0, 0.0, 0.2]])
        south = north * np.array([1, -1, 1, -1])
        unsolved = [Ep(0, north, False), Ep(1, south, False)]
        r = report_py.symmetry(unsolved, unsolved, 0.05, 5.0, 0.5)
        self.assertEqual((r["pairs"], r["pairs_with_a_solved_start"]), (1, 0))
        self.assertIsNone(r["symmetric"])
        solved = [Ep(0, north, True), Ep(1, south, True)]
        self.assertTrue(report_py.symmetry(solved, solved, 0.05, 5.0, 0.5)["symmetric"])
        # In Table 5.3 every trial is symmetric, not, or undetermined.
        self.assertIn("| undetermined (no pair with a solved start) |", self.md)

    def test_issue20_compared_curves_share_one_y_scale(self):
        for domain in ("corridor", "truck", "pinball"):
            limits = {tuple(p["ylim"]) for p in self.figures[f"{domain}-curves"]["panels"]}
            self.assertEqual(len(limits), 1, (domain, limits))

    def test_issue20_a_map_of_the_median_champions_test_starts(self):
        for config, name, extra, seeds in RUNS:
            domain = config.split("/")[0]
            counts = champion_counts(self.batch, name)
            ranked = sorted((counts[s], s) for s in seeds)
            solved, seed = ranked[(len(ranked) - 1) // 2]
            fig = self.figures[f"{domain}-{name}-test-map"]
            self.assertEqual((fig["data"]["seed"], fig["data"]["solved"]), (seed, solved), name)
            with h5py.File(os.path.join(self.batch, f"{name}-seed{seed}.h5"), "r") as f:
                points = f["final/test_points/v"].shape[0]
            self.assertEqual(fig["data"]["points"], points)
            self.assertEqual(fig["panels"][0]["scatter_points"], points)  # every start drawn once

    def test_families_beside_their_twins(self):
        """A family's experiments are kept out of the domain's analyses (the
        categories above are the RUNS' alone) and reported beside their
        twins: counts from h5py, the Mann-Whitney p against the twin, the
        family's own pairwise tests, one figure of the pairs."""
        self.assertFalse([k for k in self.results["experiments"] if "--" in k])
        fam = self.results["families"]["pinball/alternate-world"]
        rows = {r["experiment"]: r for r in fam["twins"]}
        self.assertEqual(sorted(rows), sorted(name for _, name, _, _ in FAMILY_RUNS))
        own = {}
        for config, name, extra, seeds in FAMILY_RUNS:
            r = rows[name]
            twin = name.split("--")[0]
            self.assertEqual(r["twin"], twin)
            mine, theirs = champion_counts(self.batch, name), champion_counts(self.batch, twin)
            self.assertEqual(sorted(mine), seeds)
            with h5py.File(os.path.join(self.batch, f"{name}-seed1.h5"), "r") as f:
                self.assertIn("pinball_simple", f["world"].attrs["name"].decode()
                              if isinstance(f["world"].attrs["name"], bytes) else f["world"].attrs["name"])
            self.assertEqual({int(k): v for k, v in r["counts"]["by_seed"].items()}, mine)
            self.assertEqual({int(k): v for k, v in r["twin_counts"]["by_seed"].items()}, theirs)
            a, b = [mine[s] for s in sorted(mine)], [theirs[s] for s in sorted(theirs)]
            ties = len(set(a + b)) < len(a) + len(b)
            p = stats.mannwhitneyu(a, b, alternative="two-sided", method="asymptotic" if ties else "exact").pvalue
            if not math.isnan(p):
                self.assertEqual(r["p"], float(p))
            own[name.split("-")[1].capitalize()] = mine
        # The family's own tests: its top-level categories (and their (meta), L0) pairwise.
        pairs = {tuple(sorted((x["a"], x["b"]))) for x in fam["tests"]}
        self.assertIn(("Incremental", "Layered"), pairs)
        top = next(x for x in fam["tests"] if {x["a"], x["b"]} == {"Incremental", "Layered"})
        self.assertEqual(sorted([top["median_a"], top["median_b"]]),
                         sorted(float(np.median(list(v.values()))) for v in own.values()))
        fig = self.figures["pinball-family-alternate-world"]
        self.assertEqual(fig["data"]["pairs"], ["Incremental", "Layered"])
        self.assertEqual(fig["panels"][0]["scatter_points"], 2 * (3 + 2))
        self.assertIn("### pinball: alternate-world", self.md)
        # The 5.2.8 claim reads the family: Monolithic and Modular are not in it.
        c = next(c for c in self.results["claims"] if c["source"] == "5.2.8")
        self.assertIsNone(c["holds"])
        self.assertIn("not measurable: Modular", c["measured"])

    def test_transfer_table_is_made_only_when_asked(self):
        self.assertFalse(self.results["transfer"]["made"])
        self.assertIn("The transfer table was not made", self.md)
        self.assertIn("--transfer [--sbb PATH] [--transfer-points N]", self.md)


def evaluate(path, host_id, points):
    """`sbb evaluate RUN --host ID --points SET`: {solved, steps, G} per point."""
    r = subprocess.run([SBB, "evaluate", path, "--host", str(host_id), "--points", points, "--threads", "1"],
                       check=True, capture_output=True, text=True)
    rows = [ln.split(",") for ln in r.stdout.splitlines() if ln and not ln.startswith("#")]
    head, body = rows[0], rows[1:]
    col = {k: head.index(k) for k in ("point", "solved", "steps", "G")}
    body.sort(key=lambda b: int(b[col["point"]]))
    return {"solved": np.array([int(b[col["solved"]]) for b in body], dtype=bool),
            "steps": np.array([int(b[col["steps"]]) for b in body], dtype=np.int32),
            "G": np.array([float(b[col["G"]]) for b in body])}


def host_tests(path):
    """The host tests record (/final/levels/level_k/test, written by `sbb
    run`) read with h5py: {k: {"solved": H x T, "steps": H x T}} by host
    index and test point, after checking the rows' order."""
    out = {}
    with h5py.File(path, "r") as f:
        n = int(f["final"].attrs["levels"])
        points = f["final/test_points/id"].shape[0]
        for k in range(n):
            g = f[f"final/levels/level_{k}/test"]
            hosts = f[f"final/levels/level_{k}/hosts/id"].shape[0]
            # Rows host-major, points in test-set order (docs/hdf5-layout.md, Analysis records).
            assert list(g["host"][()]) == list(np.repeat(np.arange(hosts), points)), (path, k)
            assert list(g["point"][()]) == list(np.tile(np.arange(points), hosts)), (path, k)
            out[k] = {"solved": g["solved"][()].astype(bool).reshape(hosts, points),
                      "steps": g["steps"][()].reshape(hosts, points)}
    return out


def level_champions(path, records):
    """Each lower level's own champion (the corridor's rule: most validation
    points solved, then highest mean G, then the lowest index), found with
    `sbb evaluate` on the validation set, and checked against the level
    validation record (its per-host counts and `champion`). Also evaluates
    every level-0 host on the test set. Returns records with "champion"
    added per lower level."""
    with h5py.File(path, "r") as f:
        top = int(f["final/champion"].attrs["level"])
        ids = {k: f[f"final/levels/level_{k}/hosts/id"][()] for k in range(top)}
    for k in range(top):
        val = [evaluate(path, int(h), "validation") for h in ids[k]]
        records[k]["champion"] = max(range(len(val)), key=lambda i: (int(val[i]["solved"].sum()),
                                                                   float(val[i]["G"].mean()), -i))
        records[k]["validation_solved"] = [int(v["solved"].sum()) for v in val]
        if k == 0:
            records[k]["evaluated"] = [evaluate(path, int(h), "test") for h in ids[k]]
    with h5py.File(path, "r") as f:
        for k in range(top):
            v = f[f"final/levels/level_{k}/validation"]
            assert list(v["solved"][()]) == records[k]["validation_solved"], (path, k)
            assert int(v.attrs["champion"]) == records[k]["champion"], (path, k)
    return records


class RecordsTest(unittest.TestCase):
    """The figures that need the analysis records (5.2, '(meta)', per-level
    champions, 5.7): every host's test outcomes, each level's own champion
    and the last training points as `sbb run` records them, checked against
    `sbb evaluate` and h5py."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="report_records_test_")
        cls.batch = os.path.join(cls.tmp, "batch")
        os.makedirs(cls.batch)
        cls.filled = {}
        for s in (1, 2, 3):
            path = run_sbb("corridor/quick.toml", "corridor-layered",
                           ["--generations", "5", "--set", "sbb.hsize=8", "--set", "sbb.hgap=4"], s, cls.batch)
            cls.filled[s] = level_champions(path, host_tests(path))
        cls.out = os.path.join(cls.tmp, "report")
        cls.results, cls.figures, cls.md = report([cls.batch], cls.out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_levels_meta_and_population(self):
        levels = self.results["experiments"]["corridor/corridor-layered"]["levels"]
        for s, w in self.filled.items():
            with h5py.File(os.path.join(self.batch, f"corridor-layered-seed{s}.h5"), "r") as f:
                c = f["final/champion"]
                champ = int(c.attrs["host"])
                # The top level's host tests record agrees with the run's own champion test,
                # (host_tests checked that it holds every (host, point) pair once, host-major).
                self.assertEqual(list(w[1]["solved"][champ]), list(c["test/solved"][()].astype(bool)))
                self.assertEqual(list(w[1]["steps"][champ]), list(c["test/steps"][()]))
                top = f["final/levels/level_1"]
                counts = top["hosts/member_count"][()]
                start = int(counts[:champ].sum())
                members = list(top["hosts/members"][start:start + counts[champ]])
                sym = list(top["symbionts/id"][()])
                meta_hosts = sorted({int(top["symbionts/action"][sym.index(m)]) for m in members})
            # The level-0 record agrees with `sbb evaluate` of each host alone.
            for h, e in enumerate(w[0]["evaluated"]):
                self.assertEqual(list(w[0]["solved"][h]), list(e["solved"]), f"seed {s} level-0 host {h}")
                self.assertEqual(list(w[0]["steps"][h]), list(e["steps"]), f"seed {s} level-0 host {h}")
            l0 = levels["0"]
            self.assertEqual(l0["champion_test_solved"]["by_seed"][str(s)],
                             int(w[0]["solved"][w[0]["champion"]].sum()))
            self.assertEqual(l0["population_test_solved"]["by_seed"][str(s)], int(w[0]["solved"].any(axis=0).sum()))
            self.assertEqual(l0["meta_test_solved"]["by_seed"][str(s)],
                             int(w[0]["solved"][meta_hosts].any(axis=0).sum()))
            self.assertEqual(levels["1"]["population_test_solved"]["by_seed"][str(s)],
                             int(w[1]["solved"].any(axis=0).sum()))
        fig = self.figures["corridor-corridor-layered-levels"]
        self.assertEqual(fig["data"]["categories"], ["champ L0", "champ+ L0", "pop L0", "champ L1", "pop L1"])
        self.assertEqual(fig["panels"][0]["scatter_points"], 5 * 3)
        gen = self.figures["corridor-generalisation"]["data"]["categories"]
        self.assertEqual(gen, ["Layered L0", "Layered (meta)", "Layered"])
        # Mann-Whitney rows now include the level-0 and (meta) categories: 3 pairs.
        self.assertEqual(len(self.results["tests"]["corridor"]), 3)

    def test_steps_per_level(self):
        got = self.results["per_level"]["corridor"]["steps"]
        want = []
        for s, w in self.filled.items():
            sol = w[0]["solved"][w[0]["champion"]]
            if sol.any():
                want.append(float(np.median(w[0]["steps"][w[0]["champion"]][sol])))
        self.assertEqual(got.get("Layered L0", {}).get("values", []), want)

    def test_training_points(self):
        """Figure 5.7: the circles and squares are the training points the
        drawn level-0 host solved in level 0's last generation, counted here
        from the record's rows with h5py, and the hairlines a third of each
        start-goal distance."""
        fig = self.figures["corridor-corridor-layered-training-points"]
        d = fig["data"]
        with h5py.File(os.path.join(self.batch, f"corridor-layered-seed{d['seed']}.h5"), "r") as f:
            g = f["final/levels/level_0/training"]
            hosts = f["final/levels/level_0/hosts/id"][()]
            h = int(np.flatnonzero(hosts == d["host"])[0])
            self.assertEqual(h, d["host_index"])
            self.assertIn(h, level0_hosts(f))  # a meta action of the champion's tree
            cfg = tomllib.loads(f["config/toml"].asstr()[()])["sbb"]
            npts = g["points/id"].shape[0]
            self.assertEqual(npts, cfg["psize"] - cfg["pgap"])  # the population after the last removal
            self.assertEqual(list(g["host"][()]), list(np.repeat(np.arange(len(hosts)), npts)))
            mine = (g["host"][()] == h) & g["solved"][()].astype(bool)
            solved = int(np.count_nonzero(mine))
            v = g["points/v"][()][g["point"][()][mine]]
        self.assertGreater(solved, 0)
        self.assertEqual(d["points"], solved)
        self.assertEqual(d["starts"], solved)
        self.assertEqual(d["goals"], solved)
        self.assertEqual(fig["panels"][0]["scatter_points"], 2 * solved)
        self.assertEqual(d["hairlines"], 2 * solved)
        self.assertEqual(len(d["hairline_over_distance"]), int(np.count_nonzero(np.any(v[:, 2:4] != v[:, 0:2], axis=1))))
        for r in d["hairline_over_distance"]:
            self.assertAlmostEqual(r, 1 / 3, places=12)


    def test_a_loaded_levels_training_points(self):
        """A run whose level 0 is loaded from another (a first load phase)
        has no training record of its own for it: sbbruns reads the source
        run's."""
        sys.path.insert(0, os.path.join(SOURCE, "experiments", "scripts"))
        import sbbruns
        src = os.path.join(self.batch, "corridor-layered-seed1.h5")
        other = os.path.join(self.tmp, "loaded")
        os.makedirs(other, exist_ok=True)
        path = run_sbb("corridor/quick.toml", "corridor-loaded",
                       ["--generations", "2", "--set", "phase.0.level=load", "--set", f"phase.0.from={src}",
                        "--set", "phase.0.levels=1"], 1, other)
        with h5py.File(path, "r") as f:
            self.assertNotIn("final/levels/level_0/training", f)
        with h5py.File(src, "r") as f:
            g = f["final/levels/level_0/training"]
            solved = g["solved"][()].astype(bool)
            host = int(np.argmax(np.bincount(g["host"][()], weights=solved)))
            mine = (g["host"][()] == host) & solved
            self.assertTrue(mine.any())
            want = g["points/v"][()][g["point"][()][mine]]
        got = sbbruns.Trial(path).training_points_solved(host)
        self.assertEqual(got.shape[0], want.shape[0])
        np.testing.assert_array_equal(got, want[:, :got.shape[1]])


# Tiny baseline runs (docs/baselines.md): Sarsa with a few hundred training
# episodes, tree GP with a population of 50 for 2 generations, on the truck
# test set of TRUCK (a fraction of a second each).
SARSA = ["--set", "sarsa.episodes=400", "--set", "evaluation.validation=10", "--set", "evaluation.test=40"]
TREEGP = ["--set", "treegp.population=50", "--set", "treegp.generations=2", "--set", "evaluation.test=40"]


def curve_column(path, name):
    with h5py.File(path, "r") as f:
        return f[f"training_curve/{name}"][()]


class BaselinesTest(unittest.TestCase):
    """Figures 5.14, 5.15, A.1, A.2 on real baseline run files (`sbb run`
    with `[learner] kind = "sarsa"` / `"treegp"`) beside SBB's."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="report_baselines_test_")
        cls.batch = os.path.join(cls.tmp, "batch")
        os.makedirs(cls.batch)
        for s in (1, 2, 3):
            run_sbb("truck/monolithic.toml", "truck-monolithic", ["--generations", "2"] + SMALL + TRUCK, s, cls.batch)
            run_sbb("truck/sarsa.toml", "truck-sarsa", SARSA, s, cls.batch)
            for adfs in (0, 1):
                run_sbb(f"truck/treegp_{adfs}adf.toml", f"truck-treegp_{adfs}adf", TREEGP, s, cls.batch)
            # More test starts than TREEGP's 40: the no-wall world's set and the thesis world's differ
            # from the first start the straight-line rule rejects on the thesis world.
            run_sbb("truck/treegp_0adf_nowall.toml", "truck-treegp_0adf_nowall", TREEGP, s, cls.batch)
        cls.out = os.path.join(cls.tmp, "report")
        cls.results, cls.figures, cls.md = report([cls.batch], cls.out, "--sbb", SBB, "--transfer-threads", "1")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def path(self, name, seed):
        return os.path.join(self.batch, f"{name}-seed{seed}.h5")

    def test_sarsa(self):
        gen = self.figures["truck-generalisation"]["data"]["categories"]
        self.assertIn("SARSA", gen)
        e = self.results["experiments"]["truck/truck-sarsa"]
        self.assertEqual((e["label"], e["learner"]), ("SARSA", "sarsa"))
        got = e["levels"]["0"]["champion_test_solved"]["by_seed"]
        self.assertEqual({int(k): v for k, v in got.items()},
                         {s: champion_counts(self.batch, "truck-sarsa")[s] for s in (1, 2, 3)})
        self.assertNotIn("population_test_solved", e["levels"]["0"])  # a baseline has no population
        self.assertTrue(any({r["a"], r["b"]} == {"Monolithic", "SARSA"} for r in self.results["tests"]["truck"]))
        d = self.figures["truck-sarsa-curve"]["data"]["SARSA"]
        self.assertEqual((d["trials"], d["series"], d["length"]), (3, "return", 400))
        want = np.median([curve_column(self.path("truck-sarsa", s), "return") for s in (1, 2, 3)], axis=0)
        self.assertAlmostEqual(d["final_median"], float(want[-1]), places=12)
        self.assertEqual(d["window"], 400 // 20)  # a running mean over 1/20 of the run
        self.assertEqual(self.figures["truck-sarsa-curve"]["panels"][0]["line_points"], 400 - d["window"] + 1)
        # Figure 5.14 from the median trial's logged test episodes (the
        # episode log of docs/baselines.md): (a) the final positions of the
        # unsolved ones by end reason, (b) every episode at t = 100; the
        # plotted points counted against h5py.
        fail = self.figures["truck-truck-sarsa-failures"]
        snap = self.figures["truck-truck-sarsa-snapshot"]
        seed = fail["data"]["seed"]
        self.assertEqual(snap["data"]["seed"], seed)
        with h5py.File(self.path("truck-sarsa", seed), "r") as f:
            ep = f["episodes"]
            test = ep["set"][()] == 2
            self.assertEqual(int(test.sum()), 40)  # experiments/truck/sarsa.toml logs every test episode
            solved = ep["solved"][()].astype(bool)
            reasons = [n.decode() if isinstance(n, bytes) else n for n in f["task/end_reasons"][()]]
            want = {}
            for r in ep["reason"][()][test & ~solved]:
                want[reasons[r]] = want.get(reasons[r], 0) + 1
            final = ep["final_raw_state"][()][test & ~solved]
        self.assertEqual(fail["data"]["reasons"], want)
        self.assertEqual(fail["panels"][0]["scatter_points"], len(final))
        self.assertGreater(len(final), 0)
        self.assertEqual(snap["data"]["episodes"], 40)
        self.assertEqual(snap["panels"][0]["scatter_points"], 40)
        self.assertEqual(snap["data"]["t"], 100)
        median = sorted((1, 2, 3), key=lambda s: champion_counts(self.batch, "truck-sarsa")[s])[1]
        self.assertEqual(champion_counts(self.batch, "truck-sarsa")[seed],
                         champion_counts(self.batch, "truck-sarsa")[median])

    def test_treegp(self):
        fig = self.figures["truck-treegp"]
        self.assertEqual(fig["data"]["categories"], ["0ADF/no wall", "0ADF", "1ADF"])
        self.assertEqual(fig["panels"][0]["scatter_points"], 9)
        for adfs in (0, 1):
            e = self.results["experiments"][f"truck/truck-treegp_{adfs}adf"]
            got = {int(k): v for k, v in e["levels"]["0"]["champion_test_solved"]["by_seed"].items()}
            self.assertEqual(got, champion_counts(self.batch, f"truck-treegp_{adfs}adf"))
        self.assertNotIn("no tree-GP trials", self.md)
        self.assertIn("no 2ADF experiment", self.md)

    def test_figure_a2_best_of_generation_and_population_median(self):
        """Figure A.2: panel (a) the median over trials of the best-of-
        generation adjusted fitness, (b) of the population's median; the
        plotted values (figures.json, read back from the lines) against the
        medians computed here from /training_curve with h5py."""
        fig = self.figures["truck-treegp-curve"]
        self.assertEqual(len(fig["panels"]), 2)
        self.assertIn("best-of-generation", fig["panels"][0]["title"])
        self.assertIn("median", fig["panels"][1]["title"])
        lengths = 0
        for name, label in (("truck-treegp_0adf", "0ADF"), ("truck-treegp_1adf", "1ADF"),
                            ("truck-treegp_0adf_nowall", "0ADF/no wall")):
            d = fig["data"][label]
            self.assertEqual(d["series"], "best_adjusted")
            for series in ("best_adjusted", "median_adjusted"):
                cols = np.array([curve_column(self.path(name, s), series) for s in (1, 2, 3)])
                self.assertEqual(cols.shape, (3, 2))  # generations 0 and 1
                want = np.median(cols, axis=0)
                self.assertEqual(d["panels"][series]["plotted"], [float(v) for v in want], (label, series))
                self.assertEqual(d["panels"][series]["x"], [0.0, 1.0])
                got = self.results["baseline_curves"]["truck"]["treegp-curve"][label][series]
                self.assertEqual(got["median"], [float(v) for v in want])
            # (a) is not (b): the best of a generation is at least its median.
            self.assertTrue(all(b >= m for b, m in zip(d["panels"]["best_adjusted"]["plotted"],
                                                       d["panels"]["median_adjusted"]["plotted"])))
            lengths += 2
        self.assertEqual([p["line_points"] for p in fig["panels"]], [lengths, lengths])

    def test_nowall_is_scored_on_the_thesis_worlds_test_starts(self):
        """A.0.2: the no-wall champions play the thesis world's test starts
        (those of the 0ADF runs, on thesis.truck), without the wall: the
        report's counts are `sbb evaluate --points` of those starts, run
        here, not the run's own test set."""
        with h5py.File(self.path("truck-treegp_0adf", 1), "r") as f:
            starts = f["final/test_points/v"][()][:, :4]
        with h5py.File(self.path("truck-treegp_0adf_nowall", 1), "r") as f:
            own_starts = f["final/test_points/v"][()][:, :4]
        self.assertFalse(np.array_equal(starts, own_starts), "the two worlds' test sets should differ")
        csv = os.path.join(self.tmp, "starts.csv")
        with open(csv, "w") as fh:
            fh.write("x,y,theta_c,theta_s\n" + "".join(",".join(repr(float(x)) for x in v) + "\n" for v in starts))
        e = self.results["experiments"]["truck/truck-treegp_0adf_nowall"]
        got = {int(k): v for k, v in e["levels"]["0"]["champion_test_solved"]["by_seed"].items()}
        want = {}
        for s in (1, 2, 3):
            r = subprocess.run([SBB, "evaluate", self.path("truck-treegp_0adf_nowall", s), "--points", csv,
                                "--threads", "1"], check=True, capture_output=True, text=True)
            rows = [ln.split(",") for ln in r.stdout.splitlines() if ln and ln[0].isdigit()]
            self.assertEqual(len(rows), len(starts))
            want[s] = sum(int(b[2]) for b in rows)
            res = self.results["rescored"][self.path("truck-treegp_0adf_nowall", s)]
            self.assertEqual(res["thesis_test_solved"], want[s])
            self.assertEqual(res["own_test_solved"], champion_counts(self.batch, "truck-treegp_0adf_nowall")[s])
        self.assertEqual(got, want)
        self.assertIn("scored on the test starts of the thesis world", self.md)
        # Without sbb the run's own counts stay, and the report says so.
        out = os.path.join(self.tmp, "report_nosbb")
        results, _, _ = report([self.batch], out, "--sbb", os.path.join(self.tmp, "no-such-sbb"))
        e = results["experiments"]["truck/truck-treegp_0adf_nowall"]
        self.assertEqual({int(k): v for k, v in e["levels"]["0"]["champion_test_solved"]["by_seed"].items()},
                         champion_counts(self.batch, "truck-treegp_0adf_nowall"))
        self.assertTrue(any("scored on its own world's test starts" in m for m in results["missing"]))


class ClaimsTest(unittest.TestCase):
    """The claims table's rules (report.claims) on synthetic results: each
    claim added or changed for issue 23 holds on values made to satisfy it
    and fails on values made to break it."""

    @classmethod
    def setUpClass(cls):
        cls.report = load_report()

    def rep(self):
        import types
        return types.SimpleNamespace(results={"experiments": {}, "tests": {}, "claims": [], "missing": [],
                                              "symmetry": {}}, say=lambda *a, **k: None)

    def counts(self, rep, domain, label, values, learner="sbb"):
        args = argparse.Namespace(bootstrap=50, bootstrap_seed=1)
        by_seed = {s + 1: v for s, v in enumerate(values)}
        rep.results["experiments"][f"{domain}/{label}"] = {
            "domain": domain, "label": label, "learner": learner,
            "levels": {"0": {"champion_test_solved": self.report.summary(by_seed, args)}}}
        return by_seed

    def claim(self, rep, source, text):
        self.report.claims(rep)
        found = [c for c in rep.results["claims"] if c["source"] == source and text in c["claim"]]
        self.assertEqual(len(found), 1, [c["claim"] for c in rep.results["claims"] if c["source"] == source])
        return found[0]

    def test_a_direction_the_thesis_did_not_find_significant_holds_on_direction(self):
        # Table 5.2: Layered > Modular, p = 0.05277. A significant improvement holds.
        for layered, modular, want in (([30 + k for k in range(10)], list(range(10)), True),
                                       ([6, 5, 4, 7, 3, 8, 2, 9, 1, 10], list(range(10)), True),
                                       (list(range(10)), [30 + k for k in range(10)], False)):
            rep = self.rep()
            cats = {"Layered": self.counts(rep, "truck", "Layered", layered),
                    "Modular": self.counts(rep, "truck", "Modular", modular)}
            rep.results["tests"]["truck"] = self.report.mwu_rows(cats)
            c = self.claim(rep, "Table 5.2", "Layered > Modular")
            self.assertIs(c["holds"], want, c)
            self.assertIn("p = ", c["measured"])
        # A claim the thesis found significant still needs significance.
        rep = self.rep()
        cats = {"Layered": self.counts(rep, "truck", "Layered", [6, 5, 4, 7, 3, 8, 2, 9, 1, 10]),
                "Monolithic": self.counts(rep, "truck", "Monolithic", list(range(10)))}
        rep.results["tests"]["truck"] = self.report.mwu_rows(cats)
        self.assertIs(self.claim(rep, "Table 5.2", "Layered > Monolithic")["holds"], False)

    def test_appendix_a_medians_above_8_but_4adf(self):
        names = ["0ADF/no wall", "0ADF", "1ADF", "2ADF", "3ADF", "4ADF"]
        for meds, want in (([300, 40, 30, 20, 10, 8], True), ([300, 40, 30, 20, 10, 9], False),
                           ([5, 40, 30, 20, 10, 3], False), ([300, 40, 30, None, 10, 3], None)):
            rep = self.rep()
            for n, m in zip(names, meds):
                if m is not None:
                    self.counts(rep, "truck", n, [m] * 3, learner="treegp")
            self.assertIs(self.claim(rep, "A.0.3", "but 4ADF")["holds"], want, meds)

    def test_sarsa_plateau(self):
        x = np.arange(1000)
        for curve, want in ((np.minimum(x / 300.0, 1.0) * 100 - 600, True), (x / 10.0 - 600, False)):
            rep = self.rep()
            rep.results["baseline_curves"] = {"truck": {"sarsa-curve": {"SARSA": {"return": {
                "median": list(curve), "length": 1000, "first_median": curve[0], "final_median": curve[-1]}}}}}
            self.assertIs(self.claim(rep, "Figure 5.15", "plateau")["holds"], want)

    def test_truck_efficiency(self):
        for modular, incremental, want_eff, want_var in (([50, 52, 55, 60], [20, 90, 140, 300], True, True),
                                                          ([150, 152, 155, 160], [50, 51, 52, 53], False, False)):
            rep = self.rep()
            steps = {"Modular": modular, "Monolithic": [51, 53, 54, 58], "Layered": [70, 75, 80, 85],
                     "Incremental": incremental}
            rep.results["per_level"] = {"truck": {"steps": {k: {"values": v, "median": float(np.median(v))}
                                                            for k, v in steps.items()}}}
            self.assertIs(self.claim(rep, "5.3.5", "similar efficiency")["holds"], want_eff)
            self.assertIs(self.claim(self.rep_like(rep), "5.3.5", "greatest variance")["holds"], want_var)

    def rep_like(self, rep):
        rep.results["claims"] = []
        return rep

    def test_curves_at_the_switch(self):
        def curve(before, after):
            return {"median": [0.0] * 9 + [before] + after + [1.0] * 80, "switches": [10]}
        for layered, incremental, want in ((curve(0.5, [0.1] * 10), curve(0.5, [0.45] * 10), True),
                                           (curve(0.5, [0.45] * 10), curve(0.5, [0.1] * 10), False)):
            rep = self.rep()
            rep.results["curves"] = {"pinball": {"Layered": layered, "Incremental": incremental}}
            self.assertIs(self.claim(rep, "Figure 5.12", "dips more")["holds"], want)
        for after, want in (([0.5] + [0.8] * 9, True), ([0.2] + [0.8] * 9, False), ([0.5] * 10, False)):
            rep = self.rep()
            rep.results["curves"] = {"truck": {"Layered": curve(0.5, after)}}
            self.assertIs(self.claim(rep, "Figure 5.19", "jumps without")["holds"], want, after)

    def test_symbionts_and_instructions_per_host(self):
        for sym, ins, want in (([5, 6, 8, 9, 12], [7, 10, 12, 20, 3], True), ([2, 3, 3, 4, 30], [3, 4, 5, 30, 40], False)):
            rep = self.rep()
            def fig(v):
                return {"Layered": {"values": v[:3], "median": float(np.median(v[:3]))},
                        "Layered L0 tree": {"values": v[3:], "median": float(np.median(v[3:]))}}
            rep.results["per_level"] = {"pinball": {"symbionts": fig(sym), "instructions": fig(ins)}}
            self.assertIs(self.claim(rep, "5.2.6", "5-10 symbionts")["holds"], want)
            self.assertIs(self.claim(self.rep_like(rep), "5.2.6", "7-17 instructions")["holds"], want)

    def test_layered_meta_lowest(self):
        for meta, want in ((100, True), (400, False)):
            rep = self.rep()
            rep.results["categories"] = {"pinball": {k: {"median": m} for k, m in (
                ("Monolithic", 450), ("Layered", 470), ("Layered (meta)", meta), ("Modular (meta)", 300),
                ("SARSA", 50))}}
            self.assertIs(self.claim(rep, "5.4", "Layered (meta) is the lowest")["holds"], want)

    def test_more_adfs_learn_more_slowly(self):
        for rises, want in (([3.0, 2.0, 1.0], True), ([3.0, 4.0, 1.0], False)):
            rep = self.rep()
            rep.results["baseline_curves"] = {"truck": {"treegp-curve": {
                f"{k}ADF": {"best_adjusted": {"first_median": 1.0, "final_median": 1.0 + r}} for k, r in enumerate(rises)}}}
            self.assertIs(self.claim(rep, "Figure A.2", "learns more slowly")["holds"], want)

    def test_alternate_world_orderings(self):
        # Table 5.1's SBB orderings: Layered = Incremental > Modular = Monolithic, above their (meta).
        good = {"Monolithic": 300, "Incremental": 400, "Modular": 300, "Layered": 400,
                "Modular (meta)": 100, "Layered (meta)": 100}
        for values, want in ((good, True), (dict(good, Layered=200), False)):
            cats = {k: {s: v + s for s in range(10)} for k, v in values.items()}
            cats["Modular"] = {s: 300 + (9 - s) for s in range(10)}  # interleaved with Monolithic: not significant
            cats["Layered"] = {s: values["Layered"] + (9 - s) for s in range(10)}
            rep = self.rep()
            rep.results["families"] = {"pinball/alternate-world": {"tests": self.report.mwu_rows(cats)}}
            c = self.claim(rep, "5.2.8", "alternate world")
            self.assertIs(c["holds"], want, c)
        rep = self.rep()
        self.assertIsNone(self.claim(rep, "5.2.8", "alternate world")["holds"])


def evaluate_json(path, *options):
    """`sbb evaluate RUN --json OPTIONS...`, parsed."""
    r = subprocess.run([SBB, "evaluate", path, "--json", "--threads", "1", *options],
                       check=True, capture_output=True, text=True)
    return json.loads(r.stdout)


class TransferTest(unittest.TestCase):
    """report.py --transfer (issue 11 section 3): the table's counts against
    `sbb evaluate --json` run here, the targets against the shipped worlds
    listed here, and the cache."""

    TRUCK_SMALL = ["--set", "evaluation.validation=6", "--set", "evaluation.test=8"]
    RUNS = [
        ("pinball/layered.toml", "pinball-layered", ["--generations", "2"] + SMALL + PINBALL, [1]),
        ("pinball/incremental.toml", "pinball-incremental", ["--generations", "2"] + SMALL + PINBALL, [1]),
        # The reverse direction: evolved on box2d.
        ("pinball/layered.toml", "pinball-layered", ["--generations", "2"] + SMALL + PINBALL
         + ["--set", "domain.plant=box2d"], [3]),
        ("truck/layered.toml", "truck-layered", ["--generations", "2"] + SMALL + TRUCK_SMALL, [1]),
    ]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="transfer_test_")
        cls.batch = os.path.join(cls.tmp, "batch")
        os.makedirs(cls.batch)
        for config, name, extra, seeds in cls.RUNS:
            for s in seeds:
                run_sbb(config, name, extra, s, cls.batch)
        cls.out = os.path.join(cls.tmp, "report")
        cls.results, _, cls.md = report([cls.batch], cls.out, "--transfer", "--sbb", SBB,
                                        "--transfer-threads", "1")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_file(self, name, seed):
        return os.path.join(self.batch, f"{name}-seed{seed}.h5")

    def worlds(self, suffix):
        folder = os.path.join(SOURCE, "data", "worlds")
        return {fn: os.path.join(folder, fn) for fn in os.listdir(folder) if fn.endswith(suffix)}

    def expected_rows(self):
        """{(experiment, seed): {(plant, world) tested on: sbb evaluate options}}, from the
        run files (h5py) and the shipped worlds."""
        plants = {"pinball": ("box2d", "reference"), "truck": ("kinematic", "dynamic")}
        suffix = {"pinball": ".maze", "truck": ".truck"}
        out = {}
        for config, name, extra, seeds in self.RUNS:
            domain = name.split("-")[0]
            for s in seeds:
                with h5py.File(self.run_file(name, s), "r") as f:
                    plant = tomllib.loads(f["config/toml"].asstr()[()])["domain"]["plant"]
                    world = f["world/text"].asstr()[()]
                    own = os.path.basename(f["world"].attrs["name"])
                targets = {(p, own): ["--plant", p] for p in plants[domain] if p != plant}
                for fn, path in self.worlds(suffix[domain]).items():
                    with open(path) as fh:
                        if fh.read() != world:
                            targets[(plant, fn)] = ["--world", path]
                out[(f"{domain}/{name}", str(s))] = targets
        return out

    def test_counts_equal_sbb_evaluate(self):
        rows = [r for d in self.results["transfer"]["domains"].values() for r in d]
        got = {}
        for r in rows:
            for s in r["by_seed"]:
                key = (r["experiment"], s)
                te = (r["tested_on"]["plant"], r["tested_on"]["world"])
                got.setdefault(key, {})[te] = (r["by_seed"][s], r["evaluated"][s], r["skipped"][s],
                                               r["own_by_seed"][s])
        want = self.expected_rows()
        self.assertEqual({k: sorted(v) for k, v in got.items()}, {k: sorted(v) for k, v in want.items()})
        skipped_somewhere = False
        for (experiment, seed), targets in want.items():
            path = self.run_file(experiment.split("/")[1], seed)
            with h5py.File(path, "r") as f:
                own = int(np.count_nonzero(f["final/champion/test/solved"][()]))
                tests = len(f["final/champion/test/solved"][()])
            for te, options in targets.items():
                j = evaluate_json(path, *options)
                self.assertEqual(got[(experiment, seed)][te], (j["solved"], j["evaluated"], j["skipped"], own),
                                 f"{experiment} seed {seed} on {te}")
                self.assertEqual(j["evaluated"] + j["skipped"], tests)
                skipped_somewhere |= j["skipped"] > 0
        self.assertTrue(skipped_somewhere)  # the mazes differ: some stored starts are invalid elsewhere
        # Both directions of the pinball plants, and the thesis's maze to the others.
        pinball = self.results["transfer"]["domains"]["pinball"]
        for a, b in (("reference", "box2d"), ("box2d", "reference")):
            self.assertTrue(any(r["evolved_on"]["plant"] == a and r["tested_on"]["plant"] == b for r in pinball))
        self.assertIn("| Layered | reference, pinball_hard.maze | box2d, pinball_hard.maze |", self.md)
        self.assertIn("| kinematic, thesis.truck | dynamic, thesis.truck |", self.md)
        self.assertIn("truck: no champion evolved on the dynamic plant to test on kinematic", self.md)
        for r in pinball:
            self.assertEqual(r["median"], float(np.median(list(r["by_seed"].values()))))

    def test_fresh_points_and_the_cache(self):
        # One trial, so that the two reports below stay cheap.
        batch = os.path.join(self.tmp, "one")
        os.makedirs(batch, exist_ok=True)
        shutil.copy(self.run_file("pinball-incremental", 1), batch)
        out = os.path.join(self.tmp, "report_points")
        args = ("--transfer", "--sbb", SBB, "--transfer-points", "5", "--transfer-seed", "4",
                "--transfer-threads", "1")
        results, _, md = report([batch], out, *args)
        self.assertEqual(results["transfer"]["evaluations"]["cached"], 0)
        path = self.run_file("pinball-incremental", 1)
        own = evaluate_json(path, "--points", "5", "--seed", "4")
        rows = [r for r in results["transfer"]["domains"]["pinball"] if r["experiment"] == "pinball/pinball-incremental"]
        self.assertEqual(len(rows), 3)  # box2d, and the two other mazes
        for r in rows:
            te = r["tested_on"]
            options = ["--plant", te["plant"]] if te["world"] == "pinball_hard.maze" else \
                ["--world", os.path.join(SOURCE, "data", "worlds", te["world"])]
            j = evaluate_json(path, "--points", "5", "--seed", "4", *options)
            self.assertEqual((r["by_seed"]["1"], r["evaluated"]["1"], r["skipped"]["1"]),
                             (j["solved"], 5, 0))
            self.assertEqual(r["own_by_seed"]["1"], own["solved"])
        # A rerun evaluates nothing again, and says so.
        files = sorted(os.listdir(os.path.join(out, "transfer")))
        again, _, md2 = report([batch], out, *args)
        self.assertEqual(again["transfer"]["evaluations"]["run"], 0)
        self.assertEqual(again["transfer"]["evaluations"]["cached"], results["transfer"]["evaluations"]["run"])
        self.assertEqual(sorted(os.listdir(os.path.join(out, "transfer"))), files)
        self.assertEqual(again["transfer"]["domains"], results["transfer"]["domains"])
        self.assertIn("0 run now", md2)


def main():
    global SBB, SOURCE
    p = argparse.ArgumentParser()
    p.add_argument("--sbb", required=True)
    p.add_argument("--source", required=True)
    args, rest = p.parse_known_args()
    SBB, SOURCE = os.path.abspath(args.sbb), os.path.abspath(args.source)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()

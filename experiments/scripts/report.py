#!/usr/bin/python3
"""experiments/scripts/report.py: the thesis's analyses (Chapter 5,
Appendix A) of batches of run files, as a report.

    /usr/bin/python3 experiments/scripts/report.py BATCH_DIR [BATCH_DIR ...] --out REPORT_DIR

A BATCH_DIR is a folder of run files (`sbb batch --dir`, or any folder of
`sbb run` outputs); its manifest (batch.toml) is read when present. Trials
are grouped by domain and experiment (the run name: `pinball-layered`...),
styles recognised in run names (Monolithic, Incremental, Modular,
Layered). Writes into REPORT_DIR:

- report.md: every table and figure (PNG beside SVG), what is missing and why;
- results.json: per experiment and level the champion test counts by seed,
  medians, quartiles, bootstrap confidence intervals of medians, every
  Mann-Whitney p-value, the claims of Chapter 5 against the measured values;
- figures.json: what each figure shows (panels, axes, plotted points), for
  tests and scripts.

It works on whatever the batches hold and lists what is missing (an
experiment, a record, an incomplete trial) instead of failing. docs/analyses.md
describes every figure and the choices made where the thesis is not exact.
"""

import argparse
import itertools
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sbbruns  # noqa: E402
from sbbruns import Missing  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The thesis's figure and table numbers per domain (None: not in the thesis).
NUMBERS = {
    "pinball": {"generalisation": "Figure 5.1", "mwu": "Table 5.1", "layered_levels": "Figure 5.2",
                "policy": "Figure 5.3", "trajectory_meta": "Figure 5.4", "winning_bids": "Figure 5.5",
                "trajectory_atomic": "Figure 5.6", "training_points": "Figures 5.7, 5.8",
                "symbionts": "Figure 5.9", "instructions": "Figure 5.10", "steps": "Figure 5.11",
                "curves": "Figure 5.12"},
    "truck": {"generalisation": "Figure 5.13", "mwu": "Table 5.2", "sarsa_behaviour": "Figure 5.14",
              "sarsa_curve": "Figure 5.15", "symbionts": "Figure 5.16", "instructions": "Figure 5.17",
              "steps": "Figure 5.18", "curves": "Figure 5.19", "trajectory_meta": "Figure 5.20",
              "snapshot": "Figure 5.21", "symmetry": "Table 5.3", "treegp_generalisation": "Figure A.1",
              "treegp_curve": "Figure A.2"},
}
# The thesis's test-set sizes (5.1: 500 pinball starts; 5.3.1: 1000 truck starts).
THESIS_TEST_POINTS = {"pinball": 500, "truck": 1000}
# Experiments the thesis runs per domain (what a complete batch holds).
EXPECTED = {"pinball": ["Monolithic", "Incremental", "Modular", "Layered", "SARSA"],
            "truck": ["Monolithic", "Incremental", "Modular", "Layered", "SARSA",
                      "0ADF/no wall", "0ADF", "1ADF", "2ADF", "3ADF", "4ADF"]}
ALPHA = 0.05          # significance level of the claims table
R_PRINT_FLOOR = 2.2e-16  # R prints smaller p-values as "< 2.2e-16"

# ---------------------------------------------------------------- statistics


def quartiles(x):
    """Q1, median, Q3 with linear interpolation (numpy's default, R's type 7)."""
    q = np.percentile(np.asarray(x, dtype=float), [25, 50, 75])
    return [float(v) for v in q]


def bootstrap_median_ci(x, resamples, seed, level=0.95):
    """Percentile bootstrap interval of the median: `resamples` resamples
    with replacement drawn by numpy's PCG64 generator seeded with `seed`."""
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return None
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(x), size=(resamples, len(x)))
    meds = np.median(x[idx], axis=1)
    lo, hi = np.percentile(meds, [50 * (1 - level), 50 * (1 + level)])
    return [float(lo), float(hi)]


def mann_whitney(a, b):
    """Two-sided Mann-Whitney U (scipy.stats.mannwhitneyu) with R's
    wilcox.test choice of method: exact when both samples have fewer than
    50 values and there are no ties, else the normal approximation with tie
    and continuity corrections. Returns (U of a, p, method)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ties = len(np.unique(np.concatenate([a, b]))) < len(a) + len(b)
    method = "exact" if len(a) < 50 and len(b) < 50 and not ties else "asymptotic"
    r = stats.mannwhitneyu(a, b, alternative="two-sided", method=method, use_continuity=True)
    return float(r.statistic), float(r.pvalue), method


def summary(values_by_seed, args):
    vals = [values_by_seed[s] for s in sorted(values_by_seed)]
    if not vals:
        return {"trials": 0}
    q1, med, q3 = quartiles(vals)
    return {"trials": len(vals), "by_seed": {str(s): values_by_seed[s] for s in sorted(values_by_seed)},
            "median": med, "q1": q1, "q3": q3, "min": float(min(vals)), "max": float(max(vals)),
            "median_ci95": bootstrap_median_ci(vals, args.bootstrap, args.bootstrap_seed)}


def fmt_p(p):
    return f"{p:.4g}" + (" (R prints < 2.2e-16)" if p < R_PRINT_FLOOR else "")

# ---------------------------------------------------------------- figures


class Figures:
    """Saves each figure as PNG and SVG and describes it for figures.json:
    per panel its title, axis labels, tick labels and what is plotted
    (scatter points, line points, violins, boxes), read back from the
    matplotlib objects."""

    def __init__(self, out):
        self.out = out
        self.manifest = {}

    def save(self, fig, name, data=None):
        panels = [self.describe(ax) for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"]
        png, svg = f"{name}.png", f"{name}.svg"
        fig.savefig(os.path.join(self.out, png), dpi=90)
        fig.savefig(os.path.join(self.out, svg))
        plt.close(fig)
        self.manifest[name] = {"files": [png, svg], "panels": panels, "data": data or {}}
        return png

    @staticmethod
    def describe(ax):
        from matplotlib.collections import PathCollection, PolyCollection
        scatter = sum(len(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection))
        violins = sum(1 for c in ax.collections if isinstance(c, PolyCollection) and c.get_gid() == "violin")
        boxes = sum(1 for ln in ax.lines if ln.get_gid() == "box-median")
        line_points = sum(len(ln.get_xdata()) for ln in ax.lines if ln.get_gid() not in ("box", "box-median", "decor"))
        return {"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                "xticklabels": [t.get_text() for t in ax.get_xticklabels()],
                "scatter_points": int(scatter), "line_points": int(line_points),
                "violins": int(violins), "boxes": int(boxes), "ylim": [float(v) for v in ax.get_ylim()]}


# Fewer values than this get no violin: a density drawn from three trials
# claims a shape the data cannot show; the points alone are drawn.
MIN_VIOLIN = 5


def spread(vals, width=0.3):
    """Horizontal offsets that set equal values side by side (they would
    overplot as one point), centred on 0; unequal values stay at 0."""
    off = np.zeros(len(vals))
    for v in np.unique(vals):
        idx = np.flatnonzero(vals == v)
        if len(idx) > 1:
            off[idx] = np.linspace(-width / 2, width / 2, len(idx))
    return off


def violins(ax, categories, split_after=None, counts=True):
    """One violin per category [(label, values)] of at least MIN_VIOLIN
    values, with every value drawn as a point (equal values side by side)
    and the median as a red bar; a vertical line after the category
    `split_after` (the level-0 / level-1 split of the thesis). With
    `counts`, the y axis starts at 0, so that counts compare by height."""
    for i, (label, vals) in enumerate(categories):
        vals = np.asarray(vals, dtype=float)
        if len(vals) >= MIN_VIOLIN and len(np.unique(vals)) >= 2:
            parts = ax.violinplot([vals], positions=[i], showextrema=False, widths=0.8)
            for body in parts["bodies"]:
                body.set_gid("violin")
                body.set_alpha(0.35)
        if len(vals):
            ax.scatter(i + spread(vals), vals, s=12, color="k", zorder=3, clip_on=False)
            ax.plot([i - 0.25, i + 0.25], [np.median(vals)] * 2, color="tab:red", lw=2, gid="decor")
    ax.set_xticks(range(len(categories)))
    ax.set_xticklabels([c[0] for c in categories], rotation=30, ha="right")
    ax.set_xlim(-0.6, len(categories) - 0.4)
    if split_after is not None and 0 <= split_after < len(categories) - 1:
        ax.axvline(split_after + 0.5, color="grey", lw=1, gid="decor")
    if counts:  # whole numbers from 0 (at least to 1: all zeros still reads as a count)
        from matplotlib.ticker import MaxNLocator
        ax.set_ylim(0, max(1.0, ax.get_ylim()[1]))
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))


def boxes(ax, positions, data, width):
    """Box plots (quartiles, whiskers at 1.5 IQR) marked for figures.json."""
    bp = ax.boxplot(data, positions=positions, widths=width, manage_ticks=False, showfliers=False)
    for k, lines in bp.items():
        for ln in lines:
            ln.set_gid("box-median" if k == "medians" else "box")


def draw_maze(ax, trial):
    polys, target, _ = sbbruns.world_polygons(trial.world_text)
    for p in polys:
        ax.fill(p[:, 0], p[:, 1], color="0.75", zorder=0, gid="decor")
    ax.set_xlim(0, 1)
    ax.set_ylim(1, 0)  # +y downwards, as the original viewer and Figure 4.1
    ax.set_aspect("equal")
    return target


def draw_truck_world(ax, trial):
    walls, semi = sbbruns.truck_world(trial.world_text)
    for x0, x1, y0, y1 in walls:
        ax.fill([x0, x1, x1, x0], [y0, y0, y1, y1], color="0.75", zorder=0, gid="decor")
    ax.axvline(0, color="k", lw=0.8, gid="decor")
    ax.set_aspect("equal", adjustable="datalim")
    return semi

# ---------------------------------------------------------------- the report


class Report:
    def __init__(self, args):
        self.args = args
        self.md = []
        self.missing = []
        self.results = {"experiments": {}, "tests": {}, "claims": [], "missing": self.missing,
                        "symmetry": {}, "settings": {
                            "bootstrap_resamples": args.bootstrap, "bootstrap_seed": args.bootstrap_seed,
                            "alpha": ALPHA, "symmetry_pair_tolerance": args.symmetry_pair_tol,
                            "symmetry_tolerance": args.symmetry_tol,
                            "symmetry_fraction": args.symmetry_fraction}}
        self.figures = Figures(args.out)

    def say(self, text=""):
        self.md.append(text)

    def lack(self, what):
        """Record something missing, once, and say it in the report."""
        if what not in self.missing:
            self.missing.append(what)
        self.say(f"> **Missing:** {what}")
        self.say()

    def figure(self, fig, name, caption, data=None):
        png = self.figures.save(fig, name, data)
        self.say(f"![{caption}]({png})")
        self.say()
        self.say(f"*{caption}* ([SVG]({name}.svg))")
        self.say()


def group(trials, report):
    """{domain: {experiment: [trials by seed]}}, duplicates dropped."""
    out = {}
    seen = {}
    for t in trials:
        key = (t.experiment, t.seed)
        if key in seen:
            report.missing.append(f"{t.path}: duplicate of {seen[key]} (same experiment and seed), ignored")
            continue
        seen[key] = t.path
        out.setdefault(t.domain, {}).setdefault(t.run_name, []).append(t)
    for d in out.values():
        for ts in d.values():
            ts.sort(key=lambda t: t.seed)
    return out


def labels_of(experiments):
    """A label per experiment: its style when no other experiment of the
    domain has the same style, else its run name."""
    styles = {name: ts[0].style for name, ts in experiments.items()}
    counts = {}
    for s in styles.values():
        counts[s] = counts.get(s, 0) + 1
    return {name: (s if counts[s] == 1 else name) for name, s in styles.items()}


STYLE_ORDER = {s: i for i, s in enumerate(sbbruns.STYLES + ("SARSA",))}


def order_key(label):
    base = label.split(" ")[0]
    return (STYLE_ORDER.get(base, 50), label)


def levels_of(trials):
    return max((t.level_count for t in trials), default=0)

# ---------------------------------------------------------------- generalisation


def generalisation(rep, domain, experiments, labels):
    """Champion test counts per experiment and level, '(meta)' and
    population-wide counts; Figures 5.1/5.13, 5.2; Tables 5.1/5.2."""
    args = rep.args
    cats = {}  # label -> {seed: count}, with the level of the category
    cat_level = {}
    for name, ts in sorted(experiments.items(), key=lambda kv: order_key(labels[kv[0]])):
        label = labels[name]
        done = [t for t in ts if t.complete]
        res = {"domain": domain, "run_name": name, "label": label, "style": ts[0].style,
               "learner": ts[0].learner, "seeds": [t.seed for t in ts],
               "incomplete": [t.seed for t in ts if not t.complete], "levels": {}}
        if res["incomplete"]:
            rep.lack(f"{domain}/{name}: trials {res['incomplete']} are not complete (no /final): left out")
        top = max((t.champion.level for t in done), default=-1)
        nlev = levels_of(done)
        for lv in range(nlev):
            entry = {}
            champ = {}
            if lv == top:
                champ = {t.seed: int(t.champion.test_solved.sum()) for t in done}
            else:
                try:
                    for t in done:
                        h = t.champion_per_level(lv)
                        champ[t.seed] = int(t.host_test_outcomes(lv)["solved"][h].sum())
                except Missing as m:
                    entry["champion_missing"] = str(m)
                    rep.lack(f"{domain}/{name} level {lv} champion: {m.record}")
                    champ = {}
            entry["champion_test_solved"] = summary(champ, args)
            pop, meta = {}, {}
            if ts[0].learner != "sbb":  # a baseline has no population, only its champion
                res["levels"][str(lv)] = entry
                if champ:
                    cats[label] = champ
                    cat_level[label] = lv
                continue
            try:
                for t in done:
                    sol = t.host_test_outcomes(lv)["solved"]
                    pop[t.seed] = int(sol.any(axis=0).sum())
                    if lv < t.champion.level:
                        hosts, _ = t.policy_tree()
                        meta[t.seed] = int(sol[hosts[lv]].any(axis=0).sum())
                entry["population_test_solved"] = summary(pop, args)
                if meta:
                    entry["meta_test_solved"] = summary(meta, args)
            except Missing as m:
                entry["population_missing"] = str(m)
                if lv < top or nlev == 1:
                    rep.lack(f"{domain}/{name} level {lv} population-wide and '(meta)' counts: {m.record}")
            res["levels"][str(lv)] = entry
            if champ:
                key = label if lv == top else f"{label} L{lv}"
                cats[key] = champ
                cat_level[key] = lv
            if meta and lv == 0 and top > 0:
                cats[f"{label} (meta)"] = meta
                cat_level[f"{label} (meta)"] = 0
        rep.results["experiments"][f"{domain}/{name}"] = res
    return cats, cat_level


def table_counts(rep, domain, experiments, labels):
    rep.say("| experiment | trials | level | champion test solved: median [Q1, Q3] | 95% CI of the median | (meta) | population-wide |")
    rep.say("|---|---|---|---|---|---|---|")
    for name in sorted(experiments, key=lambda n: order_key(labels[n])):
        res = rep.results["experiments"][f"{domain}/{name}"]
        for lv, e in sorted(res["levels"].items()):
            c = e["champion_test_solved"]

            def cell(s):
                return f"{s['median']:g} [{s['q1']:g}, {s['q3']:g}]" if s and s.get("trials") else "record missing"
            ci = c.get("median_ci95")
            rep.say(f"| {labels[name]} | {c.get('trials', 0)} | {lv} | {cell(c)} | "
                    f"{'[%g, %g]' % tuple(ci) if ci else '—'} | {cell(e.get('meta_test_solved'))} | "
                    f"{cell(e.get('population_test_solved'))} |")
    rep.say()


def fig_generalisation(rep, domain, cats, cat_level, test_size):
    num = NUMBERS.get(domain, {}).get("generalisation", "")
    order = sorted(cats, key=lambda k: (cat_level[k], "(meta)" in k, order_key(k)))
    if not order:
        rep.lack(f"{domain}: no complete trial: no generalisation figure")
        return
    fig, ax = plt.subplots(figsize=(1.1 * len(order) + 2.5, 4.5))
    split = max([i for i, k in enumerate(order) if cat_level[k] == 0], default=None)
    # A test set of another size than the thesis's (pinball 500, truck
    # 1000) is drawn as a fraction, so that the figure compares by height.
    thesis = THESIS_TEST_POINTS.get(domain, test_size)
    scale = 1.0 if not test_size or test_size == thesis else 1.0 / test_size
    violins(ax, [(k, [cats[k][s] * scale for s in sorted(cats[k])]) for k in order], split, counts=scale == 1.0)
    if scale == 1.0:
        ax.set_ylabel(f"test points solved (of {test_size})")
    else:
        ax.set_ylabel(f"fraction of the test points solved\n(of {test_size}; the thesis's {domain} sets "
                      f"have {thesis})")
        ax.set_ylim(0, 1)
    ax.set_xlabel("experiment (level 0 | level 1)")
    ax.set_title(f"{domain}: champion generalisation")
    fig.tight_layout()
    rep.figure(fig, f"{domain}-generalisation",
               f"{num or domain}: test points solved by each trial's champion, per experiment and level "
               f"({sum(len(v) for v in cats.values())} values)",
               {"categories": order, "trials": [len(cats[k]) for k in order]})


def mwu_rows(cats):
    """Every pair of categories {label: {seed: count}}: U, p, medians."""
    rows = []
    keys = sorted(cats, key=order_key)
    for a, b in itertools.combinations(keys, 2):
        xa = [cats[a][s] for s in sorted(cats[a])]
        xb = [cats[b][s] for s in sorted(cats[b])]
        if len(xa) < 1 or len(xb) < 1:
            continue
        u, p, method = mann_whitney(xa, xb)
        rows.append({"a": a, "b": b, "n_a": len(xa), "n_b": len(xb), "U": u, "p": p, "method": method,
                     "median_a": float(np.median(xa)), "median_b": float(np.median(xb))})
    return rows


def mwu_tables(rep, domain, cats):
    """Every pair of categories; the thesis's rows are among them."""
    num = NUMBERS.get(domain, {}).get("mwu", "")
    rows = mwu_rows(cats)
    rep.results["tests"][domain] = rows
    rep.say(f"**{num or domain}: pairwise two-sided Mann-Whitney U tests** (scipy.stats.mannwhitneyu; "
            "exact p-values: the thesis's 2.2e-16 is R's printing floor, values below it are printed as they are).")
    rep.say()
    if not rows:
        rep.lack(f"{domain}: fewer than two experiments with champion counts: no Mann-Whitney tests")
        return
    rep.say("| A | B | n | median A | median B | U | p | method |")
    rep.say("|---|---|---|---|---|---|---|---|")
    for r in rows:
        rep.say(f"| {r['a']} | {r['b']} | {r['n_a']}, {r['n_b']} | {r['median_a']:g} | {r['median_b']:g} | "
                f"{r['U']:g} | {fmt_p(r['p'])} | {r['method']} |")
    rep.say()


def fig_layered_levels(rep, domain, experiments, labels):
    """Figure 5.2: per level, the champion, the population-wide count and
    champ+ (the union over the champion's tree's level-0 hosts)."""
    for name, ts in experiments.items():
        if ts[0].style != "Layered":
            continue
        res = rep.results["experiments"][f"{domain}/{name}"]
        cats = []
        for lv in sorted(res["levels"]):
            e = res["levels"][lv]
            for key, label in (("champion_test_solved", f"champ L{lv}"), ("meta_test_solved", f"champ+ L{lv}"),
                               ("population_test_solved", f"pop L{lv}")):
                s = e.get(key)
                if s and s.get("trials"):
                    cats.append((label, list(s["by_seed"].values()), int(lv)))
        if len(cats) <= 1:
            rep.lack(f"{NUMBERS.get(domain, {}).get('layered_levels', 'Figure 5.2')} ({domain}/{name}): needs "
                     "every host's test outcomes per level (/final/levels/level_L/test, [run] record_host_tests)")
            continue
        fig, ax = plt.subplots(figsize=(1.2 * len(cats) + 2, 4))
        split = max(i for i, c in enumerate(cats) if c[2] == 0) if any(c[2] == 0 for c in cats) else None
        violins(ax, [(c[0], c[1]) for c in cats], split)
        ax.set_ylabel("test points solved")
        ax.set_title(f"{labels[name]}: champion, champ+ and population per level")
        fig.tight_layout()
        num = NUMBERS.get(domain, {}).get("layered_levels")
        where = num or "Figure 5.2's analysis (the thesis draws it for pinball only)"
        rep.figure(fig, f"{domain}-{name}-levels", f"{where}: "
                   f"{labels[name]}: champion, champ+ and population-wide test counts per level",
                   {"categories": [c[0] for c in cats]})

# ---------------------------------------------------------------- complexity and efficiency


# What a lower level's category stands for. "L0" alone is level 0's own
# champion everywhere (Figures 5.1, 5.11: one host per trial); the size
# figures (5.9, 5.10) count the level-0 hosts of the champion's policy
# tree, several per trial, and say so: "L0 tree" (issue 20: "L0" meant
# both).
LOWER_CHAMPION = "{label} L{level}"
LOWER_TREE = "{label} L{level} tree"


def per_level_values(experiments, labels, value, lower=LOWER_CHAMPION):
    """{category: [values]} per experiment and level (level-0 categories
    first), `value(trial) -> {level: [values]}`; a lower level's category
    is named by `lower`. Missing propagates."""
    cats, lev = {}, {}
    for name, ts in experiments.items():
        for t in ts:
            if not t.complete or t.learner != "sbb":
                continue
            for lv, vals in value(t).items():
                key = labels[name] if lv == t.champion.level else lower.format(label=labels[name], level=lv)
                cats.setdefault(key, []).extend(vals)
                lev[key] = lv
    return cats, lev


def fig_per_level(rep, domain, key, experiments, labels, value, ylabel, caption, name, lower=LOWER_CHAMPION):
    num = NUMBERS.get(domain, {}).get(key, "")
    cats, lev = per_level_values(experiments, labels, value, lower)
    if not cats:
        rep.lack(f"{num or key} ({domain}): no value (no complete SBB trial, or no champion solved a test point)")
        return {}
    order = sorted(cats, key=lambda k: (lev[k], order_key(k)))
    split = max([i for i, k in enumerate(order) if lev[k] == 0], default=None)
    fig, ax = plt.subplots(figsize=(1.1 * len(order) + 2.5, 4))
    violins(ax, [(k, cats[k]) for k in order], split)
    ax.set_ylabel(ylabel)
    ax.set_xlabel("experiment (level 0 | level 1)")
    ax.set_title(f"{domain}: {ylabel}")
    fig.tight_layout()
    rep.figure(fig, f"{domain}-{name}", f"{num or name}: {caption}",
               {"categories": order, "values": [len(cats[k]) for k in order]})
    rep.results.setdefault("per_level", {}).setdefault(domain, {})[name] = {
        k: {"values": cats[k], "median": float(np.median(cats[k])) if cats[k] else None} for k in order}
    return cats


def sizes_value(which):
    def value(t):
        return {lv: [h[which] for h in hs] for lv, hs in t.tree_host_sizes().items()}
    return value


def steps_value(t):
    """Median steps of the champion's solved test episodes (top level);
    lower levels from the per-level champion when recorded."""
    c = t.champion
    out = {}
    if c.test_solved.any():
        out[c.level] = [float(np.median(c.test_steps[c.test_solved]))]
    for lv in range(c.level):
        try:
            h = t.champion_per_level(lv)
            o = t.host_test_outcomes(lv)
            if o["solved"][h].any():
                out[lv] = [float(np.median(o["steps"][h][o["solved"][h]]))]
        except Missing:
            pass
    return out

# ---------------------------------------------------------------- training curves


def fig_curves(rep, domain, experiments, labels):
    num = NUMBERS.get(domain, {}).get("curves", "")
    sbb = {n: [t for t in ts if t.learner == "sbb" and len(t.generations.get("raw_max", []))]
           for n, ts in experiments.items()}
    sbb = {n: ts for n, ts in sbb.items() if ts}
    if not sbb:
        rep.lack(f"{num or 'training curves'} ({domain}): no SBB trial with generations")
        return
    names = sorted(sbb, key=lambda n: order_key(labels[n]))
    every = rep.args.box_every
    # One y scale for every panel: the experiments are compared by height.
    fig, axes = plt.subplots(1, len(names) + 1, figsize=(4.2 * (len(names) + 1), 4), squeeze=False,
                             sharey=True)
    medians = {}
    data = {}
    for ax, name in zip(axes[0], names):
        curves = [t.generations["raw_max"] for t in sbb[name]]
        n = min(len(c) for c in curves)
        m = np.array([c[:n] for c in curves])
        gens = np.arange(n)
        at = gens[::every]
        boxes(ax, at, [m[:, g] for g in at], width=min(every, max(n / 4, 1)) * 0.6)
        med = np.median(m, axis=0)
        medians[name] = med
        ax.plot(gens, med, color="tab:blue", lw=1)
        phases = sbb[name][0].generations["phase"][:n]
        for k in np.flatnonzero(np.diff(phases)) + 1:
            ax.axvline(k - 0.5, color="grey", ls=":", gid="decor")
        ax.set_title(f"{labels[name]} ({len(curves)} trials)")
        ax.set_xlabel("generation")
        ax.set_ylabel("max host fitness (mean G over training points)")
        switches = (np.flatnonzero(np.diff(phases)) + 1).tolist()
        data[labels[name]] = {"trials": len(curves), "generations": int(n), "boxes_at": at.tolist(),
                              "median": med.tolist(), "switches": [int(k) for k in switches]}
    ax = axes[0][-1]
    styles = {"Incremental": "--", "Layered": "-"}
    for name in names:
        ax.plot(np.arange(len(medians[name])), medians[name], styles.get(sbb[name][0].style, "-."),
                label=labels[name])
    ax.set_title("medians")
    ax.set_xlabel("generation")
    ax.set_ylabel("median of max host fitness")
    ax.legend(fontsize="small")
    fig.tight_layout()
    rep.results.setdefault("curves", {})[domain] = data
    rep.figure(fig, f"{domain}-curves", f"{num or 'Training curves'}: maximum host fitness per generation, "
               f"box plots every {every} generations over trials, and the medians (dashed: Incremental, solid: Layered)",
               data={k: {kk: v[kk] for kk in ("trials", "generations", "boxes_at", "switches")} for k, v in data.items()})

# ---------------------------------------------------------------- one champion's behaviour


def best_hierarchical(experiments, prefer="Layered"):
    """The champion with most test points solved, of the Layered experiment
    (else any multi-level one): the thesis's example policy (Figures 5.3-5.6, 5.20)."""
    pool = [t for ts in experiments.values() for t in ts
            if t.complete and t.learner == "sbb" and t.champion.level >= 1]
    if not pool:
        return None
    pref = [t for t in pool if t.style == prefer] or pool
    return max(pref, key=lambda t: (int(t.champion.test_solved.sum()), -t.seed))


MARKERS = ["o", "^", "s", "D", "v", "P", "X", "*", "<", ">", "h", "p"]


def marker_legend(keys, label):
    return {k: (MARKERS[i % len(MARKERS)], plt.get_cmap("tab10")(i % 10), label(k)) for i, k in enumerate(keys)}


def fig_policy(rep, domain, t):
    """Figure 5.3: the champion's policy tree as a graphviz graph."""
    num = NUMBERS.get(domain, {}).get("policy", "")
    hosts, edges = t.policy_tree()
    lines = ["digraph policy {", "  rankdir=TB; node [fontsize=10];"]
    shapes = ["circle", "triangle", "box", "diamond", "invtriangle", "pentagon", "hexagon", "octagon"]
    sizes = t.tree_host_sizes()
    for lv, hs in hosts.items():
        for i, h in enumerate(hs):
            hid = int(t.levels[lv].host_ids[h])
            shape = "doublecircle" if lv == t.champion.level else "ellipse"
            lines.append(f'  h{lv}_{h} [label="level {lv} host {hid}\\n(index {h}, '
                         f'{sizes[lv][i][0]} symbionts)", shape={shape}];')
    n_atomic = 0
    for lv, h, sid, a, eff in edges:
        lines.append(f'  s{lv}_{sid} [label="{sid}\\n{eff} instr.", shape=box, style=filled, '
                     f'fillcolor={"black" if lv > 0 else "white"}, fontcolor={"white" if lv > 0 else "black"}, '
                     f'width=0.3, height=0.3];')
        lines.append(f"  h{lv}_{h} -> s{lv}_{sid};")
        if lv > 0:
            lines.append(f"  s{lv}_{sid} -> h{lv - 1}_{a};")
        else:
            name = t.action_names[a] if a < len(t.action_names) else str(a)
            lines.append(f'  a{a} [label="{name}", shape={shapes[a % len(shapes)]}, style=dashed];')
            lines.append(f"  s0_{sid} -> a{a} [style=dotted];")
            n_atomic += 1
    lines.append("}")
    dot = "\n".join(lines)
    base = f"{domain}-policy"
    with open(os.path.join(rep.args.out, base + ".dot"), "w") as fh:
        fh.write(dot + "\n")
    files = [base + ".dot"]
    if shutil.which("dot"):
        for ext in ("png", "svg"):
            subprocess.run(["dot", f"-T{ext}", "-o", os.path.join(rep.args.out, f"{base}.{ext}")],
                           input=dot.encode(), check=True)
        files += [base + ".png", base + ".svg"]
        rep.say(f"![policy tree]({base}.png)")
        rep.say()
    else:
        rep.lack("graphviz (`dot`) is not installed: Figure 5.3 written as .dot only")
    n_sym = {lv: sum(1 for e in edges if e[0] == lv) for lv in hosts}
    rep.figures.manifest[base] = {"files": files, "panels": [], "data": {
        "seed": t.seed, "experiment": t.run_name, "hosts": {str(k): len(v) for k, v in hosts.items()},
        "symbionts": {str(k): v for k, v in n_sym.items()}, "atomic_edges": n_atomic}}
    rep.say(f"*{num or 'Policy tree'}: the policy of {t.run_name} seed {t.seed} (test: "
            f"{int(t.champion.test_solved.sum())} of {len(t.champion.test_solved)} solved): level-1 host, "
            "its symbionts (black squares, effective instructions), the level-0 hosts they name, their "
            f"symbionts (white) and atomic actions.* ([SVG]({base}.svg), [dot]({base}.dot))")
    rep.say()


def trajectory_axes(ax, t, ep):
    if t.domain == "pinball":
        draw_maze(ax, t)
        ax.scatter([ep.point[2]], [ep.point[3]], s=250, color="k", zorder=4, label="exit")
        ax.scatter([ep.raw[0, 0]], [ep.raw[0, 1]], s=200, color="0.5", zorder=4, label="start")
    elif t.domain == "truck":
        draw_truck_world(ax, t)
        ax.scatter([ep.raw[0, 0]], [ep.raw[0, 1]], s=200, color="0.5", zorder=4, label="start")
    else:
        ax.scatter([ep.raw[0, 0]], [ep.raw[0, 1]], s=200, color="0.5", zorder=4, label="start")
    ax.set_xlabel(t.raw_state_names[0])
    ax.set_ylabel(t.raw_state_names[1])


def fig_trajectories(rep, domain, t, episodes):
    """Figures 5.4 / 5.20 (meta action per step) and 5.6 (atomic action)."""
    solved = [e for e in episodes if e.solved and e.level >= 1]
    if not solved:
        rep.lack(f"{domain}: no solved test episode of a hierarchical champion logged: no trajectory figures")
        return
    picks = sorted(solved, key=lambda e: -len(e.action))[:2]  # the longest: most switching to see
    for kind in ("meta", "atomic"):
        key = "trajectory_meta" if kind == "meta" else "trajectory_atomic"
        num = NUMBERS.get(domain, {}).get(key, "")
        if kind == "atomic" and domain == "truck":
            continue
        fig, axes = plt.subplots(1, len(picks), figsize=(5.5 * len(picks), 5.2), squeeze=False)
        data = []
        top = picks[0].level
        lv = t.levels[top - 1]

        def tag_of(ep):
            return ep.path_host[:, top - 1] if kind == "meta" else ep.action
        # One marker per host (or action) for every panel.
        leg = marker_legend(sorted({int(k) for ep in picks for k in tag_of(ep)}),
                            (lambda k: f"level-{top - 1} host {int(lv.host_ids[k])}") if kind == "meta"
                            else (lambda k: f"action {t.action_names[k]}"))
        for ax, ep in zip(axes[0], picks):
            tag = tag_of(ep)
            keys = sorted(set(tag.tolist()))
            trajectory_axes(ax, t, ep)
            counts = {}
            for k in keys:
                sel = np.flatnonzero(tag == k)
                m, c, lab = leg[k]
                ax.scatter(ep.raw[sel, 0], ep.raw[sel, 1], marker=m, s=14, facecolors="none", edgecolors=[c],
                           label=lab, zorder=3)
                counts[str(k)] = int(len(sel))
            ax.legend(fontsize="x-small", loc="best")
            ax.set_title(f"test point {ep.point_id}: {len(ep.action)} steps")
            data.append({"point_id": ep.point_id, "steps": int(len(ep.action)), "markers": counts})
        fig.suptitle(f"{t.run_name} seed {t.seed}: " +
                     ("level-0 host (meta action) deciding each step" if kind == "meta" else "atomic action of each step"))
        fig.tight_layout()
        rep.figure(fig, f"{domain}-trajectory-{kind}",
                   f"{num or 'Trajectories'}: {len(picks)} solved test trajectories of {t.run_name} seed {t.seed}, "
                   f"a marker per step (before the step's action) showing the "
                   + ("level-0 host the level-1 champion chose" if kind == "meta" else "atomic action"),
                   {"episodes": data})


def fig_winning_bids(rep, domain, t, episodes):
    """Figure 5.5: where each level-1 symbiont of the champion wins the bid,
    over all its logged test episodes, one panel per symbiont."""
    num = NUMBERS.get(domain, {}).get("winning_bids", "")
    eps = [e for e in episodes if e.level >= 1]
    if not eps:
        rep.lack(f"{domain}: no logged test episode of a hierarchical champion: no winning-bid figure")
        return
    top = eps[0].level
    raw = np.vstack([e.raw[:-1] for e in eps])
    sym = np.concatenate([e.path_symbiont[:, top] for e in eps])
    meta = np.concatenate([e.path_host[:, top - 1] for e in eps])
    keys = sorted(set(sym.tolist()))
    cols = min(len(keys), 4)
    rows = math.ceil(len(keys) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.6 * rows), squeeze=False,
                             sharex=True, sharey=True)
    counts = {}
    limit = rep.args.max_points
    for i, k in enumerate(keys):
        ax = axes[i // cols][i % cols]
        sel = np.flatnonzero(sym == k)
        counts[str(k)] = int(len(sel))
        shown = sel[:: max(1, math.ceil(len(sel) / limit))]
        if domain == "pinball":
            draw_maze(ax, t)
        elif domain == "truck":
            draw_truck_world(ax, t)
        ax.scatter(raw[shown, 0], raw[shown, 1], s=2, color="tab:blue")
        host = int(t.levels[top - 1].host_ids[meta[sel[0]]]) if len(sel) else -1
        ax.set_title(f"symbiont {k} → host {host}: {len(sel)} steps", fontsize=9)
        ax.set_xlabel(t.raw_state_names[0])
        ax.set_ylabel(t.raw_state_names[1])
    for j in range(len(keys), rows * cols):
        axes[j // cols][j % cols].set_visible(False)
    fig.tight_layout()
    rep.figure(fig, f"{domain}-winning-bids",
               f"{num or 'Winning bids'}: positions where each level-{top} symbiont of {t.run_name} seed {t.seed} "
               f"wins the bid, over its {len(eps)} logged test episodes ({len(sym)} steps; at most {limit} "
               "points drawn per panel, subsampled evenly)",
               {"symbionts": keys, "steps": counts, "episodes": len(eps), "max_points": limit})


def most_used_meta(t, episodes):
    """The level-0 host of the champion's tree deciding most test steps."""
    hosts, _ = t.policy_tree()
    steps = np.concatenate([e.path_host[:, 0] for e in episodes if e.level >= 1]) if episodes else np.array([])
    if len(steps) == 0:
        return hosts[0][0]
    return max(hosts[0], key=lambda h: (int(np.count_nonzero(steps == h)), -h))


def median_trial(trials):
    """The trial whose champion's test count is the median (the lower of
    the two middle ones; ties: the lower seed), or None."""
    done = sorted((t for t in trials if t.complete and t.champion is not None and t.test_points is not None),
                  key=lambda t: (int(t.champion.test_solved.sum()), t.seed))
    return done[(len(done) - 1) // 2] if done else None


def fig_test_maps(rep, domain, experiments, labels):
    """Per experiment, its median champion's test starts on the world,
    solved (filled) or not (a cross): where the policy generalises."""
    for name in sorted(experiments, key=lambda n: order_key(labels[n])):
        t = median_trial(experiments[name])
        if t is None or t.world_text is None:
            continue
        pts, solved = t.test_points[:, 0:2], np.asarray(t.champion.test_solved, dtype=bool)
        fig, ax = plt.subplots(figsize=(5.5, 5.5))
        if domain == "pinball":
            draw_maze(ax, t)
            ax.set_ylabel(f"{t.point_names[1]} (+y down, as the original viewer)")
        elif domain == "truck":
            draw_truck_world(ax, t)
            ax.set_ylabel(f"{t.point_names[1]} (m)")
        else:
            ax.set_ylabel(t.point_names[1])
        ax.scatter(pts[solved, 0], pts[solved, 1], s=16, color="tab:green", label="solved", zorder=3)
        ax.scatter(pts[~solved, 0], pts[~solved, 1], s=16, marker="x", color="tab:red", label="not solved",
                   zorder=3)
        ax.set_xlabel(t.point_names[0] + (" (m)" if domain == "truck" else ""))
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", borderaxespad=0)
        ax.set_title(f"{labels[name]} seed {t.seed}: {int(solved.sum())} of {len(solved)} test starts solved",
                     fontsize=9)
        fig.tight_layout()
        rep.figure(fig, f"{domain}-{name}-test-map",
                   f"Test starts of {labels[name]}'s median champion (seed {t.seed}, host {t.champion.host_id}): "
                   f"{int(solved.sum())} of {len(solved)} solved (filled) or not (cross)",
                   {"seed": t.seed, "points": int(len(solved)), "solved": int(solved.sum())})


def fig_training_points(rep, domain, experiments, episodes_of):
    """Figures 5.7, 5.8: the training points (start and goal) one level-0
    host of the champion solved in level 0's last generation: the tree's
    level-0 host that decides most of the champion's logged test steps
    (most_used_meta). Starts are circles, goals translucent squares; a
    hairline runs from each towards its partner, a third of the distance
    between them (the thesis: "relative to the length between the ball and
    target")."""
    from matplotlib.collections import LineCollection
    num = NUMBERS.get(domain, {}).get("training_points", "Figures 5.7, 5.8")
    for prefer in ("Layered", "pinball-alternate-goal"):
        t = best_hierarchical({k: v for k, v in experiments.items() if prefer in (v[0].style, k)}, prefer)
        # Only points with a goal (pinball's exit, the corridor's): a truck
        # point is a pose (x, y, theta_c, theta_s), with nothing to pair.
        if t is None or len(t.point_names) < 4 or t.point_names[2] not in ("exit_x", "gx"):
            continue
        host = most_used_meta(t, episodes_of(t))
        try:
            pts = t.training_points_solved(host)
        except Missing as m:
            rep.lack(f"{num} ({t.run_name}): {m.record}")
            continue
        fig, ax = plt.subplots(figsize=(5.5, 5.5))
        if domain == "pinball":
            draw_maze(ax, t)
        start, goal = pts[:, 0:2], pts[:, 2:4]
        third = (goal - start) / 3
        hair = LineCollection([[a, a + d] for a, d in zip(start, third)] + [[b, b - d] for b, d in zip(goal, third)],
                              colors="k", linewidths=0.4, gid="decor")
        ax.add_collection(hair)
        # Each start joined to its goal, faintly: the hairlines alone hang
        # unconnected in a crowd of points.
        pairs = LineCollection([[a, b] for a, b in zip(start, goal)], colors="0.6", linewidths=0.3,
                               alpha=0.5, linestyles=":", gid="decor")
        ax.add_collection(pairs)
        starts = ax.scatter(start[:, 0], start[:, 1], s=20, facecolors="none", edgecolors="k", label="start")
        goals = ax.scatter(goal[:, 0], goal[:, 1], s=30, marker="s", color="tab:blue", alpha=0.3, label="goal")
        ax.legend(fontsize="small")
        ax.set_xlabel(t.point_names[0])
        ax.set_ylabel(t.point_names[1])
        hid = int(t.levels[0].host_ids[host])
        ax.set_title(f"{t.run_name} seed {t.seed}: level-0 host {hid}, {len(pts)} points solved", fontsize=9)
        segments = hair.get_segments()
        rep.figure(fig, f"{domain}-{t.run_name}-training-points",
                   f"{num}: training points (start: circle, goal: square) solved in level 0's last generation by "
                   f"level-0 host {hid}, the champion's most used meta action, with hairlines a third of the "
                   "way to the partner",
                   {"points": int(len(pts)), "host": hid, "host_index": int(host), "seed": t.seed,
                    "starts": int(len(starts.get_offsets())), "goals": int(len(goals.get_offsets())),
                    "hairlines": len(segments),
                    "hairline_over_distance": [float(np.linalg.norm(sg[1] - sg[0]) / np.linalg.norm(g - a))
                                               for sg, a, g in zip(segments, start, goal) if np.any(g != a)]})


def fig_snapshot(rep, domain, t, episodes, name, caption, at):
    """Figure 5.21: where every test episode's truck is at step `at` (the
    final state for episodes that ended sooner), as pins: the head at the
    semi's rear, the line to the hitch."""
    walls, semi = sbbruns.truck_world(t.world_text)
    pos = np.array([e.raw[min(at, len(e.raw) - 1)] for e in episodes])
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_truck_world(ax, t)
    for x, y, _, ts in pos:
        ax.plot([x, x + semi * math.cos(ts)], [y, y + semi * math.sin(ts)], color="0.4", lw=0.5, gid="decor")
    ax.scatter(pos[:, 0], pos[:, 1], s=6, color="k")
    ax.set_xlabel(t.raw_state_names[0])
    ax.set_ylabel(t.raw_state_names[1])
    ax.set_title(f"{t.run_name} seed {t.seed}: t = {at}, {len(pos)} test episodes")
    rep.figure(fig, name, caption, {"episodes": len(pos), "t": at, "seed": t.seed})

# ---------------------------------------------------------------- symmetry (Table 5.3)


def symmetry(t, episodes, pair_tol, tol, fraction):
    """Whether a truck champion behaves symmetrically (docs/analyses.md):
    every test start s = (x, y, theta_s) with y > 0 is paired with the test
    start s' nearest to its mirror image (x, -y, -theta_s), if that is within
    `pair_tol` in the scaled distance sqrt(((dx)^2 + (dy)^2) / 100^2 +
    (dtheta / pi)^2); a pair is mirrored when both are solved and the mean
    distance between s's positions and the mirrored positions of s', step by
    step over the shorter episode, is at most `tol` metres. The champion is
    symmetric when at least `fraction` of the pairs with a solved start are
    mirrored."""
    by_point = {e.point_id: e for e in episodes}
    pts = {e.point_id: e.raw[0] for e in episodes}
    north = [k for k, p in pts.items() if p[1] > 0]
    south = [k for k, p in pts.items() if p[1] <= 0]
    if not north or not south:
        return None
    S = np.array([pts[k] for k in south])
    pairs, mirrored, attempted = 0, 0, 0
    used = set()
    for k in north:
        p = pts[k]
        d = np.sqrt(((S[:, 0] - p[0]) ** 2 + (S[:, 1] + p[1]) ** 2) / 100.0 ** 2 +
                    (np.angle(np.exp(1j * (S[:, 3] + p[3]))) / math.pi) ** 2)
        j = int(np.argmin(d))
        if d[j] > pair_tol or south[j] in used:
            continue
        used.add(south[j])
        pairs += 1
        a, b = by_point[k], by_point[south[j]]
        if not (a.solved or b.solved):
            continue
        attempted += 1
        if a.solved and b.solved:
            n = min(len(a.raw), len(b.raw))
            dist = np.hypot(a.raw[:n, 0] - b.raw[:n, 0], a.raw[:n, 1] + b.raw[:n, 1])
            if dist.mean() <= tol:
                mirrored += 1
    share = mirrored / attempted if attempted else 0.0
    # No pair with a solved start: nothing says either way (None), which is
    # not "asymmetric".
    return {"pairs": pairs, "pairs_with_a_solved_start": attempted, "mirrored": mirrored,
            "share": share, "symmetric": bool(share >= fraction) if attempted else None}


def table_symmetry(rep, domain, experiments, labels, episodes_of):
    num = NUMBERS.get(domain, {}).get("symmetry", "Table 5.3")
    a = rep.args
    rep.say(f"**{num}: trials whose champion behaves symmetrically** (pairs of mirrored test starts within "
            f"{a.symmetry_pair_tol} scaled distance; mirrored trajectories within {a.symmetry_tol} m on average; "
            f"symmetric when at least {a.symmetry_fraction:.0%} of the pairs with a solved start are; docs/analyses.md).")
    rep.say()
    rep.say("| experiment | trials | symmetric | seeds | undetermined (no pair with a solved start) |")
    rep.say("|---|---|---|---|---|")
    out = {}
    for name in sorted(experiments, key=lambda n: order_key(labels[n])):
        per = {}
        for t in experiments[name]:
            if not t.complete:
                continue
            eps = episodes_of(t)
            if len(eps) < len(t.champion.test_solved):
                rep.lack(f"{num} ({name} seed {t.seed}): {len(eps)} of {len(t.champion.test_solved)} test "
                         "episodes logged step by step: symmetry needs them all ([run] test_episodes = -1)")
                continue
            r = symmetry(t, eps, a.symmetry_pair_tol, a.symmetry_tol, a.symmetry_fraction)
            if r is not None:
                per[str(t.seed)] = r
        out[labels[name]] = per
        sym = [s for s, r in per.items() if r["symmetric"]]
        undetermined = [s for s, r in per.items() if r["symmetric"] is None]
        rep.say(f"| {labels[name]} | {len(per)} | {len(sym)} | {', '.join(sym) or '—'} | "
                f"{', '.join(undetermined) or '—'} |")
    rep.say()
    rep.results["symmetry"][domain] = out

# ---------------------------------------------------------------- baselines


def baseline_curves(rep, domain, experiments, labels, panels, number, xlabel, name, smooth=True):
    """Median over trials of a baseline's training curve, one line per
    experiment and one panel per series of `panels` [(series, title)]
    (Figures 5.15, A.2). With `smooth`, a running mean over 1/20 of the run
    (Sarsa's per-episode returns: over 1/200 they stay noise); tree GP's
    per-generation curves are drawn as they are. The plotted values are in
    figures.json (`plotted`), the unsmoothed medians in results.json
    (`baseline_curves`)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4), squeeze=False)
    data = {}
    for n in sorted(experiments, key=lambda n: labels[n]):
        try:
            curves = [t.baseline_curve() for t in experiments[n] if t.complete]
        except Missing as m:
            rep.lack(f"{number} ({domain}/{n}): {m.record}")
            continue
        if not curves:
            continue
        have = [s for s, _ in panels if s in curves[0][1]]
        if not have:
            rep.lack(f"{number} ({domain}/{n}): the training curve has none of the series "
                     f"{', '.join(s for s, _ in panels)}")
            continue
        d = {"trials": len(curves), "series": have[0], "panels": {}}
        for ax, (key, title) in zip(axes[0], panels):
            if key not in curves[0][1]:
                rep.lack(f"{number} ({domain}/{n}): no series {key} in the training curve")
                continue
            length = min(len(c[1][key]) for c in curves)
            med = np.median(np.array([c[1][key][:length] for c in curves], dtype=float), axis=0)
            w = max(1, length // 20) if smooth else 1
            shown = np.convolve(med, np.ones(w) / w, mode="valid") if w > 1 else med
            x = curves[0][0][w - 1:length]
            ax.plot(x, shown, label=f"{labels[n]} ({len(curves)} trials)")
            d["panels"][key] = {"length": int(length), "window": w, "final_median": float(med[-1]),
                                "first_median": float(med[0]), "median": [float(v) for v in med],
                                "x": [float(v) for v in x], "plotted": [float(v) for v in shown]}
            if key == have[0]:
                d.update(length=int(length), window=w, final_median=float(med[-1]))
        data[labels[n]] = d
    if not data:
        plt.close(fig)
        return
    for ax, (key, title) in zip(axes[0], panels):
        ax.set_xlabel(xlabel)
        ax.set_ylabel(f"median over trials of {key}")
        ax.set_title(title)
        ax.legend(fontsize="small")
    fig.tight_layout()
    rep.results.setdefault("baseline_curves", {}).setdefault(domain, {})[name] = {
        k: {s: {kk: p[kk] for kk in ("length", "median", "first_median", "final_median")}
            for s, p in v["panels"].items()} for k, v in data.items()}
    how = ("running mean over 1/20 of the run" if smooth else "per generation, unsmoothed")
    titles = "; ".join(f"({chr(97 + i)}) {t}" for i, (_, t) in enumerate(panels))
    rep.figure(fig, f"{domain}-{name}", f"{number}: median training curve over trials ({how})"
               + (f": {titles}" if len(panels) > 1 else ""), data)


def fig_failures(rep, domain, t, episodes, number):
    """Figure 5.14 (a): where the unsolved test episodes end, by end reason."""
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_truck_world(ax, t)
    counts = {}
    for i, reason in enumerate(sorted({e.reason for e in episodes if not e.solved})):
        pos = np.array([e.raw[-1] for e in episodes if not e.solved and e.reason == reason])
        ax.scatter(pos[:, 0], pos[:, 1], s=8, marker=MARKERS[i % len(MARKERS)], label=f"{reason} ({len(pos)})")
        counts[reason] = int(len(pos))
    ax.legend(fontsize="small")
    ax.set_xlabel(t.raw_state_names[0])
    ax.set_ylabel(t.raw_state_names[1])
    ax.set_title(f"{t.run_name} seed {t.seed}: where unsolved test episodes end")
    rep.figure(fig, f"{domain}-{t.run_name}-failures", f"{number} (a): final positions of the unsolved test "
               f"episodes of {t.run_name} seed {t.seed}, by end reason ({len(episodes)} test episodes logged)",
               {"reasons": counts, "seed": t.seed, "episodes": len(episodes)})


def baselines(rep, domain, experiments, labels, episodes_of):
    """Figures 5.14, 5.15 (Sarsa) and A.1, A.2 (tree GP); the baselines'
    champion counts are in the generalisation figure and tables already."""
    sarsa = {n: ts for n, ts in experiments.items() if ts[0].learner == "sarsa"}
    tgp = {n: ts for n, ts in experiments.items() if ts[0].learner == "treegp"}
    nums = NUMBERS.get(domain, {})
    if not sarsa:
        rep.lack(f"{domain}: no SARSA trials: SARSA is absent from the generalisation figure"
                 + (f" and {nums['sarsa_behaviour']}, {nums['sarsa_curve']} are not drawn" if "sarsa_curve" in nums else ""))
    else:
        baseline_curves(rep, domain, sarsa, labels, [("return", "training return per episode")],
                        nums.get("sarsa_curve", "SARSA training curve"), "training episode", "sarsa-curve")
        if domain == "truck":
            for n, ts in sarsa.items():
                done = sorted((t for t in ts if t.complete), key=lambda t: int(t.champion.test_solved.sum()))
                if not done:
                    continue
                t = done[len(done) // 2]  # a typical policy: the median trial
                eps = episodes_of(t)
                if not eps:
                    rep.lack(f"{nums['sarsa_behaviour']} ({n} seed {t.seed}): no test episodes logged step by step "
                             "([run] test_episodes = 0; -1 logs them all, docs/baselines.md)")
                    continue
                fig_failures(rep, domain, t, eps, nums["sarsa_behaviour"])
                fig_snapshot(rep, domain, t, eps, f"{domain}-{n}-snapshot",
                             f"{nums['sarsa_behaviour']} (b): {labels[n]} seed {t.seed} (the median trial), every "
                             "logged test episode at t = 100", 100)
    if domain == "truck" and not tgp:
        rep.lack("truck: no tree-GP trials: Figures A.1 and A.2 are not drawn")
    if tgp:
        rescored = rep.results.get("rescored", {})
        for n, ts in tgp.items():
            moved = [t for t in ts if t.path in rescored]
            if moved:
                rep.say(f"{labels[n]}: {len(moved)} champion(s) scored on the test starts of the thesis world "
                        f"({THESIS_WORLD['truck']}, A.0.2), played without the wall by `sbb evaluate --points` "
                        f"(own test set: {', '.join(str(rescored[t.path]['own_test_solved']) for t in moved)}; "
                        f"the thesis world's: {', '.join(str(rescored[t.path]['thesis_test_solved']) for t in moved)}).")
                rep.say()
        cats = {labels[n]: [int(t.champion.test_solved.sum()) for t in ts if t.complete] for n, ts in tgp.items()}
        order = sorted(cats, key=lambda k: ("no wall" not in k, k))
        fig, ax = plt.subplots(figsize=(1.1 * len(order) + 2.5, 4))
        violins(ax, [(k, cats[k]) for k in order])
        ax.set_ylabel("test points solved")
        ax.set_title(f"{domain}: tree GP champions")
        fig.tight_layout()
        rep.figure(fig, f"{domain}-treegp", f"{nums.get('treegp_generalisation', 'Tree GP')}: test points solved "
                   "by each trial's champion per ADF count", {"categories": order, "trials": [len(cats[k]) for k in order]})
        # Figure A.2's caption reads as the best-of-generation adjusted
        # fitness, median over trials; the population's median beside it.
        baseline_curves(rep, domain, tgp, labels,
                        [("best_adjusted", "best-of-generation adjusted fitness (Figure A.2)"),
                         ("median_adjusted", "the population's median adjusted fitness")],
                        nums.get("treegp_curve", "Tree GP training curve"), "generation", "treegp-curve",
                        smooth=False)


# ---------------------------------------------------------------- claims


def claims(rep):
    """Every ordering and p-value Chapter 5 states, beside what the batches
    give: holds / does not hold / not measurable (missing data)."""
    out = rep.results["claims"]
    tests = rep.results["tests"]

    def find(rows, a, b):
        for r in rows:
            if (r["a"], r["b"]) == (a, b):
                return r, 1
            if (r["a"], r["b"]) == (b, a):
                return r, -1
        return None, 0

    def judge(rows, a, b, direction, thesis_p):
        """(holds, measured) of one ordering against Mann-Whitney rows, or
        (None, None). "A > B" with the thesis's p < ALPHA holds when the
        medians are so ordered and the test is significant; with the
        thesis's p >= ALPHA (a direction the thesis did not find
        significant, Table 5.2's p = 0.053) on the direction alone, the p
        beside it; "A = B" when p >= ALPHA."""
        r, sign = find(rows, a, b)
        if r is None:
            return None, None
        ma, mb = (r["median_a"], r["median_b"]) if sign > 0 else (r["median_b"], r["median_a"])
        sig = r["p"] < ALPHA
        if direction == "=":
            holds = not sig
        else:
            dir_ok = ma > mb if direction == ">" else ma < mb
            want_sig = thesis_p is None or thesis_p < ALPHA
            holds = dir_ok and (sig or not want_sig)
        return bool(holds), f"medians {ma:g} vs {mb:g}, p = {r['p']:.4g} (n = {r['n_a']}, {r['n_b']})"

    def pair(domain, source, a, b, direction, thesis_p=None):
        text = f"{a} {'vs' if direction == '=' else direction} {b}" + \
            (f" (p = {thesis_p:g}{': the direction' if direction != '=' and thesis_p >= ALPHA else ''})"
             if thesis_p is not None else "")
        holds, measured = judge(tests.get(domain, []), a, b, direction, thesis_p)
        out.append({"domain": domain, "source": source, "claim": text, "measured": measured, "holds": holds})

    def median_of(domain, label, level=None):
        for k, e in rep.results["experiments"].items():
            if e["domain"] == domain and e["label"] == label:
                lv = str(level) if level is not None else max(e["levels"], default=None)
                s = e["levels"].get(lv, {}).get("champion_test_solved", {}) if lv is not None else {}
                return s if s.get("trials") else None
        return None

    def value(domain, source, text, label, target, tol, level=None, key="median"):
        s = median_of(domain, label, level)
        if s is None:
            out.append({"domain": domain, "source": source, "claim": text, "measured": None, "holds": None})
            return
        out.append({"domain": domain, "source": source, "claim": text,
                    "measured": f"{key} {s[key]:g} (n = {s['trials']})", "holds": bool(abs(s[key] - target) <= tol)})

    # Pinball, 5.2.2 and Table 5.1 (500 test points; values within 5% of the set).
    value("pinball", "5.2.2", "Monolithic median ~ 450 of 500 solved (50 unsolved)", "Monolithic", 450, 25)
    pair("pinball", "5.2.2", "Incremental", "Monolithic", ">")
    table51 = [("Modular", "Monolithic", "=", 0.1228), ("Modular", "Incremental", "<", 1.286e-10),
               ("Modular", "Modular (meta)", ">", 0.0001803), ("Layered", "Monolithic", ">", 2.903e-06),
               ("Layered", "Incremental", "=", 0.079), ("Layered", "Modular", ">", 7.199e-08),
               ("Layered", "Layered (meta)", ">", 2.097e-08), ("Incremental", "SARSA", ">", 2.2e-16),
               ("Layered", "SARSA", ">", 1.56e-13)]
    for a, b, d, p in table51:
        pair("pinball", "Table 5.1", a, b, d, p)
    value("pinball", "5.2.3", "Layered level-0 champion ~ 70% of 500 (350)", "Layered", 350, 25, level=0)
    # Truck, 5.3.2, Table 5.2, 5.3.3 (1000 test points).
    value("truck", "5.3.2", "Monolithic median ~ 340 of 1000", "Monolithic", 340, 50)
    pair("truck", "5.3.2", "Incremental", "Monolithic", "<")
    value("truck", "5.3.2", "Modular level-0 champion median ~ 180", "Modular", 180, 50, level=0)
    for a, b, d, p in [("Modular", "Monolithic", ">", 0.001404), ("Modular", "Incremental", ">", 3.225e-05),
                       ("Modular", "Modular (meta)", ">", 0.003827), ("Layered", "Monolithic", ">", 0.0001194),
                       ("Layered", "Incremental", ">", 2.313e-06), ("Layered", "Modular", ">", 0.05277),
                       ("Layered", "Layered (meta)", ">", 0.0009439)]:
        pair("truck", "Table 5.2", a, b, d, p)
    for key, target in (("q1", 9.0), ("median", 16.5), ("q3", 30.0)):
        value("truck", "5.3.3", f"SARSA test solved {key} = {target:g}", "SARSA", target, 10, key=key)
    # Table 5.3: hierarchical styles more often symmetric than single-level ones.
    sym = rep.results["symmetry"].get("truck", {})
    if all(k in sym and sym[k] for k in ("Monolithic", "Incremental", "Modular", "Layered")):
        share = {k: sum(bool(r["symmetric"]) for r in v.values()) / len(v) for k, v in sym.items() if v}
        holds = min(share["Modular"], share["Layered"]) > max(share["Monolithic"], share["Incremental"])
        out.append({"domain": "truck", "source": "Table 5.3", "claim": "Modular (28/60) and Layered (19/60) are more "
                    "often symmetric than Monolithic (2/60) and Incremental (3/60)",
                    "measured": ", ".join(f"{k} {v:.0%}" for k, v in share.items()), "holds": bool(holds)})
    else:
        out.append({"domain": "truck", "source": "Table 5.3", "claim": "Modular and Layered more often symmetric "
                    "than Monolithic and Incremental", "measured": None, "holds": None})
    # Figure 5.19: Layered ends above Incremental in training fitness.
    for domain, source in (("pinball", "Figure 5.12"), ("truck", "Figure 5.19")):
        c = rep.results.get("curves", {}).get(domain, {})
        text = "Layered's final median max host fitness is above Incremental's" if domain == "truck" else \
            "Incremental and Layered learn at similar rates (final medians within 10%)"
        if "Incremental" in c and "Layered" in c:
            li, ll = c["Incremental"]["median"][-1], c["Layered"]["median"][-1]
            holds = ll > li if domain == "truck" else abs(ll - li) <= 0.1 * max(abs(li), abs(ll), 1e-12)
            out.append({"domain": domain, "source": source, "claim": text,
                        "measured": f"Incremental {li:.4g}, Layered {ll:.4g}", "holds": bool(holds)})
        else:
            out.append({"domain": domain, "source": source, "claim": text, "measured": None, "holds": None})

    def entry(domain, label, level, which="champion_test_solved"):
        for e in rep.results["experiments"].values():
            if e["domain"] == domain and e["label"] == label:
                lv = str(level) if level is not None else max(e["levels"], default=None)
                st = e["levels"].get(lv, {}).get(which) if lv is not None else None
                return st if st and st.get("trials") else None
        return None

    def record(domain, source, text, measured, holds):
        out.append({"domain": domain, "source": source, "claim": text, "measured": measured,
                    "holds": None if holds is None else bool(holds)})

    def iqr(st):
        return st["q3"] - st["q1"]

    # Consistency (spread) claims: interquartile ranges of champion counts.
    for domain, source, wide, narrow in (("pinball", "5.2.2", ["SARSA"], ["Monolithic", "Incremental", "Modular", "Layered"]),
                                         ("pinball", "5.2.2", ["Modular"], ["Monolithic", "Incremental"])):
        sts = {k: entry(domain, k, None) for k in wide + narrow}
        text = f"{' and '.join(wide)} less consistent (wider interquartile range) than {', '.join(narrow)}"
        if all(sts.values()):
            holds = min(iqr(sts[k]) for k in wide) > max(iqr(sts[k]) for k in narrow)
            record(domain, source, text, ", ".join(f"{k} IQR {iqr(v):g}" for k, v in sts.items()), holds)
        else:
            record(domain, source, text, None, None)
    # 5.2.3: population-wide level 0 near every test point; level-1 champion matches it.
    pop0 = entry("pinball", "Layered", 0, "population_test_solved")
    champ1 = entry("pinball", "Layered", 1)
    record("pinball", "5.2.3", "Layered level-0 population solves nearly every test point (>= 95% of 500)",
           f"median {pop0['median']:g}" if pop0 else None, pop0["median"] >= 475 if pop0 else None)
    record("pinball", "5.2.3", "Layered level-1 champion generally matches level 0's population-wide count "
           "(medians within 10%) with a tighter spread",
           f"champion {champ1['median']:g} (IQR {iqr(champ1):g}), population {pop0['median']:g} (IQR {iqr(pop0):g})"
           if pop0 and champ1 else None,
           (abs(champ1["median"] - pop0["median"]) <= 0.1 * pop0["median"] and iqr(champ1) <= iqr(pop0))
           if pop0 and champ1 else None)
    # 5.2.6 / 5.3.4: complexity per level.
    per = rep.results.get("per_level", {})

    def med(domain, fig, key):
        v = per.get(domain, {}).get(fig, {}).get(key)
        return v["median"] if v and v["median"] is not None else None
    for domain, source in (("pinball", "5.2.6"), ("truck", "5.3.4")):
        single = [med(domain, "symbionts", k) for k in ("Monolithic", "Incremental")]
        multi = [med(domain, "symbionts", k) for k in ("Modular", "Modular L0 tree", "Layered", "Layered L0 tree")]
        text = "single-level champions have more symbionts per host than each level of the hierarchical ones"
        if None not in single + multi:
            record(domain, source, text, f"medians single {single}, hierarchical {multi}", min(single) > max(multi))
        else:
            record(domain, source, text, None, None)
    inc, mono = med("pinball", "instructions", "Incremental"), med("pinball", "instructions", "Monolithic")
    lay0, mod0 = med("pinball", "instructions", "Layered L0 tree"), med("pinball", "instructions", "Modular L0 tree")
    record("pinball", "5.2.6", "goal diversity raises level-0 instructions per symbiont: Incremental > Monolithic "
           "and Layered L0 tree > Modular L0 tree", f"{inc}, {mono}; {lay0}, {mod0}" if None not in (inc, mono, lay0, mod0)
           else None, (inc > mono and lay0 > mod0) if None not in (inc, mono, lay0, mod0) else None)
    # 5.3.5: Modular solves ~40% more than Monolithic at similar efficiency; Modular faster than Layered.
    mo, mn = entry("truck", "Modular", None), entry("truck", "Monolithic", None)
    record("truck", "5.3.5", "Modular solves about 40% more test points than Monolithic (ratio of medians 1.2-1.6)",
           f"ratio {mo['median'] / mn['median']:.3g}" if mo and mn and mn["median"] else None,
           (1.2 <= mo["median"] / mn["median"] <= 1.6) if mo and mn and mn["median"] else None)
    sm, sl = med("truck", "steps", "Modular"), med("truck", "steps", "Layered")
    record("truck", "5.3.5", "spatiotemporal fitness throughout gives faster solutions: Modular's median steps "
           "below Layered's", f"Modular {sm}, Layered {sl}" if None not in (sm, sl) else None,
           sm < sl if None not in (sm, sl) else None)
    # Appendix A.
    tg = {e["label"]: e for e in rep.results["experiments"].values()
          if e["domain"] == "truck" and e["learner"] == "treegp"}
    meds = {k: entry("truck", k, None) for k in tg}
    meds = {k: v["median"] for k, v in meds.items() if v}
    adf = [f"{k}ADF" for k in range(5)]
    have = [k for k in adf if k in meds]
    a03 = ["0ADF/no wall"] + adf
    have03 = [k for k in a03 if k in meds]
    record("truck", "A.0.3", "tree-GP median champion solves more than 8 test points in every experiment "
           "(0ADF/no wall, 0-3ADF) but 4ADF, whose median is at most 8",
           ", ".join(f"{k} {meds[k]:g}" for k in have03) + (f" (missing: {', '.join(k for k in a03 if k not in meds)})"
                                                          if len(have03) < len(a03) else "") if have03 else None,
           (all(meds[k] > 8 for k in a03 if k != "4ADF") and meds["4ADF"] <= 8) if have03 == a03 else None)
    record("truck", "A.0.2", "each added ADF lowers the median champion (0ADF best)",
           ", ".join(f"{k} {meds[k]:g}" for k in have) if len(have) >= 2 else None,
           all(meds[a] > meds[b] for a, b in zip(have, have[1:])) if len(have) >= 2 else None)
    record("truck", "A.0.2", "without the wall, 0ADF solves more than with it",
           f"{meds.get('0ADF/no wall')} vs {meds.get('0ADF')}" if "0ADF/no wall" in meds and "0ADF" in meds else None,
           meds["0ADF/no wall"] > meds["0ADF"] if "0ADF/no wall" in meds and "0ADF" in meds else None)

    # Figure 5.15: "an extended period of improvement up to about 20000
    # episodes [of 50,000] before reaching a plateau": by 40 % of the run
    # the median return has made at least 90 % of its rise.
    for label, series in rep.results.get("baseline_curves", {}).get("truck", {}).get("sarsa-curve", {}).items():
        c = series.get("return")
        if not c:
            continue
        med = np.asarray(c["median"], dtype=float)
        w = max(1, len(med) // 20)
        sm = np.convolve(med, np.ones(w) / w, mode="valid")
        at = int(round(0.4 * len(med))) - w
        rise = sm[-1] - sm[0]
        share = (sm[max(at, 0)] - sm[0]) / rise if rise > 0 else None
        record("truck", "Figure 5.15", f"{label}: a plateau from about 20,000 of 50,000 episodes (40 % of the run): "
               "by then at least 90 % of the rise of the median return (running mean over 1/20 of the run)",
               f"{share:.0%} of the rise by episode {int(round(0.4 * len(med)))} of {len(med)}"
               if share is not None else f"no rise (first {sm[0]:.4g}, last {sm[-1]:.4g})",
               share >= 0.9 if share is not None else False)
    if "baseline_curves" not in rep.results or "sarsa-curve" not in rep.results["baseline_curves"].get("truck", {}):
        record("truck", "Figure 5.15", "SARSA: a plateau from about 20,000 of 50,000 episodes", None, None)
    # 5.3.5: Modular's efficiency near Monolithic's; Incremental the widest spread.
    steps = per.get("truck", {}).get("steps", {})
    if steps.get("Modular", {}).get("values") and steps.get("Monolithic", {}).get("values"):
        _, pv, _ = mann_whitney(steps["Modular"]["values"], steps["Monolithic"]["values"])
        record("truck", "5.3.5", "Modular achieves similar efficiency to Monolithic: median steps of solved test "
               "episodes not significantly different", f"medians {steps['Modular']['median']:g} vs "
               f"{steps['Monolithic']['median']:g}, p = {pv:.4g}", pv >= ALPHA)
    else:
        record("truck", "5.3.5", "Modular achieves similar efficiency to Monolithic", None, None)
    tops = {k: v["values"] for k, v in steps.items() if k in sbbruns.STYLES and len(v["values"]) >= 2}
    if "Incremental" in tops and len(tops) == 4:
        var = {k: float(np.var(v, ddof=1)) for k, v in tops.items()}
        record("truck", "5.3.5", "Incremental has the greatest variance of the champions' median steps",
               ", ".join(f"{k} {v:.4g}" for k, v in var.items()), max(var, key=var.get) == "Incremental")
    else:
        record("truck", "5.3.5", "Incremental has the greatest variance of the champions' median steps", None, None)

    # The curves at the level switch (Figures 5.12, 5.19): the median curve
    # at the last generation before the switch against the next tenth of
    # the phase after it, as a share of the curve's whole range.
    def at_switch(c):
        if not c.get("switches"):
            return None
        s = c["switches"][0]
        med = np.asarray(c["median"], dtype=float)
        k = max(1, (len(med) - s) // 10)
        before, after = med[s - 1], med[s:s + k]
        scale = max(float(np.ptp(med)), 1e-12)
        return {"before": before, "dip": (before - after.min()) / scale, "jump": (after.max() - before) / scale}
    pc = rep.results.get("curves", {}).get("pinball", {})
    li, ll = (at_switch(pc[k]) if k in pc else None for k in ("Incremental", "Layered"))
    record("pinball", "Figure 5.12", "at the switch to the global goal (generation 105) Layered's fitness dips more "
           "than Incremental's (the median curve's fall over the next tenth of the phase, as a share of its range)",
           f"Layered {ll['dip']:.3g}, Incremental {li['dip']:.3g}" if li and ll else None,
           ll["dip"] > li["dip"] if li and ll else None)
    lt = at_switch(rep.results.get("curves", {}).get("truck", {}).get("Layered", {}))
    record("truck", "Figure 5.19", "at the new level (generation 1000) Layered's fitness jumps without a significant "
           "dip (over the next tenth of the phase, as shares of the median curve's range: a rise above 5 %, "
           "no fall above 5 %)",
           f"rise {lt['jump']:.3g}, fall {lt['dip']:.3g}" if lt else None,
           (lt["jump"] > 0.05 and lt["dip"] <= 0.05) if lt else None)
    # 5.2.6: "typically 5-10 symbiont programs per host and 7-17 instructions per symbiont".
    for fig, lo, hi, what in (("symbionts", 5, 10, "symbionts per host"),
                              ("instructions", 7, 17, "instructions per symbiont")):
        vals = [v for c in per.get("pinball", {}).get(fig, {}).values() for v in c["values"]]
        m = float(np.median(vals)) if vals else None
        record("pinball", "5.2.6", f"typically {lo}-{hi} {what} (median over every host of every champion's tree)",
               f"median {m:g} of {len(vals)} hosts" if vals else None, lo <= m <= hi if vals else None)
    # 5.4: Layered (meta) the lowest category of Figure 5.1 (SBB's; SARSA is the baseline).
    pcats = {k: v for k, v in rep.results.get("categories", {}).get("pinball", {}).items() if "SARSA" not in k}
    record("pinball", "5.4", "Layered (meta) is the lowest of Figure 5.1's SBB categories (a worst-case starting point)",
           ", ".join(f"{k} {v['median']:g}" for k, v in sorted(pcats.items(), key=lambda kv: kv[1]["median"]))
           if "Layered (meta)" in pcats else None,
           all(pcats["Layered (meta)"]["median"] < v["median"] for k, v in pcats.items() if k != "Layered (meta)")
           if "Layered (meta)" in pcats and len(pcats) > 1 else None)
    # Figure A.2 / A.0.3: more ADFs learn more slowly (the rise of the median
    # best-of-generation adjusted fitness from generation 0 to the last).
    tc = rep.results.get("baseline_curves", {}).get("truck", {}).get("treegp-curve", {})
    rises = {k: v["best_adjusted"]["final_median"] - v["best_adjusted"]["first_median"]
             for k, v in tc.items() if k in adf and "best_adjusted" in v}
    order_r = [k for k in adf if k in rises]
    record("truck", "Figure A.2", "each added ADF learns more slowly: a smaller rise of the median best-of-generation "
           "adjusted fitness", ", ".join(f"{k} {rises[k]:.3g}" for k in order_r) if len(order_r) >= 2 else None,
           all(rises[a] > rises[b] for a, b in zip(order_r, order_r[1:])) if len(order_r) >= 2 else None)
    # 5.2.8: the orderings of Table 5.1 among the SBB styles on the alternate world.
    alt = rep.results.get("families", {}).get("pinball/alternate-world")
    sbb_pairs = [(a, b, d, p) for a, b, d, p in table51 if "SARSA" not in (a, b)]
    if alt:
        verdicts = [(f"{a} {d} {b}",) + judge(alt["tests"], a, b, d, p) for a, b, d, p in sbb_pairs]
        known = [v for v in verdicts if v[1] is not None]
        record("pinball", "5.2.8", "on the alternate world (pinball_simple.maze) the orderings of Table 5.1 among the "
               "SBB styles hold (each by the rule above)",
               f"{sum(v[1] for v in known)} of {len(known)} hold"
               + (f"; not: {', '.join(v[0] for v in known if not v[1])}" if not all(v[1] for v in known) else "")
               + (f"; not measurable: {', '.join(v[0] for v in verdicts if v[1] is None)}"
                  if len(known) < len(verdicts) else "") if known else None,
               all(v[1] for v in known) if len(known) == len(verdicts) else None)
    else:
        record("pinball", "5.2.8", "on the alternate world the orderings of Table 5.1 among the SBB styles hold",
               None, None)

    rep.say("| domain | source | claim | measured | verdict |")
    rep.say("|---|---|---|---|---|")
    for c in out:
        verdict = {True: "holds", False: "does not hold", None: "not measurable (missing data)"}[c["holds"]]
        rep.say(f"| {c['domain']} | {c['source']} | {c['claim']} | {c['measured'] or '—'} | {verdict} |")
    rep.say()

# ---------------------------------------------------------------- main


def domain_section(rep, domain, experiments):
    labels = labels_of(experiments)
    rep.say(f"## {domain}")
    rep.say()
    have = sorted((labels[n] for n in experiments), key=order_key)
    rep.say("Experiments: " + ", ".join(f"{labels[n]} ({len(ts)} trials: seeds "
                                        f"{', '.join(str(t.seed) for t in ts)})" for n, ts in experiments.items()))
    rep.say()
    for e in EXPECTED.get(domain, []):
        if e not in have:
            rep.lack(f"{domain}: no {e} experiment in the batches (the thesis's figures and tables lack it)")
    # A trial's test episodes can be large (truck: up to 600k steps), so
    # only the last few read are kept.
    episode_cache = {}

    def episodes_of(t):
        if t.path not in episode_cache:
            if len(episode_cache) >= 3:
                episode_cache.pop(next(iter(episode_cache)))
            episode_cache[t.path] = t.test_episodes()
        return episode_cache[t.path]

    test_size = max((len(t.champion.test_solved) for ts in experiments.values() for t in ts if t.complete), default=0)
    rep.say("### Generalisation")
    rep.say()
    cats, cat_level = generalisation(rep, domain, experiments, labels)
    rep.results.setdefault("categories", {})[domain] = {
        k: {"level": cat_level[k], "by_seed": {str(s): v for s, v in sorted(cats[k].items())},
            "median": float(np.median(list(cats[k].values())))} for k in cats}
    table_counts(rep, domain, experiments, labels)
    fig_generalisation(rep, domain, cats, cat_level, test_size)
    mwu_tables(rep, domain, cats)
    fig_layered_levels(rep, domain, experiments, labels)

    rep.say("### Complexity and efficiency")
    rep.say()
    tree_note = ("; 'L0 tree': the level-0 hosts of the champion's policy tree (its meta actions), "
                 "not level 0's own champion ('L0' in the other figures)")
    fig_per_level(rep, domain, "symbionts", experiments, labels, sizes_value(0), "symbionts per host",
                  "symbionts per host of each champion's policy tree (one value per host), per experiment and level"
                  + tree_note, "symbionts", LOWER_TREE)
    fig_per_level(rep, domain, "instructions", experiments, labels, sizes_value(1),
                  "effective instructions per symbiont",
                  "mean effective instructions (after intron removal) of the symbionts of each host of the "
                  "champion's policy tree" + tree_note, "instructions", LOWER_TREE)
    fig_per_level(rep, domain, "steps", experiments, labels, steps_value, "median steps of solved test episodes",
                  "median steps of each champion's solved test episodes (one value per trial); 'L0': level 0's "
                  "own champion, as in the generalisation figure", "steps")
    rep.say("### Training curves")
    rep.say()
    fig_curves(rep, domain, experiments, labels)

    t = best_hierarchical(experiments)
    rep.say("### One champion's policy and behaviour")
    rep.say()
    if t is None:
        rep.lack(f"{domain}: no complete multi-level SBB trial: no policy, trajectory or winning-bid figures")
    else:
        fig_policy(rep, domain, t)
        eps = episodes_of(t)
        if not eps:
            rep.lack(f"{domain}/{t.run_name} seed {t.seed}: no test episodes logged step by step")
        else:
            fig_trajectories(rep, domain, t, eps)
            if domain == "pinball" or domain == "corridor":
                fig_winning_bids(rep, domain, t, eps)
            if domain == "truck":
                fig_snapshot(rep, domain, t, eps, f"{domain}-snapshot",
                             f"{NUMBERS['truck']['snapshot']} (a): {t.run_name} seed {t.seed} (the best Layered champion), "
                             "every logged test episode at t = 100", 100)
    fig_training_points(rep, domain, experiments, episodes_of)
    fig_test_maps(rep, domain, experiments, labels)
    if domain == "truck":
        table_symmetry(rep, domain, {n: ts for n, ts in experiments.items() if ts[0].learner == "sbb"},
                       labels, episodes_of)
        sym = rep.results["symmetry"].get(domain, {})
        asym = [(lab, s) for lab, per in sym.items() for s, r in per.items() if r["symmetric"] is False]
        if asym:
            lab, s = asym[0]
            name = next(n for n in experiments if labels[n] == lab)
            tt = next(x for x in experiments[name] if str(x.seed) == s)
            fig_snapshot(rep, domain, tt, episodes_of(tt), f"{domain}-snapshot-asymmetric",
                         f"{NUMBERS['truck']['snapshot']} (b): an asymmetric champion ({lab} seed {s}) at t = 100", 100)
    baselines(rep, domain, experiments, labels, episodes_of)


# ---------------------------------------------------------------- families
# docs/reproduction.md, "Families": an experiment whose run name is
# TWIN--VARIANT (experiments/pinball/box2d/, alternate_world/, sensitivity/)
# is its twin with the family's keys changed. Families are kept out of the
# domain sections and the claims (their labels would collide with the
# twins'), and reported here beside their twins.

FAMILY_SEP = "--"


def is_family(t):
    return FAMILY_SEP in t.run_name


def top_counts(res):
    """The top level's champion_test_solved summary of an experiment's results."""
    if not res or not res["levels"]:
        return None
    s = res["levels"][max(res["levels"], key=int)]["champion_test_solved"]
    return s if s.get("trials") else None


def families_section(rep, grouped):
    """Per domain and variant: each family experiment beside its twin (the
    main experiment of the run name before '--'): champion test counts and a
    Mann-Whitney test against the twin; the family's own pairwise tests
    (the orderings, for the claims); a figure of each pair."""
    rep.say("## Families: the same experiments with one choice changed")
    rep.say()
    out = rep.results["families"] = {}
    if not grouped:
        rep.say("No family experiment in the batches (`experiments/reproduce.sh --families`; docs/reproduction.md).")
        rep.say()
        return
    rep.say("A family experiment (run name `TWIN--VARIANT`) is its twin's file with only the family's keys "
            "changed (docs/reproduction.md, \"Families\"); *p* is the two-sided Mann-Whitney test of its "
            "top-level champion counts against the twin's.")
    rep.say()
    for domain in sorted(grouped):
        variants = {}
        for name, ts in grouped[domain].items():
            variants.setdefault(name.split(FAMILY_SEP, 1)[1], {})[name] = ts
        for variant in sorted(variants):
            experiments = variants[variant]
            labels = labels_of(experiments)
            before = set(rep.results["experiments"])
            cats, cat_level = generalisation(rep, domain, experiments, labels)
            mine = {k: rep.results["experiments"].pop(k) for k in set(rep.results["experiments"]) - before}
            fam = out[f"{domain}/{variant}"] = {"domain": domain, "variant": variant, "experiments": mine,
                                               "tests": mwu_rows(cats), "twins": []}
            rep.say(f"### {domain}: {variant}")
            rep.say()
            rep.say("| experiment | twin | trials | champion test solved: median [Q1, Q3] | twin's trials | "
                    "twin's median [Q1, Q3] | p (against the twin) |")
            rep.say("|---|---|---|---|---|---|---|")
            pairs = []
            for name in sorted(experiments, key=lambda n: order_key(labels[n])):
                twin = name.split(FAMILY_SEP, 1)[0]
                s = top_counts(mine.get(f"{domain}/{name}"))
                ts = top_counts(rep.results["experiments"].get(f"{domain}/{twin}"))
                row = {"experiment": name, "twin": twin, "label": labels[name], "counts": s, "twin_counts": ts}
                if s and ts:
                    a = [s["by_seed"][k] for k in sorted(s["by_seed"], key=int)]
                    b = [ts["by_seed"][k] for k in sorted(ts["by_seed"], key=int)]
                    row["U"], row["p"], row["method"] = mann_whitney(a, b)
                    pairs.append((labels[name], a, b))
                fam["twins"].append(row)

                def cell(x):
                    return f"{x['median']:g} [{x['q1']:g}, {x['q3']:g}]" if x else "—"
                rep.say(f"| {name} | {twin} | {s['trials'] if s else 0} | {cell(s)} | {ts['trials'] if ts else 0} | "
                        f"{cell(ts)} | {fmt_p(row['p']) if 'p' in row else '—'} |")
                if not ts:
                    rep.lack(f"{domain}/{name}: its twin {twin} is not in the batches: nothing to put beside it")
            rep.say()
            if len(cats) > 1:
                rep.say("Within the family (every pair of its categories, as Tables 5.1 / 5.2):")
                rep.say()
                rep.say("| A | B | n | median A | median B | p |")
                rep.say("|---|---|---|---|---|---|")
                for r in fam["tests"]:
                    rep.say(f"| {r['a']} | {r['b']} | {r['n_a']}, {r['n_b']} | {r['median_a']:g} | "
                            f"{r['median_b']:g} | {fmt_p(r['p'])} |")
                rep.say()
            if pairs:
                fig, ax = plt.subplots(figsize=(1.6 * len(pairs) + 2.5, 4))
                violins(ax, [c for lab, a, b in pairs for c in ((f"{lab} (default)", b), (f"{lab} ({variant})", a))])
                ax.set_ylabel("test points solved")
                ax.set_title(f"{domain}: {variant} beside the default")
                fig.tight_layout()
                rep.figure(fig, f"{domain}-family-{variant}",
                           f"Family {variant} ({domain}): test points solved by each trial's champion, the default "
                           "experiment beside the family's",
                           {"pairs": [lab for lab, _, _ in pairs], "trials": [[len(b), len(a)] for _, a, b in pairs]})


# ---------------------------------------------------------------- the no-wall tree GP (A.0.2)


def rescore_nowall(rep, trials):
    """Appendix A.0.2 scores every experiment on the thesis world's 1,000
    test starts, the no-wall one too; a run on thesis_nowall.truck draws its
    own set there (the straight-line rule rejects no start without the
    wall), so its champion is played again here, with `sbb evaluate --points
    FILE.csv`, on the test starts of a thesis-world truck trial of the
    batches (same evaluation seed and size), and those counts replace its
    own. Without such a trial or without sbb, the run's own counts stay and
    the report says so."""
    nowall = [t for t in trials if t.domain == "truck" and t.learner == "treegp" and "nowall" in t.run_name
              and t.complete and t.champion is not None]
    if not nowall:
        return
    out = rep.results["rescored"] = {}
    try:
        with open(os.path.join(os.path.normpath(SHIPPED_WORLDS), THESIS_WORLD["truck"])) as fh:
            thesis_text = fh.read()
    except OSError:
        thesis_text = None

    def eval_key(t):
        ev = t.config.get("evaluation", {})
        return (ev.get("seed"), len(t.champion.test_solved))
    refs = {}
    for t in trials:
        if t.domain == "truck" and t.complete and t.test_points is not None and t.world_text == thesis_text:
            refs.setdefault(eval_key(t), t)
    sbb_ok = os.path.isfile(rep.args.sbb) and os.access(rep.args.sbb, os.X_OK)
    for t in nowall:
        ref = refs.get(eval_key(t))
        if ref is None or not sbb_ok:
            why = (f"no sbb program at {rep.args.sbb} (--sbb PATH)" if ref is not None else
                   f"no trial on {THESIS_WORLD['truck']} with the same evaluation seed and "
                   f"{len(t.champion.test_solved)} test starts in the batches")
            rep.missing.append(f"{t.path}: scored on its own world's test starts, not the thesis world's "
                               f"(A.0.2): {why}")
            continue
        dim = len(t.point_names)
        csv = os.path.join(rep.args.out, f"thesis-test-starts-{eval_key(t)[0]}-{eval_key(t)[1]}.csv")
        with open(csv, "w") as fh:
            fh.write(f"# the test starts of {ref.path} ({THESIS_WORLD['truck']})\n")
            fh.write("point," + ",".join(t.point_names) + "\n")
            for i, v in enumerate(ref.test_points[:, :dim]):
                fh.write(f"{i}," + ",".join(repr(float(x)) for x in v) + "\n")
        r = subprocess.run([rep.args.sbb, "evaluate", os.path.abspath(t.path), "--points", csv,
                            "--threads", str(rep.args.transfer_threads)], capture_output=True, text=True)
        if r.returncode != 0:
            rep.missing.append(f"{t.path}: sbb evaluate on the thesis world's test starts failed: "
                               f"{(r.stderr or r.stdout).strip()}")
            continue
        rows = [ln.split(",") for ln in r.stdout.splitlines() if ln and not ln.startswith("#")]
        head = rows[0]
        body = sorted((b for b in rows[1:] if len(b) == len(head) and b[0].isdigit()), key=lambda b: int(b[0]))
        col = {k: head.index(k) for k in ("point", "solved", "steps", "G")}
        own = int(t.champion.test_solved.sum())
        t.champion.test_point_id = np.array([int(b[col["point"]]) for b in body])
        t.champion.test_solved = np.array([b[col["solved"]] == "1" for b in body])
        t.champion.test_steps = np.array([int(b[col["steps"]]) for b in body])
        t.champion.test_G = np.array([float(b[col["G"]]) for b in body])
        t.test_points = ref.test_points
        out[t.path] = {"starts_from": ref.path, "own_test_solved": own,
                       "thesis_test_solved": int(t.champion.test_solved.sum()), "points": len(body)}


# ---------------------------------------------------------------- transfer
# Issue 11 section 3 (docs/analyses.md, "Transfer"): each SBB champion
# re-tested by `sbb evaluate --json` under the domain's other plants and on
# the project's other shipped worlds of its domain. Results are cached in
# REPORT_DIR/transfer/, one JSON per run file and target, keyed by the run
# file's content hash, the target (and the target world's hash) and the
# points, so that a rerun evaluates only what changed.

# The plants of each domain (physics/pinball/plant.cpp, physics/truck/truck_domain.cpp),
# the thesis's first.
PLANTS = {"pinball": ("box2d", "reference"), "truck": ("kinematic", "dynamic")}
# World files of each domain among the shipped ones (data/worlds/).
WORLD_SUFFIX = {"pinball": ".maze", "truck": ".truck"}
# The thesis's world per domain (Sections 4.1, 4.2).
THESIS_WORLD = {"pinball": "pinball_hard.maze", "truck": "thesis.truck"}
SHIPPED_WORLDS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "worlds")


def file_digest(path):
    import hashlib
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def shipped_worlds(domain):
    """{file name: path} of the shipped world files of `domain`."""
    suffix = WORLD_SUFFIX.get(domain)
    folder = os.path.normpath(SHIPPED_WORLDS)
    if suffix is None or not os.path.isdir(folder):
        return {}
    return {fn: os.path.join(folder, fn) for fn in sorted(os.listdir(folder)) if fn.endswith(suffix)}


def transfer_targets(t, worlds):
    """The targets a trial is re-tested on: [(kind, plant, world name, world
    path)]: each other plant on the run's own world, each other shipped world
    under the run's own plant."""
    out = [("plant", p, None, None) for p in PLANTS.get(t.domain, ()) if p != t.plant]
    for name, path in worlds.items():
        with open(path) as fh:
            if fh.read() != t.world_text:
                out.append(("world", None, name, path))
    return out


def transfer_evaluate(args, t, digest, plant, world_path, cache_dir):
    """`sbb evaluate RUN --json` under `plant` / on `world_path` (None: the
    run's own), on the run's test set or --transfer-points fresh points. The
    parsed JSON and whether it came from the cache; (None, error text) if
    sbb refused."""
    cmd = [args.sbb, "evaluate", os.path.abspath(t.path), "--json", "--threads", str(args.transfer_threads)]
    key = {"run_file_sha256": digest, "plant": plant, "world_sha256": None,
           "points": args.transfer_points, "seed": args.transfer_seed if args.transfer_points else None}
    if plant:
        cmd += ["--plant", plant]
    if world_path:
        cmd += ["--world", os.path.abspath(world_path)]
        key["world_sha256"] = file_digest(world_path)
    if args.transfer_points:
        cmd += ["--points", str(args.transfer_points), "--seed", str(args.transfer_seed)]
    slug = "-".join(x for x in (plant, os.path.basename(world_path) if world_path else None,
                                f"{args.transfer_points}pts-seed{args.transfer_seed}" if args.transfer_points
                                else "test") if x)
    cache = os.path.join(cache_dir, f"{os.path.splitext(os.path.basename(t.path))[0]}-{digest[:12]}-{slug}.json")
    if os.path.exists(cache):
        with open(cache) as fh:
            stored = json.load(fh)
        if stored.get("key") == key:
            return stored["result"], True
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return None, (r.stderr.strip() or r.stdout.strip() or f"exit code {r.returncode}")
    result = json.loads(r.stdout)
    with open(cache, "w") as fh:
        json.dump({"key": key, "command": cmd, "result": result}, fh, indent=1)
    return result, False


def transfer_how():
    return ("`/usr/bin/python3 experiments/scripts/report.py BATCH_DIR ... --out REPORT_DIR --transfer "
            "[--sbb PATH] [--transfer-points N]`")


def transfer_section(rep, grouped):
    """The transfer table per domain (report.md) and results.json's
    "transfer": per experiment, plant and world evolved on, and target, the
    champions' counts by seed."""
    args = rep.args
    rep.say("## Transfer between plants and worlds")
    rep.say()
    if not args.transfer:
        rep.results["transfer"] = {"made": False, "how": transfer_how()}
        rep.say("The transfer table was not made: it re-tests every champion with `sbb evaluate`, "
                f"which this report does only when asked: {transfer_how()} (docs/analyses.md, \"Transfer\").")
        rep.say()
        return
    if not (os.path.isfile(args.sbb) and os.access(args.sbb, os.X_OK)):
        rep.results["transfer"] = {"made": False, "how": transfer_how()}
        rep.lack(f"--transfer: no sbb program at {args.sbb}; build it or name it with --sbb PATH "
                 "(or the environment variable SBB)")
        return
    points = (f"{args.transfer_points} fresh valid starts per target (seed {args.transfer_seed})"
              if args.transfer_points else "each run's test set (starts not valid on another world skipped)")
    rep.results["transfer"] = {"made": True, "points": points, "sbb": args.sbb, "domains": {}}
    cache_dir = os.path.join(args.out, "transfer")
    os.makedirs(cache_dir, exist_ok=True)
    ran = cached = 0
    rep.say(f"Every complete SBB champion re-tested by `sbb evaluate --json` under the domain's other plant "
            f"and on every other shipped world of its domain, on {points}. *solved* is per trial "
            "(seed: solved/evaluated); *own* is the same champions on their own plant and world "
            + ("on the same fresh starts." if args.transfer_points else "(the stored test count)."))
    rep.say()
    for domain in sorted(grouped):
        experiments = {n: ts for n, ts in grouped[domain].items() if ts[0].learner == "sbb"}
        labels = labels_of(grouped[domain])
        worlds = shipped_worlds(domain)
        rows = {}
        for name, ts in experiments.items():
            for t in ts:
                if not t.complete or t.champion is None:
                    continue
                digest = file_digest(t.path)
                own_count = int(t.champion.test_solved.sum())
                own_total = len(t.champion.test_solved)
                if args.transfer_points:
                    res, err = transfer_evaluate(args, t, digest, None, None, cache_dir)
                    if res is None:
                        rep.lack(f"{t.path}: sbb evaluate on its own plant and world failed: {err}")
                        continue
                    own_count, own_total = res["solved"], res["evaluated"]
                for kind, plant, wname, wpath in transfer_targets(t, worlds):
                    res, info = transfer_evaluate(args, t, digest, plant, wpath, cache_dir)
                    if res is None:
                        rep.lack(f"{t.path}: transfer to {plant or wname} not evaluated: {info}")
                        continue
                    cached += bool(info)
                    ran += not info
                    key = (name, res["evolved_on"]["plant"], res["evolved_on"]["world"],
                           res["evaluated_on"]["plant"], res["evaluated_on"]["world"])
                    row = rows.setdefault(key, {
                        "experiment": f"{domain}/{name}", "label": labels[name], "kind": kind,
                        "evolved_on": res["evolved_on"], "tested_on": res["evaluated_on"],
                        "by_seed": {}, "evaluated": {}, "skipped": {}, "own_by_seed": {}, "own_evaluated": {}})
                    s = str(t.seed)
                    row["by_seed"][s] = res["solved"]
                    row["evaluated"][s] = res["evaluated"]
                    row["skipped"][s] = res["skipped"]
                    row["own_by_seed"][s] = own_count
                    row["own_evaluated"][s] = own_total
        out = []
        for key in sorted(rows, key=lambda k: (order_key(rows[k]["label"]), k)):
            row = rows[key]
            row["median"] = float(np.median(list(row["by_seed"].values())))
            row["own_median"] = float(np.median(list(row["own_by_seed"].values())))
            out.append(row)
        rep.results["transfer"]["domains"][domain] = out
        rep.say(f"### {domain}: transfer")
        rep.say()
        if not out:
            rep.lack(f"{domain}: no complete SBB champion to re-test for the transfer table")
            continue
        rep.say("| experiment | evolved on | tested on | solved (seed: solved/evaluated) | median | own median |")
        rep.say("|---|---|---|---|---|---|")
        for row in out:
            ev, te = row["evolved_on"], row["tested_on"]
            per = ", ".join(f"{s}: {row['by_seed'][s]}/{row['evaluated'][s]}"
                            + (f" ({row['skipped'][s]} skipped)" if row["skipped"][s] else "")
                            for s in sorted(row["by_seed"], key=int))
            rep.say(f"| {row['label']} | {ev['plant']}, {ev['world']} | {te['plant']}, {te['world']} | {per} "
                    f"| {row['median']:g} | {row['own_median']:g} |")
        rep.say()
        # The directions the issue names: each plant to the other, and the thesis's world to the others.
        for a in PLANTS.get(domain, ()):
            for b in PLANTS[domain]:
                if a != b and not any(r["evolved_on"]["plant"] == a and r["tested_on"]["plant"] == b for r in out):
                    rep.lack(f"{domain}: no champion evolved on the {a} plant to test on {b} "
                             f"(the batches hold no complete {a} trial)")
        thesis = THESIS_WORLD.get(domain)
        if thesis and not any(r["evolved_on"]["world"] == thesis and r["kind"] == "world" for r in out):
            rep.lack(f"{domain}: no champion evolved on the thesis's world {thesis} to test on the other shipped worlds")
    rep.results["transfer"]["evaluations"] = {"run": ran, "cached": cached}
    rep.say(f"Evaluations: {ran} run now, {cached} from the cache in `{cache_dir}`.")
    rep.say()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("batches", nargs="+", metavar="BATCH_DIR", help="folders of run files (sbb batch --dir)")
    p.add_argument("--out", required=True, metavar="REPORT_DIR", help="folder for report.md, figures, results.json")
    p.add_argument("--bootstrap", type=int, default=10000, help="bootstrap resamples for the medians' CIs")
    p.add_argument("--bootstrap-seed", type=int, default=20130901, help="seed of the bootstrap resampling")
    p.add_argument("--box-every", type=int, default=20, help="generations between box plots of training curves")
    p.add_argument("--max-points", type=int, default=4000, help="points drawn per winning-bid panel at most")
    p.add_argument("--symmetry-pair-tol", type=float, default=0.05,
                   help="Table 5.3: scaled distance within which a test start pairs with a mirror image")
    p.add_argument("--symmetry-tol", type=float, default=5.0,
                   help="Table 5.3: mean distance (m) within which paired trajectories count as mirrored")
    p.add_argument("--symmetry-fraction", type=float, default=0.5,
                   help="Table 5.3: share of pairs that must be mirrored for a symmetric champion")
    p.add_argument("--transfer", action="store_true",
                   help="make the transfer table: re-test every champion with `sbb evaluate` under the other "
                        "plant and on the other shipped worlds (cached in REPORT_DIR/transfer/)")
    p.add_argument("--sbb", default=os.environ.get("SBB", os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "bin", "sbb")),
                   help="the sbb program of --transfer (default: $SBB, else build/bin/sbb)")
    p.add_argument("--transfer-points", type=int, default=0, metavar="N",
                   help="--transfer on N fresh valid starts per target (sbb evaluate --points N) instead of "
                        "each run's test set; 0 = the test set")
    p.add_argument("--transfer-seed", type=int, default=1, help="seed of the fresh starts of --transfer-points")
    p.add_argument("--transfer-threads", type=int, default=0, help="threads per sbb evaluate, 0 = all cores")
    args = p.parse_args(argv)
    if args.transfer_points < 0:
        p.error("--transfer-points must be >= 0")
    # A batch folder that is not there is a mistake, not a report of nothing.
    absent = [b for b in args.batches if not os.path.isdir(b)]
    if absent:
        print(f"report.py: error: {', '.join(absent)}: no such folder (give the folders of the run "
              "files, sbb batch --dir)", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    rep = Report(args)
    trials = []
    rep.say("# Report: the thesis's analyses on these batches")
    rep.say()
    rep.say("Batches: " + ", ".join(f"`{b}`" for b in args.batches))
    rep.say()
    problems = []
    for b in args.batches:
        if not os.path.isdir(b):
            problems.append(f"{b}: not a folder")
            continue
        batch = sbbruns.load_batch(b)
        trials += batch.trials
        problems += batch.problems
        if not batch.trials:
            problems.append(f"{b}: holds no run file")
    for pr in problems:
        rep.lack(pr)
    rescore_nowall(rep, trials)
    grouped = group([t for t in trials if not is_family(t)], rep)
    for domain in sorted(grouped):
        domain_section(rep, domain, grouped[domain])
    families_section(rep, group([t for t in trials if is_family(t)], rep))
    transfer_section(rep, grouped)
    rep.say("## Claims of Chapter 5 against these batches")
    rep.say()
    rep.say(f"An ordering the thesis found significant holds when the medians are so ordered and the two-sided "
            f"Mann-Whitney test is significant at {ALPHA}; one it did not find significant (its p beside it) holds "
            f"on the direction alone; 'A vs B' (no significant difference) holds when p >= {ALPHA}; a value holds "
            "within the stated tolerance (docs/analyses.md, \"The claims table\"). Family experiments (run names "
            "TWIN--VARIANT) are not in these claims but 5.2.8's.")
    rep.say()
    claims(rep)
    rep.say("## Everything missing")
    rep.say()
    for m in rep.missing or ["nothing"]:
        rep.say(f"- {m}")
    with open(os.path.join(args.out, "report.md"), "w") as fh:
        fh.write("\n".join(rep.md) + "\n")
    with open(os.path.join(args.out, "results.json"), "w") as fh:
        json.dump(rep.results, fh, indent=1)
    with open(os.path.join(args.out, "figures.json"), "w") as fh:
        json.dump(rep.figures.manifest, fh, indent=1)
    print(f"report: {os.path.join(args.out, 'report.md')} ({len(trials)} run files, "
          f"{len(rep.figures.manifest)} figures, {len(rep.missing)} things missing)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

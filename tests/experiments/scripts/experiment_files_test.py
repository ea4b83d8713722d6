#!/usr/bin/python3
"""tests/experiments/scripts/experiment_files_test.py: the experiment files
of experiments/pinball/ and experiments/truck/ say what docs/reproduction.md
says they do.

    /usr/bin/python3 experiment_files_test.py --sbb build/bin/sbb --source .

- The thesis's pinball experiments run on the original's dynamics (plant
  "reference"), and the files whose figures read every test episode log
  them all (run.test_episodes = -1).
- Every family file (box2d/, alternate_world/, sensitivity/) is its twin,
  the main file whose run name is the part of its own before "--", with
  only run.name and the family's keys changed (parsed with tomllib, world
  paths resolved against each file's folder), and `sbb run --dry-run`
  accepts it.
"""

import argparse
import os
import subprocess
import sys
import tomllib
import unittest

SBB = None
SOURCE = None

# The keys a family may change, by folder; sensitivity files name theirs.
FAMILY_KEYS = {
    "pinball/box2d": {"domain.plant"},
    "pinball/alternate_world": {"domain.world"},
    "pinball/sensitivity": {"sarsa.episodes", "sarsa.points"},
    "truck/sensitivity": {"treegp.selection", "treegp.tournament_size", "treegp.jackknife_error",
                          "domain.spatiotemporal_theta_deg"},
}


def flat(d, prefix=""):
    """{dotted key: value}; arrays of tables by index (phase.0.generations)."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flat(v, key + "."))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, x in enumerate(v):
                out.update(flat(x, f"{key}.{i}."))
        else:
            out[key] = v
    return out


def load(path):
    with open(path, "rb") as fh:
        cfg = flat(tomllib.load(fh))
    if "domain.world" in cfg:  # relative to the file's folder (docs/configuration.md)
        cfg["domain.world"] = os.path.normpath(os.path.join(os.path.dirname(path), cfg["domain.world"]))
    return cfg


def experiments(domain, folder=""):
    d = os.path.join(SOURCE, "experiments", domain, folder)
    return sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".toml"))


class ExperimentFilesTest(unittest.TestCase):
    def test_pinball_runs_on_the_reference_plant(self):
        for path in experiments("pinball"):
            if os.path.basename(path) == "quick.toml":  # the README's demo, not a thesis experiment
                continue
            self.assertEqual(load(path).get("domain.plant"), "reference", path)

    def test_every_test_episode_where_a_figure_reads_them_all(self):
        # Table 5.3 and Figure 5.21 (truck SBB), Figure 5.14 (truck Sarsa), Figure 5.5 (pinball Layered).
        for rel in ("truck/monolithic", "truck/incremental", "truck/modular", "truck/layered", "truck/sarsa",
                    "pinball/layered"):
            self.assertEqual(load(os.path.join(SOURCE, "experiments", rel + ".toml")).get("run.test_episodes"), -1,
                             rel)

    def test_families_equal_their_twins_but_for_their_keys(self):
        seen = 0
        for folder, allowed in FAMILY_KEYS.items():
            domain, sub = folder.split("/")
            twins = {load(p)["run.name"]: p for p in experiments(domain)}
            for path in experiments(domain, sub):
                cfg = load(path)
                name = cfg["run.name"]
                self.assertIn("--", name, f"{path}: a family's run name is its twin's, '--', the variant")
                twin_name, variant = name.split("--", 1)
                self.assertTrue(variant, path)
                self.assertIn(twin_name, twins, f"{path}: no main file with run name {twin_name}")
                twin = load(twins[twin_name])
                changed = {k for k in set(cfg) | set(twin) if k != "run.name" and cfg.get(k) != twin.get(k)}
                self.assertTrue(changed, f"{path} equals {twins[twin_name]}")
                self.assertLessEqual(changed, allowed, f"{path} against {twins[twin_name]}")
                if sub == "box2d":
                    self.assertEqual((cfg["domain.plant"], twin["domain.plant"]), ("box2d", "reference"), path)
                if sub == "alternate_world":
                    self.assertEqual(os.path.basename(cfg["domain.world"]), "pinball_simple.maze", path)
                    self.assertEqual(os.path.basename(twin["domain.world"]), "pinball_hard.maze", path)
                seen += 1
        self.assertGreaterEqual(seen, 20)

    def test_sbb_accepts_every_family_file(self):
        for folder in FAMILY_KEYS:
            domain, sub = folder.split("/")
            for path in experiments(domain, sub):
                r = subprocess.run([SBB, "run", "-c", path, "--dry-run"], capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, f"{path}:\n{r.stdout}\n{r.stderr}")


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

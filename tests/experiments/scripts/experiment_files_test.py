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
                          "treegp.ephemeral_constant",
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


class ReproduceTest(unittest.TestCase):
    """experiments/reproduce.sh with a stand-in sbb that logs its arguments:
    what each batch gets at --scale pilot (the PILOT table, seeds 1-10; a
    family's own keys are not overridden), and --dry-run with the real sbb."""

    def run_script(self, sbb, *args):
        import tempfile
        import shutil
        out = tempfile.mkdtemp(prefix="reproduce_test_")
        self.addCleanup(shutil.rmtree, out, True)
        env = dict(os.environ, SBB=sbb)
        r = subprocess.run([os.path.join(SOURCE, "experiments", "reproduce.sh"), "--out", out, *args],
                           capture_output=True, text=True, env=env)
        return r, out

    def test_pilot_sizes_reach_every_batch(self):
        import shutil
        import tempfile
        tmp = tempfile.mkdtemp(prefix="fake_sbb_")
        log = os.path.join(tmp, "calls")
        fake = os.path.join(tmp, "sbb")
        with open(fake, "w") as fh:
            fh.write("#!/bin/bash\n"
                     "if [ \"$1\" = --help ]; then echo '  batch   run trials'; exit 0; fi\n"
                     f"printf '%s\\x1f' \"$@\" >> {log}; echo >> {log}\n")
        os.chmod(fake, 0o755)
        r, out = self.run_script(fake, "--scale", "pilot", "--families", "--dry-run")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        calls = {}
        with open(log) as fh:
            for line in fh:
                a = line.rstrip("\n").split("\x1f")[:-1]
                calls[os.path.relpath(a[a.index("--config") + 1], os.path.join(SOURCE, "experiments"))] = a
        # The pilot table's block, read here with the shell's quoting rules.
        with open(os.path.join(SOURCE, "experiments", "reproduce.sh")) as fh:
            text = fh.read()
        block = text[text.index("declare -A PILOT=("):]
        block = block[:block.index("\n)\n")]
        import re
        import shlex
        table = {k: shlex.split(v) for k, v in re.findall(r'^  \[([a-z_:0-9]+)\]="([^"]*)"$', block, re.M)}
        self.assertIn('pilot_seeds="1-10"', text)
        for path, a in calls.items():
            self.assertEqual(a[a.index("--seeds") + 1], "1-10", path)
            self.assertIn("--dry-run", a)
        main = [f"{d}/{s}.toml" for d in ("pinball", "truck") for s in ("monolithic", "incremental", "modular",
                                                                       "layered", "sarsa")]
        main += [f"truck/treegp_{k}.toml" for k in ("0adf_nowall", "0adf", "1adf", "2adf", "3adf", "4adf")]
        main += [f"pinball/alternate_world/{s}.toml" for s in ("monolithic", "incremental", "modular", "layered")]
        for path in main:
            self.assertIn(path, calls)
            d, s = path.split("/")[0], path.rsplit("/", 1)[1][:-5]
            extra = calls[path][calls[path].index("--dir") + 2:]
            extra = [x for x in extra if x != "--dry-run"]
            self.assertEqual(extra, table[f"{d}:{s}"], path)
        # Families: their twin's sizes less their own keys.
        fam = calls["pinball/box2d/layered.toml"]
        self.assertNotIn("domain.plant=reference", fam)
        self.assertIn("sbb.psize=30", fam)
        eps = calls["pinball/sensitivity/sarsa_episodes100.toml"]
        self.assertFalse([x for x in eps if x.startswith("sarsa.episodes=")], eps)
        self.assertIn("evaluation.test=100", eps)
        self.assertIn("treegp.population=200", calls["truck/sensitivity/treegp_0adf_tournament7.toml"])
        self.assertEqual(len([p for p in calls if "/sensitivity/" in p or "/box2d/" in p]), 22)
        # Without --families, none of them.
        os.remove(log)
        r, _ = self.run_script(fake, "--scale", "pilot", "--dry-run")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(log) as fh:
            self.assertFalse([ln for ln in fh if "/sensitivity/" in ln or "/box2d/" in ln])
        shutil.rmtree(tmp, ignore_errors=True)

    def test_dry_run_with_sbb(self):
        for scale in ("pilot", "reduced"):
            r, out = self.run_script(SBB, "--scale", scale, "--families", "--dry-run")
            self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr)
            self.assertIn("== pinball-alternate_world-layered", r.stdout)
            self.assertIn("== truck-sensitivity-layered_theta180", r.stdout)
        r, _ = self.run_script(SBB, "--scale", "huge")
        self.assertEqual(r.returncode, 2)
        self.assertIn("'pilot', 'reduced' or 'thesis'", r.stderr)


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

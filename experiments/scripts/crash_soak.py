#!/usr/bin/python3
"""experiments/scripts/crash_soak.py: the whole-run crash soak
(docs/reliability.md). Runs `sbb run` on a tiny configuration once without
interruption, then:

  kills     the same run killed with SIGKILL at KILLS random moments, each
            followed by `sbb run --resume` (or a fresh start if the kill came
            before the run file existed); the final run file must equal the
            uninterrupted one in every dataset and attribute (except the
            generation wall times `generations/seconds` and `created_utc`),
            and the printed champion and test lines must be the same;
  readonly  the output folder made read-only mid-run: a clear error, then
            (writable again) --resume finishes with the same results;
  full      the disk full (RLIMIT_FSIZE below the run file's final size): a
            clear error, then --resume (without the limit) finishes the same;
  locked    `sbb run --resume` of a run file another run is writing: a clear
            error, the writer unaffected, its results the same;
  batch     `sbb batch` of the same configuration over BATCH_SEEDS seeds (2
            trials at once) killed with SIGKILL at KILLS random moments, each
            followed by the same `sbb batch` command: every trial ends done,
            each run file equal to that of an uninterrupted batch.

    /usr/bin/python3 experiments/scripts/crash_soak.py --sbb build/bin/sbb \\
        [--kills 20] [--seed 1] [--work DIR] [--only kills,readonly,full,locked,batch]

Exits 0 if every check held, 1 otherwise; prints one line per check.
As root, the read-only case runs sbb as user nobody (root ignores file
modes).
"""

import argparse
import json
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "crash_soak.toml")
IGNORED_ATTRS = {"created_utc"}
IGNORED_DATASETS = {"/generations/seconds"}
NOBODY = 65534
RUN = "run.h5"
FRESH = ["--config", CONFIG, "--out", RUN]
RESUME = ["--resume", RUN]
BATCH_SEEDS = "1-3"


def summary_lines(stdout):
    """The champion and test lines of `sbb run`'s output."""
    return [l for l in stdout.splitlines() if l.startswith(("champion:", "test:"))]


def h5_items(path):
    """Every dataset (as bytes of its values) and attribute of a run file."""
    items = {}
    with h5py.File(path, "r") as f:
        def attrs(name, obj):
            for k, v in obj.attrs.items():
                if k not in IGNORED_ATTRS:
                    a = np.asarray(v)
                    items[f"{name}@{k}"] = repr(a.tolist()) if a.dtype.kind == "O" else a.tobytes()

        def visit(name, obj):
            full = "/" + name
            attrs(full, obj)
            if isinstance(obj, h5py.Dataset) and full not in IGNORED_DATASETS:
                data = np.asarray(obj[()])
                # strings (object arrays) by value, numbers by their bytes
                value = repr(data.tolist()) if data.dtype.kind == "O" else data.tobytes()
                items[full] = (obj.dtype.str, obj.shape, value)
        attrs("/", f)
        f.visititems(visit)
    return items


def differences(a, b):
    """Names of the items that differ between two run files."""
    ia, ib = h5_items(a), h5_items(b)
    return sorted(k for k in set(ia) | set(ib) if ia.get(k) != ib.get(k))


class Soak:
    def __init__(self, args):
        self.sbb = os.path.abspath(args.sbb)
        self.work = args.work
        self.rng = random.Random(args.seed)
        self.failures = 0

    def check(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if not ok:
            self.failures += 1

    # Every case runs in its own folder CASE/ and writes CASE/run.h5, given
    # as "--out run.h5", so that the stored configurations are the same.
    def folder(self, case):
        d = os.path.join(self.work, case)
        os.makedirs(d)
        return d, os.path.join(d, RUN)

    def run(self, cwd, argv, timeout=900, **kw):
        return subprocess.run([self.sbb, "run", "--quiet"] + argv, capture_output=True, text=True,
                              timeout=timeout, cwd=cwd, **kw)

    def start(self, cwd, argv, **kw):
        return subprocess.Popen([self.sbb, "run", "--quiet"] + argv, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, cwd=cwd, **kw)

    def reference(self):
        d, out = self.folder("reference")
        t0 = time.monotonic()
        p = self.run(d, FRESH)
        self.ref_seconds = time.monotonic() - t0
        if p.returncode != 0:
            sys.exit(f"the uninterrupted run failed: {p.stderr}")
        self.ref_file, self.ref_lines = out, summary_lines(p.stdout)
        print(f"reference run: {self.ref_seconds:.2f} s, {os.path.getsize(out)} bytes; "
              + " | ".join(self.ref_lines), flush=True)

    def same_as_reference(self, path, lines, what):
        diff = differences(self.ref_file, path)
        self.check(not diff and lines == self.ref_lines,
                   f"{what}: final run file and summary identical to the uninterrupted run"
                   + (f" (differ: {diff[:5]})" if diff else "")
                   + ("" if lines == self.ref_lines else f" (summary {lines})"))

    def wait_for_generations(self, path, proc, n):
        """Waits until the run file at `path` holds n generation rows."""
        while proc.poll() is None:
            try:
                with h5py.File(path, "r") as f:
                    if f["generations/generation"].shape[0] >= n:
                        return True
            except (OSError, KeyError):
                pass
            time.sleep(0.02)
        return False

    # --- 20 SIGKILLs ---------------------------------------------------
    def kills(self, count):
        d, out = self.folder("kills")
        kills = finished = before_file = attempts = 0
        while kills < count and attempts < 5 * count:
            attempts += 1
            p = self.start(d, RESUME if os.path.exists(out) else FRESH)
            time.sleep(self.rng.uniform(0.0, self.ref_seconds))
            if p.poll() is not None:
                _, err = p.communicate()
                if p.returncode != 0:
                    self.check(False, f"kills: a run ended with {p.returncode} before its kill "
                               f"(after {kills} kills): {err.strip()}")
                    return
                # it finished first: start over, so that every kill interrupts a run
                finished += 1
                os.remove(out)
                continue
            p.send_signal(signal.SIGKILL)
            p.communicate()
            kills += 1
            before_file += not os.path.exists(out)
        self.kills_delivered = kills
        final = self.run(d, RESUME if os.path.exists(out) else FRESH)
        self.check(kills == count and final.returncode == 0,
                   f"kills: {kills} SIGKILLs ({before_file} before the run file existed), each "
                   f"followed by --resume; {finished} runs finished before their kill and were "
                   f"started again; the last resume ends with {final.returncode}"
                   + (f": {final.stderr.strip()}" if final.returncode else ""))
        if final.returncode == 0:
            self.same_as_reference(out, summary_lines(final.stdout), "kills")

    # --- read-only output folder -----------------------------------------
    def readonly(self):
        d, out = self.folder("readonly")
        kw = {}
        if os.geteuid() == 0:
            os.chown(d, NOBODY, NOBODY)
            os.chmod(self.work, 0o755)
            kw = {"user": NOBODY, "group": NOBODY, "extra_groups": []}
        p = self.start(d, FRESH, **kw)
        started = self.wait_for_generations(out, p, 3)
        os.chmod(d, 0o555)
        _, err = p.communicate(timeout=600)
        os.chmod(d, 0o755)
        self.check(started and p.returncode != 0 and RUN in err and "ermission" in err,
                   f"readonly: exit {p.returncode}, error names the file and the cause: "
                   f"{err.strip().splitlines()[-1] if err.strip() else '(none)'}")
        final = self.run(d, RESUME, **kw)
        self.check(final.returncode == 0, f"readonly: --resume afterwards ends with {final.returncode}"
                   + (f": {final.stderr.strip()}" if final.returncode else ""))
        if final.returncode == 0:
            self.same_as_reference(out, summary_lines(final.stdout), "readonly")

    # --- full disk -------------------------------------------------------
    def full(self):
        d, out = self.folder("full")
        limit = os.path.getsize(self.ref_file) // 2

        def limited():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        p = self.run(d, FRESH, preexec_fn=limited)
        last = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "(none)"
        self.check(p.returncode == 2 and RUN in p.stderr,
                   f"full: RLIMIT_FSIZE {limit} bytes: exit {p.returncode}, {last}")
        final = self.run(d, RESUME)
        self.check(final.returncode == 0, f"full: --resume afterwards ends with {final.returncode}"
                   + (f": {final.stderr.strip()}" if final.returncode else ""))
        if final.returncode == 0:
            self.same_as_reference(out, summary_lines(final.stdout), "full")

    # --- a run file locked by another run ---------------------------------
    def locked(self):
        d, out = self.folder("locked")
        writer = self.start(d, FRESH)
        started = self.wait_for_generations(out, writer, 2)
        second = self.run(d, RESUME)
        overwrite = self.run(d, FRESH + ["--overwrite"])
        w_out, w_err = writer.communicate(timeout=600)
        self.check(started and second.returncode != 0 and "another" in second.stderr,
                   f"locked: --resume while it is written: exit {second.returncode}, "
                   f"{second.stderr.strip()}")
        self.check(overwrite.returncode != 0 and "another" in overwrite.stderr,
                   f"locked: --overwrite while it is written: exit {overwrite.returncode}, "
                   f"{overwrite.stderr.strip()}")
        self.check(writer.returncode == 0, f"locked: the writer ends with {writer.returncode}")
        if writer.returncode == 0:
            self.same_as_reference(out, summary_lines(w_out), "locked")


    # --- sbb batch, killed and started again ---------------------------------
    # Both batches write to WORK/batch (the uninterrupted one is then moved
    # to WORK/batch-whole), so that the stored configurations, which name
    # the output by its absolute path, are the same.
    def batch_argv(self):
        return [self.sbb, "batch", "--quiet", "--config", CONFIG, "--seeds", BATCH_SEEDS,
                "--jobs", "2", "--threads", "1", "--dir", os.path.join(self.work, "batch")]

    def batch(self, count):
        killed, whole = os.path.join(self.work, "batch"), os.path.join(self.work, "batch-whole")
        t0 = time.monotonic()
        p = subprocess.run(self.batch_argv(), capture_output=True, text=True, timeout=1800)
        seconds = time.monotonic() - t0
        if p.returncode != 0:
            self.check(False, f"batch: the uninterrupted batch failed: {p.stderr.strip()}")
            return
        os.rename(killed, whole)
        kills = finished = attempts = 0
        while kills < count and attempts < 5 * count:
            attempts += 1
            q = subprocess.Popen(self.batch_argv(), stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE, text=True)
            time.sleep(self.rng.uniform(0.0, seconds))
            if q.poll() is not None:
                _, err = q.communicate()
                if q.returncode != 0:
                    self.check(False, f"batch: a batch ended with {q.returncode} before its kill "
                               f"(after {kills} kills): {err.strip()}")
                    return
                finished += 1          # it finished first: start the batch over
                shutil.rmtree(killed)
                continue
            q.send_signal(signal.SIGKILL)   # its trials die with it (PR_SET_PDEATHSIG)
            q.communicate()
            kills += 1
        final = subprocess.run(self.batch_argv(), capture_output=True, text=True,
                               timeout=1800)
        self.check(kills == count and final.returncode == 0,
                   f"batch: {kills} SIGKILLs of a {seconds:.1f} s batch ({BATCH_SEEDS}, 2 at once), "
                   f"each followed by the same command; {finished} batches finished before "
                   f"their kill and were started over; the last ends with {final.returncode}"
                   + (f": {final.stderr.strip()}" if final.returncode else ""))
        if final.returncode != 0:
            return
        runs = sorted(f for f in os.listdir(whole) if f.endswith(".h5"))
        diff = {r: differences(os.path.join(whole, r), os.path.join(killed, r)) for r in runs}
        bad = {r: d[:3] for r, d in diff.items() if d}
        self.check(len(runs) == 3 and not bad,
                   f"batch: {len(runs)} trials' run files identical to the uninterrupted batch's"
                   + (f" (differ: {bad})" if bad else ""))

        def results(folder):  # per trial: state and champion results, from the manifest
            st = subprocess.run([self.sbb, "batch", "--status", folder, "--json"],
                                capture_output=True, text=True, check=True)
            return {(t["config"], t["seed"]): (t["state"], t.get("champion_host"),
                                               t.get("validation"), t.get("test"))
                    for t in json.loads(st.stdout)["trials"]}
        rw, rk = results(whole), results(killed)
        self.check(rw == rk and all(v[0] == "done" for v in rk.values()),
                   f"batch: the manifest's {len(rk)} trials done, with the uninterrupted batch's "
                   "champions and results" + ("" if rw == rk else f" (got {rk}, expected {rw})"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sbb", required=True, help="the sbb program (build/bin/sbb)")
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1, help="seed of the kill times")
    ap.add_argument("--work", help="scratch folder (default: a new temporary one, removed)")
    ap.add_argument("--only", default="kills,readonly,full,locked,batch")
    args = ap.parse_args()
    keep = args.work is not None
    args.work = args.work or tempfile.mkdtemp(prefix="sbb-crash-soak-")
    os.makedirs(args.work, exist_ok=True)
    soak = Soak(args)
    try:
        soak.reference()
        for case in args.only.split(","):
            if case in ("kills", "batch"):
                getattr(soak, case)(args.kills)
            else:
                getattr(soak, case)()
    finally:
        if not keep:
            shutil.rmtree(args.work, ignore_errors=True)
    print("crash soak: " + ("every check held" if soak.failures == 0
                            else f"{soak.failures} check(s) FAILED"))
    return 0 if soak.failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""tests/experiments/cluster/slurm_test.py: experiments/cluster/batch.slurm
run for real on a one-node Slurm (experiments/cluster/local-slurm.sh) on
localhost, in a scratch folder (issue 24):

  plain     a plain `sbb batch` of corridor-quick trials, the reference; its
            seed count is chosen so that it lasts about 55 s here (measured
            on 8 seeds), long enough for the time-limit job below to be cut;
  pmix      batch.slurm (srun --mpi=pmix) on 2 ranks x 1 trial, seeds 1-4:
            the job ends COMPLETED, both ranks ran trials, and the manifest
            and run files equal the plain batch's;
  mpirun    the same with LAUNCH=mpirun (Open MPI's mpirun inside the
            allocation);
  timelimit batch.slurm with --time=1 --signal=TERM@20 (one rank, 2 trials
            at once) on all the seeds: Slurm warns the job mid-batch (its
            controller checks every 30 s: the signal comes 10-40 s after
            each start, measured here; sbatch(1): "up to 60 seconds
            earlier than specified"), the
            batch checkpoints, the script requeues its job, and the next
            start (released at once: Slurm holds a requeued job for about
            2 minutes) finishes; the job ran more than once, some trial
            resumed, and the manifest and run files equal the plain batch's;
  stop      `local-slurm.sh stop` with a job still running leaves no
            process of the cluster (daemons, slurmstepd, tasks).

Run files are compared with h5py, every dataset and attribute except the
timing records (experiments/scripts/crash_soak.py: generations/seconds,
created_utc) and the run file's own path in its stored configuration;
manifests by reading batch.toml with tomllib, every key except the wall
times, hosts, attempts, command and update time. Whatever happens
(failure, SIGTERM, SIGINT) the cluster is stopped before the test exits;
in case even that is killed, local-slurm.sh's LIFETIME watchdog stops it
and its daemons run under `timeout`. Needs root (slurmd) and Debian's slurm-wlm, munge, openmpi-bin
(.ci/setup); skipped (exit 77) when not root.

    /usr/bin/python3 tests/experiments/cluster/slurm_test.py --sbb build/bin/sbb --source . \
        [--only pmix,mpirun,timelimit,stop]
"""

import argparse
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import tomllib

import h5py

BUDGET = 480          # seconds for the whole test (ctest's TIMEOUT is larger)
CONFIG = "experiments/corridor/quick.toml"   # relative to --source, as batch.slurm gets it
# How long the plain batch (and so the time-limit job) should take. The
# warning comes 10-40 s after a start, so the job must last well over 40 s
# even when the machine is twice as fast during the job as during the
# measurement (a suite under load: at 55 s a job once finished in 39 s,
# unwarned).
TARGET_SECONDS = 85
# Manifest keys that differ between two batches of the same trials by nature.
TRIAL_IGNORED = {"seconds", "where", "attempts", "reason", "phase", "generation"}
TOP_IGNORED = {"command", "updated", "seeds"}
FINAL_STATES = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "BOOT_FAIL",
                "DEADLINE", "OUT_OF_MEMORY"}


class Failure(Exception):
    pass


class Test:
    def __init__(self, args):
        self.sbb = os.path.abspath(args.sbb)
        self.source = os.path.abspath(args.source)
        self.script = os.path.join(self.source, "experiments/cluster/batch.slurm")
        self.local = os.path.join(self.source, "experiments/cluster/local-slurm.sh")
        self.deadline = time.monotonic() + BUDGET
        self.failures = 0
        sys.path.insert(0, os.path.join(self.source, "experiments/scripts"))
        import crash_soak  # the run-file comparison of the crash soak
        self.soak_differences = crash_soak.differences

    def check(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        if not ok:
            self.failures += 1
        return ok

    def left(self):
        s = self.deadline - time.monotonic()
        if s <= 0:
            raise Failure(f"the test's budget of {BUDGET} s ran out")
        return s

    def run(self, argv, **kw):
        p = subprocess.run(argv, capture_output=True, text=True, cwd=kw.pop("cwd", self.source),
                           env=self.env, timeout=kw.pop("timeout", self.left()), **kw)
        return p

    def must(self, argv, **kw):
        p = self.run(argv, **kw)
        if p.returncode != 0:
            raise Failure(f"{' '.join(argv)} exited {p.returncode}:\n{p.stdout}{p.stderr}")
        return p.stdout

    # --- the cluster -------------------------------------------------------
    def start_cluster(self):
        env = dict(os.environ, LIFETIME=str(BUDGET + 60))
        p = subprocess.run(["bash", self.local, "start", self.cluster], capture_output=True, text=True,
                           env=env, timeout=120)
        print(p.stdout.strip(), flush=True)
        if p.returncode != 0:
            raise Failure(f"local-slurm.sh start exited {p.returncode}: {p.stderr.strip()}")
        self.env = dict(os.environ, SLURM_CONF=os.path.join(self.cluster, "slurm.conf"),
                        OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        self.env.pop("SLURM_JOB_ID", None)

    def stop_cluster(self):
        p = subprocess.run(["bash", self.local, "stop", self.cluster], capture_output=True, text=True,
                           timeout=90)
        return p

    def cluster_pids(self):
        """Processes whose environment names this cluster (what stop ends)."""
        marks = (f"SBB_LOCAL_SLURM={self.cluster}".encode(),
                 f"SLURM_CONF={self.cluster}/slurm.conf".encode())
        found = []
        for pid in filter(str.isdigit, os.listdir("/proc")):
            if int(pid) == os.getpid():
                continue
            try:
                with open(f"/proc/{pid}/environ", "rb") as f:
                    env = f.read().split(b"\0")
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
            except OSError:
                continue
            if marks[0] in env or (marks[1] in env and any(e.startswith(b"SLURM_JOB_ID=") for e in env)):
                found.append(f"{pid} {cmd.strip()}")
        return found

    # --- jobs --------------------------------------------------------------
    def submit(self, name, seeds, options, launch="srun"):
        """Submits batch.slurm; its job id."""
        out = os.path.join(self.work, f"{name}.out")
        exports = ",".join(["ALL", f"CONFIGS={CONFIG}", f"SEEDS={seeds}",
                            f"DIR={os.path.join(self.work, name)}", f"SBB={self.sbb}", f"LAUNCH={launch}"])
        argv = ["sbatch", "--parsable", f"--job-name=sbb-{name}", f"--output={out}",
                f"--export={exports}"] + options + [self.script]
        p = self.run(argv)
        if p.returncode != 0:
            raise Failure(f"sbatch of {name} failed: {p.stderr.strip()}")
        return p.stdout.strip().split(";")[0], out

    def wait(self, job, name):
        """Polls the job (sbatch --wait's polls back off to 32 s) until it
        ends; a job requeued and held for its BeginTime is released at once.
        The job's last scontrol fields."""
        released = 0
        while True:
            self.left()
            info = self.job(job)
            state = info.get("JobState")
            restarts = int(info.get("Restarts", "0"))
            if state == "PENDING" and restarts > released and info.get("Reason") == "BeginTime":
                released = restarts
                self.must(["scontrol", "update", f"JobId={job}", "StartTime=now"])
                print(f"{name}: job {job} requeued (restart {released}); released at once", flush=True)
            if state in FINAL_STATES:
                return info
            time.sleep(0.5)

    def read(self, path):
        try:
            with open(path) as f:
                return f.read()
        except OSError:
            return f"({path} missing)"

    def job(self, job):
        """scontrol's fields of a job as a dict."""
        text = self.must(["scontrol", "show", "job", "--oneliner", job])
        return dict(re.findall(r"(\w+)=(\S*)", text))

    # --- comparisons -------------------------------------------------------
    def differences(self, a, b):
        """What differs between run files a and b (crash_soak.differences), but
        for the stored configuration's [run] out: each batch writes its own
        folder. That configuration is compared as TOML without it."""
        d = self.soak_differences(a, b)
        if "/config/toml" in d:
            def config(path):
                with h5py.File(path, "r") as f:
                    c = tomllib.loads(f["config/toml"][()].decode())
                c.get("run", {}).pop("out", None)
                return c
            if config(a) == config(b):
                d.remove("/config/toml")
        return d

    def manifest(self, folder):
        with open(os.path.join(folder, "batch.toml"), "rb") as f:
            return tomllib.load(f)

    def same_as_plain(self, name, seeds):
        """The manifest and run files of batch `name` against the plain batch's
        trials of the same seeds."""
        m, ref = self.manifest(os.path.join(self.work, name)), self.manifest(self.plain)
        top = {k: v for k, v in m.items() if k not in TOP_IGNORED | {"trial"}}
        ref_top = {k: v for k, v in ref.items() if k not in TOP_IGNORED | {"trial"}}
        self.check(top == ref_top, f"{name}: the manifest's configurations, sets and cap equal the plain batch's"
                   + ("" if top == ref_top else f" ({top} vs {ref_top})"))
        trials = {(t["config"], t["seed"]): t for t in m["trial"]}
        ref_trials = {(t["config"], t["seed"]): t for t in ref["trial"] if t["seed"] in seeds}
        self.check(sorted(trials) == sorted(ref_trials), f"{name}: the manifest holds the trials of seeds "
                   f"{min(seeds)}-{max(seeds)} ({len(trials)})")
        self.check(all(t["state"] == "done" for t in trials.values()), f"{name}: every trial done")
        differ = []
        for key, t in sorted(trials.items()):
            r = ref_trials.get(key)
            if r is None:
                continue
            a = {k: v for k, v in t.items() if k not in TRIAL_IGNORED}
            b = {k: v for k, v in r.items() if k not in TRIAL_IGNORED}
            if a != b:
                differ.append(f"{key}: {a} vs {b}")
        self.check(not differ, f"{name}: every trial's manifest entry (results, run file) equals the plain batch's"
                   + (f" (differ: {differ[:2]})" if differ else ""))
        files = []
        for key, t in sorted(trials.items()):
            here = os.path.join(self.work, name, t["run_file"])
            there = os.path.join(self.plain, ref_trials[key]["run_file"]) if key in ref_trials else None
            if there is None or not os.path.exists(here):
                files.append(f"{t['run_file']} missing")
                continue
            d = self.differences(there, here)
            if d:
                files.append(f"{t['run_file']}: {d[:4]}")
        self.check(not files, f"{name}: every run file equals the plain batch's (h5py, all but timing records)"
                   + (f" (differ: {files[:3]})" if files else ""))
        return m

    # --- the cases ---------------------------------------------------------
    def plain_batch(self):
        """The reference: a plain sbb batch, grown until it lasts about TARGET_SECONDS."""
        self.plain = os.path.join(self.work, "plain")
        base = [self.sbb, "batch", "-c", CONFIG, "--dir", self.plain, "--jobs", "2", "--threads", "1", "--quiet"]
        t0 = time.monotonic()
        self.must(base + ["--seeds", "1-8"])
        per_trial = (time.monotonic() - t0) / 8
        self.seeds = max(16, min(400, math.ceil(TARGET_SECONDS / per_trial)))
        t1 = time.monotonic()
        self.must(base + ["--seeds", f"1-{self.seeds}"])
        seconds = t1 - t0 + time.monotonic() - t1
        print(f"plain batch: seeds 1-{self.seeds} in {seconds:.0f} s ({per_trial:.2f} s per trial on 2 cores)",
              flush=True)

    def pmix(self):
        job, out = self.submit("pmix", "1-4", ["--nodes=1", "--ntasks-per-node=2", "--cpus-per-task=1",
                                                "--time=5"])
        info = self.wait(job, "pmix")
        self.check(info.get("JobState") == "COMPLETED" and info.get("ExitCode") == "0:0",
                   f"pmix: job {job} COMPLETED, exit 0:0 ({info.get('JobState')}, {info.get('ExitCode')})"
                   + ("" if info.get("JobState") == "COMPLETED" else "\n" + self.read(out)))
        m = self.same_as_plain("pmix", set(range(1, 5)))
        ranks = {t.get("where", "").split("rank ")[-1] for t in m["trial"]}
        self.check(ranks == {"0", "1"}, f"pmix: trials ran on both ranks of srun --mpi=pmix (ranks {sorted(ranks)})")

    def mpirun(self):
        job, out = self.submit("mpirun", "1-4", ["--nodes=1", "--ntasks-per-node=2", "--cpus-per-task=1",
                                                  "--time=5"], launch="mpirun")
        info = self.wait(job, "mpirun")
        self.check(info.get("JobState") == "COMPLETED" and info.get("ExitCode") == "0:0",
                   f"mpirun: job {job} COMPLETED, exit 0:0 ({info.get('JobState')}, {info.get('ExitCode')})"
                   + ("" if info.get("JobState") == "COMPLETED" else "\n" + self.read(out)))
        m = self.same_as_plain("mpirun", set(range(1, 5)))
        ranks = {t.get("where", "").split("rank ")[-1] for t in m["trial"]}
        self.check(ranks == {"0", "1"}, f"mpirun: trials ran on both ranks of mpirun in the allocation "
                   f"(ranks {sorted(ranks)})")

    def timelimit(self):
        job, out = self.submit("timelimit", f"1-{self.seeds}",
                               ["--nodes=1", "--ntasks-per-node=1", "--cpus-per-task=2", "--time=1",
                                "--signal=TERM@20"])
        info = self.wait(job, "timelimit")
        state = info.get("JobState")
        text = self.read(out)
        restarts = int(info.get("Restarts", "0"))
        self.check(state == "COMPLETED" and info.get("ExitCode") == "0:0",
                   f"timelimit: job {job} COMPLETED, exit 0:0 ({state}, {info.get('ExitCode')})"
                   + ("" if state == "COMPLETED" else "\n" + text))
        self.check(restarts >= 1 and "requeueing job" in text,
                   f"timelimit: the job was warned mid-batch and requeued itself ({restarts} restarts)")
        self.check(text.count("batch.slurm: job ") == restarts + 1,
                   f"timelimit: the output holds every start ({text.count('batch.slurm: job ')})")
        m = self.same_as_plain("timelimit", set(range(1, self.seeds + 1)))
        resumed = [t["seed"] for t in m["trial"] if t.get("attempts", 1) > 1]
        self.check(bool(resumed), f"timelimit: interrupted trials resumed (seeds {resumed[:8]})")

    def stop(self):
        job, out = self.must(["sbatch", "--parsable", f"--output={self.work}/sleep.out", "--wrap",
                              "srun sleep 300"]).strip(), None
        for _ in range(30):
            if self.job(job).get("JobState") == "RUNNING" and self.cluster_pids():
                break
            time.sleep(1)
        running = self.cluster_pids()
        p = self.stop_cluster()
        left = self.cluster_pids()
        self.check(p.returncode == 0 and bool(running) and not left,
                   f"stop: with job {job} running ({len(running)} processes), stop leaves no process of the cluster"
                   + (f" (left: {left})" if left else "") + (f" ({p.stderr.strip()})" if p.returncode else ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sbb", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--only", default="pmix,mpirun,timelimit,stop",
                    help="the cases to run after the plain batch (comma-separated)")
    args = ap.parse_args()
    if os.geteuid() != 0:
        print("skipped: slurmd needs root (CI runs as root)")
        return 77
    missing = [t for t in ("munged", "slurmctld", "slurmd", "sbatch", "mpirun") if not shutil.which(t)]
    if missing:
        print(f"FAIL  {', '.join(missing)} not found: .ci/setup installs slurm-wlm, munge, openmpi-bin")
        return 1

    # SIGTERM (ctest's timeout, a user) and SIGINT end the test through the
    # finally below, which stops the cluster.
    def on_signal(sig, _):
        raise Failure(f"stopped by {signal.Signals(sig).name}")
    for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(s, on_signal)

    t = Test(args)
    t.work = tempfile.mkdtemp(prefix="sbb_slurm_")
    # The cluster's folder holds Unix sockets (at most 107 bytes a path,
    # local-slurm.sh checks): under a deep TMPDIR, a fresh folder of /tmp.
    t.cluster = os.path.join(t.work, "c")
    short = None
    if len(t.cluster) + len(socket.gethostname().split(".")[0]) + 25 > 107:
        short = tempfile.mkdtemp(prefix="sbbc", dir="/tmp")
        t.cluster = os.path.join(short, "c")
        print(f"note: {t.work} is too deep for Unix sockets; the cluster runs in {t.cluster}")
    t0 = time.monotonic()
    stopped = False
    try:
        only = args.only.split(",")
        for case in [t.start_cluster, t.plain_batch] + [getattr(t, c) for c in only]:
            t1 = time.monotonic()
            case()
            print(f"({case.__name__}: {time.monotonic() - t1:.0f} s)", flush=True)
        stopped = "stop" in only
    except (Failure, subprocess.TimeoutExpired) as e:
        t.check(False, str(e))
        for log in ("slurmctld.log", "slurmd.log"):
            text = t.read(os.path.join(t.cluster, "log", log)).splitlines()
            print(f"--- last lines of {log}:\n" + "\n".join(text[-15:]))
    finally:
        if not stopped:
            p = t.stop_cluster()
            t.check(p.returncode == 0 and not t.cluster_pids(), "the cluster stopped after the failure"
                    + (f" ({p.stderr.strip()})" if p.returncode else ""))
        shutil.rmtree(t.work, ignore_errors=True)
        if short:
            shutil.rmtree(short, ignore_errors=True)
    print(f"{'FAILED' if t.failures else 'passed'}: {t.failures} failures, {time.monotonic() - t0:.0f} s", flush=True)
    return 1 if t.failures else 0


if __name__ == "__main__":
    sys.exit(main())

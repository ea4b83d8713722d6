#!/usr/bin/python3
"""tests/docs/doc_commands_test.py: every command of the README and docs/
runs as written after the README's build (issue 14: several did not).

Extracts the command lines of the ```sh blocks (and `$ ` lines of text
blocks) of README.md and docs/*.md that call sbb or the analysis scripts,
and runs each from a scratch folder laid out like the repository (data/,
experiments/, build/ linked in), with build/bin on PATH for the bare `sbb`
of docs/. To stay cheap:
- `sbb run -c FILE ...` and `sbb batch -c FILE ...` run with --dry-run
  appended (the configuration and every flag are still checked); `sbb run
  --resume`, `sbb batch --status`, `mpirun`, soak (`nice ...`) and fuzz/
  lines are skipped;
- the run file the README's examples use, runs/pinball-quick-seed1.h5, is
  made first by a cut-down quick run (1 generation a phase, 10 + 10
  evaluation points) so that evaluate, replay, export, info and plot_run.py
  run on a real pinball run file; docs/baselines.md's truck Sarsa run file
  likewise (5 training episodes);
- a command continued with a trailing backslash is joined into one;
- usage lines with placeholders (FILE, RUN.h5, ...) are skipped.
docs/hdf5-layout.md belongs to the run-file library and is not checked here.

Every command runs hermetically (issue 25: a command that wrote to a
/tmp folder only one machine had passed there and failed everywhere else):
in a fresh scratch folder of its own (the repository links, and a copy of
the prepared run files), with TMPDIR and HOME pointing inside it, so it can
neither read nor leave what an earlier command, an earlier run of this test
or another program left on the machine. A command that names an absolute
path outside its scratch folder, other than a system tool's (/usr/..., /bin/...,
/dev/null), fails the test, naming the path.

    /usr/bin/python3 tests/docs/doc_commands_test.py SOURCE_DIR BINARY_DIR
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

PLACEHOLDER = re.compile(r"\b(FILE|RUN\.h5|DIR|OUT\.png|KEY=VALUE|N|ID)\b|\[|\|")


def commands(path):
    """(line number, command) of the runnable lines of a Markdown file."""
    out, block, pending, first = [], None, "", 0
    with open(path) as f:
        for n, line in enumerate(f, 1):
            s = line.rstrip("\n")
            if block == "sh" and s.endswith("\\"):  # a command continued on the next line
                pending, first = pending + s[:-1] + " ", first or n
                continue
            if pending:
                s, n, pending, first = pending + s.strip(), first, "", 0
            if s.startswith("```"):
                block = None if block is not None else s[3:].strip()
                continue
            if block is None:
                continue
            if block == "sh":
                cmd = s
            elif s.startswith("$ "):
                cmd = s[2:]
            else:
                continue
            cmd = re.sub(r"\s+#\s.*$", "", cmd).strip()  # a trailing comment
            if not re.search(r"(^|\| |/)sbb |plot_run\.py|check_layout\.py", cmd):
                continue
            out.append((n, cmd))
    return out


def cheap(cmd):
    """The command to run, or None to skip it."""
    if "--resume" in cmd or ".ci/setup" in cmd or cmd.startswith("cmake"):
        return None  # resuming a complete run, and the setup-and-build lines
    if cmd.startswith("mpirun") or "sbb batch --status" in cmd:
        return None  # MPI launches, and the status of a batch not made here
    if cmd.startswith("nice ") or "fuzz/" in cmd:
        return None  # soaks and fuzzing (docs/reliability.md): long by design
    if "tests/determinism/" in cmd:
        return None  # a ctest of its own (hwcaps_identical_runs)
    if re.search(r"sbb (run|batch) ", cmd):
        return cmd + " --dry-run" if "--dry-run" not in cmd else cmd
    # Placeholders outside quoted arguments make a usage line, not a command.
    unquoted = re.sub(r"'[^']*'|\$'[^']*'", "", cmd)
    if PLACEHOLDER.search(unquoted.replace("|./build", " ./build").replace("| sbb", " sbb")):
        if not unquoted.startswith("printf"):
            return None
    return cmd


# Absolute paths a docs command may name: system tools and devices.
SYSTEM_PATHS = ("/usr/", "/bin/", "/dev/null", "/dev/stdin", "/dev/stdout", "/dev/stderr")


def outside_paths(cmd):
    """The absolute paths outside the command's own folder that `cmd` names."""
    try:
        words = shlex.split(cmd)
    except ValueError:
        words = cmd.split()
    found = []
    for w in words:
        for part in re.split(r"[=:,]", w):  # --opt=/x, VAR=/x, a:/b
            if part.startswith("/") and not part.startswith(SYSTEM_PATHS):
                found.append(part)
    return found


def scratch(root, name, src, build, runs):
    """A fresh folder laid out like the repository, with its own TMPDIR and
    HOME and a copy of the prepared run files; (folder, environment)."""
    work = os.path.join(root, name)
    os.makedirs(work)
    for link in ("data", "experiments", "docs"):
        os.symlink(os.path.join(src, link), os.path.join(work, link))
    os.symlink(build, os.path.join(work, "build"))
    if runs:
        shutil.copytree(runs, os.path.join(work, "runs"))
    for d in ("tmp", "home"):
        os.makedirs(os.path.join(work, d))
    env = dict(os.environ, PATH=os.path.join(build, "bin") + os.pathsep + os.environ["PATH"],
               MPLBACKEND="Agg", TMPDIR=os.path.join(work, "tmp"),
               HOME=os.path.join(work, "home"))
    env.pop("XDG_CACHE_HOME", None)
    env.pop("XDG_CONFIG_HOME", None)
    env.pop("MPLCONFIGDIR", None)
    return work, env


def main():
    src, build = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    root = tempfile.mkdtemp(prefix="sbb_doc_commands_")
    work, env = scratch(root, "prepare", src, build, None)
    sbb = os.path.join(build, "bin", "sbb")
    # The README's run file, cut down.
    made = subprocess.run(
        [sbb, "run", "-q", "-c", "experiments/pinball/quick.toml", "--generations", "1",
         "--set", "sbb.psize=12", "--set", "sbb.pgap=4", "--set", "sbb.hsize=12",
         "--set", "sbb.hgap=6", "--set", "evaluation.validation=10",
         "--set", "evaluation.test=10", "--out", "runs/pinball-quick-seed1.h5"],
        cwd=work, env=env, capture_output=True, text=True)
    if made.returncode != 0:
        print(made.stdout, made.stderr)
        return 1
    # docs/baselines.md's run file, cut down as well.
    made = subprocess.run(
        [sbb, "run", "-q", "-c", "experiments/truck/sarsa.toml", "--set", "sarsa.episodes=5",
         "--set", "evaluation.validation=5", "--set", "evaluation.test=5",
         "--out", "runs/truck-sarsa-seed1.h5"],
        cwd=work, env=env, capture_output=True, text=True)
    if made.returncode != 0:
        print(made.stdout, made.stderr)
        return 1
    runs = os.path.join(work, "runs")
    failures, ran = [], 0
    files = [os.path.join(src, "README.md")] + sorted(
        os.path.join(src, "docs", f) for f in os.listdir(os.path.join(src, "docs"))
        if f.endswith(".md") and f != "hdf5-layout.md")
    for path in files:
        for n, cmd in commands(path):
            where = f"{os.path.relpath(path, src)}:{n}"
            outside = outside_paths(cmd)
            if outside:
                failures.append(f"{where}: `{cmd}` names {', '.join(outside)}, outside its "
                                "own folder: a fresh machine does not have it (use a relative "
                                "path, or make the folder in the command)")
                continue
            run = cheap(cmd)
            if run is None:
                continue
            ran += 1
            cwd, cmd_env = scratch(root, f"cmd{ran:03d}", src, build, runs)
            r = subprocess.run(["bash", "-c", run], cwd=cwd, env=cmd_env, capture_output=True,
                               text=True, timeout=300)
            if r.returncode != 0:
                failures.append(f"{where}: `{run}` exited {r.returncode}:\n{r.stderr[-2000:]}")
            else:
                print(f"ok {where}: {run}")
            shutil.rmtree(cwd, ignore_errors=True)
    shutil.rmtree(root, ignore_errors=True)
    print(f"{ran} commands run, {len(failures)} failed")
    for f in failures:
        print("FAILED", f)
    return 1 if failures or ran < 10 else 0


if __name__ == "__main__":
    sys.exit(main())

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
  --resume` (but `--resume ... --extend N`), `sbb batch --status`, `mpirun`,
  soak (`nice ...`) and fuzz/
  lines are skipped;
- the run file the README's examples use, runs/pinball-quick-seed1.h5, is
  made first by a cut-down quick run (1 generation a phase, 10 + 10
  evaluation points) so that evaluate, replay, export, info and plot_run.py
  run on a real pinball run file; docs/baselines.md's truck Sarsa run file
  likewise (5 training episodes);
- a command continued with a trailing backslash is joined into one;
- usage lines with placeholders (FILE, RUN.h5, ...) are skipped.
docs/hdf5-layout.md belongs to the run-file library and is not checked here.

What the docs promise is checked too (issue 20):
- the exit code: 0, or the one a trailing comment promises
  (`sbb evaluate RUN --plant bullet  # exits 2: ...`);
- the files: each output a command names (`-o X`, `--draw X`, `--csv X`,
  `> X`, export's folder) and each file name in its trailing comment that
  was not there before it ran (`# curves.png and CSV`: curves.png) must
  exist afterwards.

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
    """(line number, command, trailing comment) of the runnable lines of a
    Markdown file."""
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
            comment = re.search(r"\s+#\s(.*)$", cmd)
            cmd = re.sub(r"\s+#\s.*$", "", cmd).strip()  # a trailing comment
            if not re.search(r"(^|\| |/)sbb |plot_run\.py|check_layout\.py", cmd):
                continue
            out.append((n, cmd, comment.group(1) if comment else ""))
    return out


def cheap(cmd):
    """The command to run, or None to skip it."""
    if ("--resume" in cmd and "--extend" not in cmd) or ".ci/setup" in cmd or cmd.startswith("cmake"):
        return None  # resuming a complete run (extending one runs), and the setup-and-build lines
    if cmd.startswith("mpirun") or "sbb batch --status" in cmd:
        return None  # MPI launches, and the status of a batch not made here
    if cmd.startswith("nice ") or "fuzz/" in cmd:
        return None  # soaks and fuzzing (docs/reliability.md): long by design
    if "tests/determinism/" in cmd:
        return None  # a ctest of its own (hwcaps_identical_runs)
    if "--extend" in cmd:
        return cmd  # extends the prepared run file's copy: a few generations
    if re.search(r"sbb (run|batch) ", cmd):
        return cmd + " --dry-run" if "--dry-run" not in cmd else cmd
    # Placeholders outside quoted arguments make a usage line, not a command.
    unquoted = re.sub(r"'[^']*'|\$'[^']*'", "", cmd)
    if PLACEHOLDER.search(unquoted.replace("|./build", " ./build").replace("| sbb", " sbb")):
        if not unquoted.startswith("printf"):
            return None
    return cmd


def promised_exit(comment):
    """The exit code a command's comment promises ("exits 2"), else 0."""
    m = re.search(r"\bexits? (?:with )?(?:code )?(\d+)\b", comment)
    return int(m.group(1)) if m else 0


FILE_NAME = re.compile(r"[\w./{}-]+\.(?:png|svg|csv|json|pdf|html|txt)\b")


def promised_files(cmd, comment):
    """The files a command says it writes: the values of its output options,
    a shell redirection's target, export's folder; and the file names of its
    comment (checked only if absent before the command ran)."""
    try:
        words = shlex.split(cmd)
    except ValueError:
        words = cmd.split()
    named = []
    for i, w in enumerate(words[:-1]):
        if w in ("-o", "--draw", "--csv", ">") or (w == "--out" and "sbb run" not in cmd
                                                   and "sbb batch" not in cmd):
            named.append(words[i + 1])
        if w == "--minari" and i + 2 < len(words):
            named.append(words[i + 2])  # export --minari RUN DIR
    alternatives = re.sub(r"\bor\s+[\w./{}-]+", "", comment)  # "# or t.svg": not a promise
    return named, FILE_NAME.findall(alternatives)


def found(work, name):
    """True if `name` exists in `work`, as a path or as a file name anywhere
    below it (a script writes beside its input)."""
    if os.path.exists(os.path.join(work, name)):
        return True
    base = os.path.basename(name)
    for d, dirs, files in os.walk(work):
        dirs[:] = [x for x in dirs if x not in ("data", "experiments", "docs", "build")]
        if base in files or base in dirs:
            return True
    return False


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
        for n, cmd, comment in commands(path):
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
            dry = run != cmd  # --dry-run added: it writes nothing
            outputs, mentioned = promised_files(cmd, comment) if not dry else ([], [])
            mentioned = [m for m in mentioned if not found(cwd, m)]
            r = subprocess.run(["bash", "-c", run], cwd=cwd, env=cmd_env, capture_output=True,
                               text=True, timeout=300)
            expected = promised_exit(comment)
            missing = [f for f in outputs + mentioned if not found(cwd, f)]
            if r.returncode != expected:
                failures.append(f"{where}: `{run}` exited {r.returncode}, the docs promise "
                                f"{expected}:\n{r.stderr[-2000:]}")
            elif expected == 2 and not re.search(r"^sbb( \w+)?: error: ", r.stderr, re.M):
                failures.append(f"{where}: `{run}` exited 2 without an `sbb: error:` line:\n"
                                f"{r.stderr[-2000:]}")
            elif missing:
                failures.append(f"{where}: `{run}` did not write {', '.join(missing)}, which "
                                "the docs promise")
            else:
                print(f"ok {where}: {run}" + (f" (exit {expected})" if expected else "") +
                      (f" wrote {', '.join(outputs + mentioned)}" if outputs + mentioned else ""))
            shutil.rmtree(cwd, ignore_errors=True)
    shutil.rmtree(root, ignore_errors=True)
    print(f"{ran} commands run, {len(failures)} failed")
    for f in failures:
        print("FAILED", f)
    return 1 if failures or ran < 10 else 0


if __name__ == "__main__":
    sys.exit(main())

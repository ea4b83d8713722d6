"""tests/python/support.py: what the Python package's tests share: the
source and build folders (from the environment ctest sets, see
tests/python/CMakeLists.txt), scratch folders, and the C++ CLI (`sbb step`,
a tiny `sbb run`) whose output the tests compare the package against."""

import csv
import io
import os
import subprocess
import tempfile

SOURCE_DIR = os.environ.get("SBB_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BINARY_DIR = os.environ.get("SBB_BINARY_DIR", os.path.join(SOURCE_DIR, "build"))
SBB = os.path.join(BINARY_DIR, "bin", "sbb")
WORLDS = os.path.join(SOURCE_DIR, "data", "worlds")


def scratch(test):
    """A fresh folder under TMPDIR, removed when `test` (a TestCase) ends."""
    d = tempfile.TemporaryDirectory(prefix="sbb-python-test-")
    test.addCleanup(d.cleanup)
    return d.name


def sbb(*args, stdin=None, check=True):
    """Runs the sbb CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([SBB, *args], input=stdin, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"sbb {' '.join(args)} failed ({p.returncode}):\n{p.stderr}")
    return p.returncode, p.stdout, p.stderr


def sbb_step(world, start, actions, plant=None):
    """`sbb step`'s CSV rows as dicts of strings."""
    args = ["step", "--world", world, "--start", ",".join(repr(float(v)) for v in start), "--actions", "-"]
    if plant:
        args += ["--plant", plant]
    _, out, _ = sbb(*args, stdin="".join(f"{a}\n" for a in actions))
    return list(csv.DictReader(io.StringIO(out)))


def tiny_run(test, config, out_name="run.h5", extra=()):
    """A cut-down `sbb run` of `config` (1 generation a phase, small
    populations, 5 + 5 evaluation points) into a scratch folder; returns
    the run file's path. Like tests/docs/doc_commands_test.py's quick run:
    the tests read what it evolves, never pin it."""
    path = os.path.join(scratch(test), out_name)
    sbb("run", "-q", "-c", os.path.join(SOURCE_DIR, config), "--generations", "1",
        "--threads", "2",
        "--set", "sbb.psize=12", "--set", "sbb.pgap=4", "--set", "sbb.hsize=12",
        "--set", "sbb.hgap=6", "--set", "evaluation.validation=5",
        "--set", "evaluation.test=5", *extra, "--out", path)
    return path

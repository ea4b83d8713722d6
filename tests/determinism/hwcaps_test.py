#!/usr/bin/python3
"""tests/determinism/hwcaps_test.py: a run's bits do not depend on the CPU.

glibc picks its libm code by CPU feature at run time (the FMA forms on a CPU
with FMA), so before base/dmath.h the same trial gave other run files on
another CPU. GLIBC_TUNABLES=glibc.cpu.hwcaps=-... makes glibc behave here as
it would on a CPU without those features. This test runs the same short
trials under each setting and checks that the run files are identical:
every dataset and attribute equal except the timing records
(/generations/seconds, created_utc), read with h5py (an independent reader).

Trials: the truck on its kinematic plant and pinball on its reference plant
(the project's own plants: they must repeat exactly), and with --engines
also pinball on Box2D and the truck on Bullet (the engines' own libm calls
may differ: docs/reliability.md reports what they do).

    /usr/bin/python3 tests/determinism/hwcaps_test.py --sbb build/bin/sbb --source . [--engines]
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

# label, GLIBC_TUNABLES, extra `sbb run` arguments. The bids' lane width
# follows the CPU (8 with AVX-512F, 4 with AVX, none without), not glibc's
# hwcaps: the last two settings choose it as those CPUs would. Their stored
# configurations say so (/config), the one record allowed to differ.
SETTINGS = [
    ("default", None, []),
    ("without AVX-512", "glibc.cpu.hwcaps=-AVX512F", []),
    ("without AVX2 and FMA", "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F", []),
    ("without AVX-512, 4 lanes", "glibc.cpu.hwcaps=-AVX512F", ["--set", "sbb.lane_width=4"]),
    ("without AVX, no lanes", "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F",
     ["--set", "sbb.episode_lanes=false"]),
]

# name, config, --set overrides: short, but long enough that bids and plants
# meet large arguments (the truck's registers grow over generations).
OWN = [
    ("truck-kinematic", "experiments/truck/monolithic.toml",
     ["--generations", "6", "--set", "evaluation.validation=100", "--set", "evaluation.test=100"]),
    ("pinball-reference", "experiments/pinball/quick.toml",
     ["--generations", "2", "--set", "domain.plant=\"reference\"",
      "--set", "evaluation.validation=20", "--set", "evaluation.test=20",
      "--set", "sbb.psize=30", "--set", "sbb.pgap=10", "--set", "sbb.hsize=20",
      "--set", "sbb.hgap=10"]),
]
ENGINES = [
    ("pinball-box2d", "experiments/pinball/quick.toml",
     ["--generations", "2", "--set", "domain.plant=\"box2d\"",
      "--set", "evaluation.validation=20", "--set", "evaluation.test=20",
      "--set", "sbb.psize=30", "--set", "sbb.pgap=10", "--set", "sbb.hsize=20",
      "--set", "sbb.hgap=10"]),
    ("truck-bullet", "experiments/truck/monolithic.toml",
     ["--generations", "2", "--set", "domain.plant=\"dynamic\"",
      "--set", "evaluation.validation=20", "--set", "evaluation.test=20",
      "--set", "sbb.psize=30", "--set", "sbb.pgap=10", "--set", "sbb.hsize=20",
      "--set", "sbb.hgap=10"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sbb", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--engines", action="store_true",
                    help="also the Box2D and Bullet plants (reported, not failed)")
    args = ap.parse_args()
    args.sbb, args.source = os.path.abspath(args.sbb), os.path.abspath(args.source)
    sys.path.insert(0, os.path.join(args.source, "experiments", "scripts"))
    from crash_soak import differences  # the soak's "identical", the same rule

    work = tempfile.mkdtemp(prefix="sbb_hwcaps_")
    failures = []
    for name, config, sets in OWN + (ENGINES if args.engines else []):
        files = []
        for label, tunables, extra in SETTINGS:
            # The same file name in folders of their own: the stored
            # configuration names it ([run] out).
            folder = os.path.join(work, f"{name}-{len(files)}")
            os.makedirs(folder)
            out = os.path.join(folder, "run.h5")
            env = dict(os.environ)
            env.pop("GLIBC_TUNABLES", None)
            if tunables:
                env["GLIBC_TUNABLES"] = tunables
            r = subprocess.run([args.sbb, "run", "-q", "-c", os.path.join(args.source, config),
                                "--threads", "1", "--out", "run.h5"] + sets + extra, cwd=folder,
                               env=env, capture_output=True, text=True, timeout=600)
            if r.returncode != 0:
                print(r.stdout, r.stderr)
                return 1
            files.append((label, out, bool(extra)))
        own = (name, config, sets) in OWN
        for label, path, configured in files[1:]:
            diff = differences(files[0][1], path)
            if configured:
                diff = [k for k in diff if not k.lstrip("/").startswith("config")]
            verdict = "identical" if not diff else f"{len(diff)} records differ: {diff[:6]}"
            print(f"{name}, {label}: {verdict}")
            if diff and own:
                failures.append(f"{name} {label}: {diff[:10]}")
    shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAILED", f)
    print(f"{len(OWN) * (len(SETTINGS) - 1)} comparisons of the project's own plants, "
          f"{len(failures)} differ")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

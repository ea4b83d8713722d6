"""tests/python/readme_test.py: the README's Python quick start runs as
written, in a scratch folder holding runs/pinball-quick-seed1.h5 (made by a
tiny `sbb run`, as tests/docs/doc_commands_test.py makes it for the CLI
examples; tests/docs runs only the shell blocks)."""

import os
import re
import subprocess
import sys
import unittest

from support import BINARY_DIR, SOURCE_DIR, sbb, scratch


def quick_start():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    section = text[text.index("## Python"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


class ReadmeTest(unittest.TestCase):
    def test_python_quick_start(self):
        code = quick_start()
        self.assertIn("import sbb_testbed", code)
        self.assertEqual(len(code.strip().splitlines()), 5, "the quick start is five lines")
        d = scratch(self)
        os.makedirs(os.path.join(d, "runs"))
        sbb("run", "-q", "-c", os.path.join(SOURCE_DIR, "experiments/pinball/quick.toml"),
            "--generations", "1", "--set", "sbb.psize=12", "--set", "sbb.pgap=4", "--set", "sbb.hsize=12",
            "--set", "sbb.hgap=6", "--set", "evaluation.validation=5", "--set", "evaluation.test=5",
            "--out", os.path.join(d, "runs", "pinball-quick-seed1.h5"))
        code += "\nassert frame.ndim == 3 and frame.shape[2] == 3\nassert 0 <= action < 5\nprint('ok')\n"
        env = {**os.environ, "PYTHONPATH": os.path.join(os.path.abspath(BINARY_DIR), "python")}  # the README's line
        p = subprocess.run([sys.executable, "-c", code], cwd=d, env=env, capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), "ok")


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""tests/docs/arrows_test.py: checks the tree against the allowed arrows of
docs/design.md ("Arrows"): every `#include "..."` of the project's sources,
every library a CMakeLists.txt links (target_link_libraries and the LIBS of
sbb_add_test, sbb_add_bench, sbb_add_fuzzer) and every engine, MPI or HDF5
header must go from a folder to one its row of the table names. Fails
naming the file and line of each arrow outside the list, of each source in
a folder the table does not name, and of a cycle in the table itself.

    arrows_test.py SOURCE_DIR    check the tree
    arrows_test.py --self-test   check this checker on fake trees

The table is read from docs/design.md, so the list is written once.
"""

import os
import re
import sys
import tempfile

SOURCE_EXT = (".h", ".hpp", ".cpp", ".cc", ".c")
# Keywords of the link commands that are not libraries.
LINK_KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "LINK_PUBLIC", "LINK_PRIVATE",
                 "LINK_INTERFACE_LIBRARIES", "debug", "optimized", "general"}
# The project's functions that define a target: name is the first argument.
TARGET_DEFINERS = ("add_library", "add_executable", "sbb_add_test", "sbb_add_bench",
                   "sbb_add_fuzzer", "pybind11_add_module")


class Table:
    """The allowed arrows: folder -> the folders it may use; and the external
    headers (by name prefix) -> the folders that may include them."""

    def __init__(self, arrows, externals):
        self.arrows = arrows          # {"sbb/": {"base/"}, ...}
        self.externals = externals    # [(prefix, {"physics/", ...}), ...]

    def module(self, path):
        """The folder of the table that owns `path` (the longest match), or None."""
        best = None
        for m in self.arrows:
            if (path + "/").startswith(m) and (best is None or len(m) > len(best)):
                best = m
        return best


def cells(row):
    return [c.strip() for c in row.strip().strip("|").split("|")]


def folders(cell):
    return set(re.findall(r"`([^`]+/)`", cell))


def read_table(design_md):
    """Parses the tables under '### Arrows' and '### External headers'."""
    text = open(design_md, encoding="utf-8").read()

    def section_rows(title):
        m = re.search(r"^### " + re.escape(title) + r"\s*$(.*?)(?=^#|\Z)", text, re.M | re.S)
        if not m:
            raise SystemExit(f"{design_md}: no section '### {title}'")
        rows = [line for line in m.group(1).splitlines() if line.startswith("|")]
        return [cells(r) for r in rows[2:]]  # past the header and the rule

    arrows = {}
    for c in section_rows("Arrows"):
        (frm,) = folders(c[0]) or {None}
        if frm is None:
            raise SystemExit(f"{design_md}: an Arrows row without a `folder/`: {c}")
        arrows[frm] = folders(c[1])
    externals = []
    for c in section_rows("External headers"):
        for name in re.findall(r"`<([^`>]+)>`", c[0]):
            externals.append((name.removesuffix("..."), folders(c[1])))
    return Table(arrows, externals)


def table_cycles(table):
    """Problems of the table itself: unknown folders, cycles."""
    problems = []
    for frm, tos in sorted(table.arrows.items()):
        for to in sorted(tos):
            if to not in table.arrows:
                problems.append(f"docs/design.md: {frm} -> {to}: {to} has no row")
    state = {}

    def visit(m, stack):
        state[m] = 1
        for to in sorted(table.arrows.get(m, ())):
            if state.get(to) == 1:
                cyc = stack[stack.index(to):] + [to] if to in stack else [m, to]
                problems.append("docs/design.md: the arrows make a cycle: " + " -> ".join(cyc))
            elif to in table.arrows and state.get(to) is None:
                visit(to, stack + [to])
        state[m] = 2

    for m in sorted(table.arrows):
        if state.get(m) is None:
            visit(m, [m])
    return problems


def source_files(root):
    for d, dirs, files in os.walk(root):
        rel = os.path.relpath(d, root)
        dirs[:] = sorted(x for x in dirs
                         if not x.startswith(".") and not (rel == "." and x.startswith("build"))
                         and x != "__pycache__")
        for f in sorted(files):
            p = os.path.normpath(os.path.join(rel, f))
            if f.endswith(SOURCE_EXT) or f == "CMakeLists.txt":
                yield p


def cmake_calls(text):
    """(command, [(argument, line)]) for every command call of a CMake file."""
    text_no_comments = re.sub(r"#[^\n]*", lambda m: " " * len(m.group(0)), text)
    for m in re.finditer(r"\b([A-Za-z_][A-Za-z0-9_]*)\s*\(", text_no_comments):
        depth, i = 1, m.end()
        while i < len(text_no_comments) and depth:
            depth += {"(": 1, ")": -1}.get(text_no_comments[i], 0)
            i += 1
        args = []
        for a in re.finditer(r'"[^"]*"|[^\s()]+', text_no_comments[m.end():i - 1]):
            line = text_no_comments.count("\n", 0, m.end() + a.start()) + 1
            args.append((a.group(0), line))
        yield m.group(1), args


def linked_libraries(command, args):
    """The libraries a call links, with their lines."""
    if command == "target_link_libraries":
        return [(a, n) for a, n in args[1:] if a not in LINK_KEYWORDS]
    if command in ("sbb_add_test", "sbb_add_bench", "sbb_add_fuzzer"):
        out, on = [], False
        for a, n in args[1:]:
            if re.fullmatch(r"[A-Z_]+", a):
                on = a == "LIBS"
            elif on:
                out.append((a, n))
        return out
    return []


def check(root):
    """Every problem of the tree at `root`, as 'FILE:LINE: message'."""
    table = read_table(os.path.join(root, "docs", "design.md"))
    problems = table_cycles(table)
    files = list(source_files(root))

    targets = {}  # target name -> folder module
    for p in files:
        if os.path.basename(p) != "CMakeLists.txt":
            continue
        for command, args in cmake_calls(open(os.path.join(root, p), encoding="utf-8").read()):
            if command in TARGET_DEFINERS and args:
                targets[args[0][0]] = table.module(os.path.dirname(p) or ".")

    unlisted = set()
    for p in files:
        frm = table.module(os.path.dirname(p) if os.path.basename(p) == "CMakeLists.txt" else p)
        if frm is None:
            if os.path.dirname(p) and os.path.dirname(p) not in unlisted:
                unlisted.add(os.path.dirname(p))
                problems.append(f"{p}:1: {os.path.dirname(p)}/ is in no row of docs/design.md's "
                                "Arrows table")
            continue
        allowed = table.arrows[frm] | {frm}
        text = open(os.path.join(root, p), encoding="utf-8", errors="replace").read()
        if os.path.basename(p) == "CMakeLists.txt":
            for command, args in cmake_calls(text):
                for lib, n in linked_libraries(command, args):
                    to = targets.get(lib)
                    if to is not None and to not in allowed:
                        problems.append(f"{p}:{n}: links {lib} ({to}): {frm} -> {to} is not an "
                                        "allowed arrow (docs/design.md, Arrows)")
            continue
        for n, line in enumerate(text.splitlines(), 1):
            m = re.match(r'\s*#\s*include\s*"([^"]+)"', line)
            if m:
                to = table.module(m.group(1))
                if to is not None and to not in allowed:
                    problems.append(f"{p}:{n}: includes \"{m.group(1)}\": {frm} -> {to} is not an "
                                    "allowed arrow (docs/design.md, Arrows)")
                continue
            m = re.match(r"\s*#\s*include\s*<([^>]+)>", line)
            if m:
                for prefix, where in table.externals:
                    if m.group(1).startswith(prefix) and not any(
                            (p + "/").startswith(w) for w in where):
                        problems.append(f"{p}:{n}: includes <{m.group(1)}>, which only "
                                        f"{', '.join(sorted(where))} may include "
                                        "(docs/design.md, External headers)")
    return problems


# --- the checker's own test ----------------------------------------------------

FAKE_DESIGN = """# Design

### Arrows

| folder | may include and link |
|---|---|
| `base/` | |
| `sbb/` | `base/` |
| `tests/` | `base/`, `sbb/` |

### External headers

| header | only in |
|---|---|
| `<box2d/...>` | `tests/` |
"""


def fake_tree(files):
    d = tempfile.mkdtemp(prefix="arrows-selftest-")
    for path, text in files.items():
        os.makedirs(os.path.join(d, os.path.dirname(path)), exist_ok=True)
        with open(os.path.join(d, path), "w", encoding="utf-8") as f:
            f.write(text)
    return d


def self_test():
    good = {
        "docs/design.md": FAKE_DESIGN,
        "base/CMakeLists.txt": "add_library(sbb_base x.cpp)\n",
        "base/x.h": "#pragma once\n#include <vector>\n",
        "sbb/CMakeLists.txt": "add_library(sbb_core a.cpp)\ntarget_link_libraries(sbb_core\n"
                              "  PUBLIC sbb_base PRIVATE m)\n",
        "sbb/a.h": '#include "base/x.h"\n',
        "tests/CMakeLists.txt": "sbb_add_test(t SOURCES t.cpp LIBS sbb_core sbb_base)\n",
        "tests/t.cpp": '#include <box2d/box2d.h>\n#include "sbb/a.h"\n',
    }
    failures = []

    def expect(name, files, wanted):
        got = check(fake_tree(files))
        if sorted(got) != sorted(wanted):
            failures.append(f"{name}: expected {wanted}, got {got}")

    expect("a clean tree", good, [])
    bad_include = dict(good)
    bad_include["base/x.h"] = '#pragma once\n#include "sbb/a.h"\n'
    expect("an include against the arrows", bad_include,
           ['base/x.h:2: includes "sbb/a.h": base/ -> sbb/ is not an allowed arrow '
            "(docs/design.md, Arrows)"])
    bad_link = dict(good)
    bad_link["base/CMakeLists.txt"] = ("add_library(sbb_base x.cpp)\n# a comment: sbb_core\n"
                                       "target_link_libraries(sbb_base\n  PRIVATE sbb_core)\n")
    expect("a link against the arrows", bad_link,
           ["base/CMakeLists.txt:4: links sbb_core (sbb/): base/ -> sbb/ is not an allowed "
            "arrow (docs/design.md, Arrows)"])
    bad_test_link = dict(good)
    bad_test_link["base/CMakeLists.txt"] = ("add_library(sbb_base x.cpp)\n"
                                            "sbb_add_test(bt SOURCES b.cpp LIBS sbb_base sbb_core)\n")
    expect("a test's LIBS against the arrows", bad_test_link,
           ["base/CMakeLists.txt:2: links sbb_core (sbb/): base/ -> sbb/ is not an allowed "
            "arrow (docs/design.md, Arrows)"])
    engine = dict(good)
    engine["sbb/a.cpp"] = '#include "sbb/a.h"\n\n#include <box2d/box2d.h>\n'
    expect("an engine header outside its folders", engine,
           ["sbb/a.cpp:3: includes <box2d/box2d.h>, which only tests/ may include "
            "(docs/design.md, External headers)"])
    unlisted = dict(good)
    unlisted["tools/u.cpp"] = "int main() {}\n"
    expect("a folder with no row", unlisted,
           ["tools/u.cpp:1: tools/ is in no row of docs/design.md's Arrows table"])
    cycle = dict(good)
    cycle["docs/design.md"] = FAKE_DESIGN.replace("| `base/` | |", "| `base/` | `sbb/` |")
    expect("a cycle in the table", cycle,
           ["docs/design.md: the arrows make a cycle: base/ -> sbb/ -> base/"])
    for f in failures:
        print("FAIL", f)
    print(f"self-test: {7 - len(failures)} of 7 cases pass")
    return 1 if failures else 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    print(f"arrows: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""tests/docs/function_length_test.py: no function of the project's sources
longer than 80 lines, unless a comment says why it must stay whole (issue
19: "no function longer than a screen").

A function's length is the number of lines from the line of its name to the
line of its closing brace, both counted. Lambdas and local classes count as
part of the function around them; the member functions of a class count
one by one. The folders checked are those of the library, the programs,
the Python module, the fuzzers and the benchmarks (FOLDERS below); tests/
is not (a GoogleTest case reads best as one story).

A function may stay longer when a comment between the end of the previous
declaration and its opening brace (usually the last line of the comment
above it) says why:

    // whole: straight-line code emitting one instruction per step; split,
    // it would only pass the same eight registers around.
    void emit_program(...) {

`// whole:` must be followed by a reason (at least three words).

The scan is a simple one: comments, string and character literals (raw
strings too) and preprocessor lines are blanked, then braces are matched.
A `{` outside any function opens a function body when the text before it
(since the previous `;`, `{` or `}`) has a parameter list and ends like a
signature (`)`, `const`, `noexcept`, `override`, `-> type`, ...); a
namespace, class, struct, union or `extern "C"` block is looked into; any
other brace (an enum, an initializer) is skipped whole.

    function_length_test.py SOURCE_DIR    check the tree
    function_length_test.py --self-test   check this checker on fake files
"""

import os
import re
import sys
import tempfile

LIMIT = 80
FOLDERS = ("base", "sbb", "worlds", "physics", "baselines", "runfile", "experiments", "python",
           "fuzz", "bench")
SOURCE_EXT = (".h", ".hpp", ".cpp", ".cc")
WHOLE = re.compile(r"//[ \t]*whole:[ \t]*(\S+(?:[ \t]+\S+){2,})")
# Words that may end a function's signature after its parameter list.
SIGNATURE_TAIL = re.compile(
    r"\)\s*(?:(?:const|volatile|noexcept(?:\s*\([^()]*\))?|override|final|mutable|"
    r"&&?|try|constexpr)\s*)*(?:->\s*[^;{}=]+)?$")
CONTAINER = re.compile(
    r"(?:^|[\s;}])(?:namespace\b[\w\s:]*|(?:class|struct|union)\b[^;(){}=]*|extern\s*)$")


def blank(text):
    """`text` with comments, literals and preprocessor lines turned to spaces
    (newlines kept, so offsets and line numbers stay)."""
    out = list(text)
    i, n = 0, len(text)

    def wipe(a, b):
        for k in range(a, b):
            if out[k] != "\n":
                out[k] = " "

    at_line_start = True
    while i < n:
        c = text[i]
        if at_line_start and c == "#":  # a preprocessor line, with its continuations
            j = i
            while j < n and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            wipe(i, min(j, n))
            i = j
            continue
        if c == "\n":
            at_line_start = True
            i += 1
            continue
        if not c.isspace():
            at_line_start = False
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            wipe(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            wipe(i, j)
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum()
                                                                     or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]{0,16})\(', text[i:])
            if not m:
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i + m.end())
            j = n if end < 0 else end + len(m.group(1)) + 2
            wipe(i, j)
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            wipe(i, min(j + 1, n))
            i = j + 1
        else:
            i += 1
    return "".join(out)


def matching(code, i):
    """The offset of the `}` that closes the `{` at `i`."""
    depth = 0
    for j in range(i, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def function_name(header):
    for m in re.finditer(r"(~?[A-Za-z_][\w:]*(?:\s*<[^(){};]*>)?|operator\s*[^\s(\w]+|"
                         r"operator\s*\(\))\s*\(", header):
        name = m.group(1)
        if name.split("::")[-1] in ("template", "alignas", "decltype", "requires", "noexcept",
                                    "sizeof", "if", "for", "while", "switch", "return"):
            continue
        return re.sub(r"\s+", "", name), m.start(1)
    m = re.search(r"\[[^\]]*\]\s*\(", header)
    return "(lambda)", (m.start() if m else 0)


def functions(text):
    """(name, first line, last line, the text from the previous declaration to
    the opening brace) of every function defined in `text`."""
    code = blank(text)
    found = []

    def scan(lo, hi):
        header_start = lo
        i = lo
        while i < hi:
            c = code[i]
            if c in ";}":
                header_start = i + 1
            elif c == "{":
                header = code[header_start:i].strip()
                flat = re.sub(r"\s+", " ", header)
                close = matching(code, i)
                if CONTAINER.search(" " + flat) and "(" not in flat.split("{")[-1] \
                        or re.fullmatch(r"(?:.*\s)?extern", flat):
                    scan(i + 1, close)
                elif "(" in flat and (SIGNATURE_TAIL.search(flat) or re.search(r"\)\s*:.*\}$", flat)):
                    name, at = function_name(code[header_start:i])
                    first = code.count("\n", 0, header_start + at) + 1
                    last = code.count("\n", 0, close) + 1
                    found.append((name, first, last, text[header_start:i]))
                elif re.search(r"\)\s*:", flat) and re.search(r"[\w>]$", flat):
                    i = close + 1  # a member's brace initializer in a constructor's list
                    continue
                i = close
                header_start = close + 1
            i += 1

    scan(0, len(code))
    return found


def check(root):
    problems = []
    for folder in FOLDERS:
        for d, dirs, files in os.walk(os.path.join(root, folder)):
            dirs[:] = sorted(x for x in dirs if not x.startswith("."))
            for f in sorted(files):
                if not f.endswith(SOURCE_EXT):
                    continue
                path = os.path.join(d, f)
                rel = os.path.relpath(path, root)
                text = open(path, encoding="utf-8", errors="replace").read()
                for name, first, last, before in functions(text):
                    length = last - first + 1
                    if length > LIMIT and not WHOLE.search(before):
                        problems.append(f"{rel}:{first}: {name} is {length} lines (over {LIMIT}): "
                                        "split it into named steps, or say why it must stay "
                                        "whole in a `// whole: <reason>` comment above it")
    return problems


# --- the checker's own test ----------------------------------------------------

def body(lines, indent="  "):
    return "".join(f"{indent}x += {k};\n" for k in range(lines))


def self_test():
    failures = []

    def expect(name, text, wanted):
        d = tempfile.mkdtemp(prefix="function-length-selftest-")
        os.makedirs(os.path.join(d, "sbb"))
        with open(os.path.join(d, "sbb", "a.cpp"), "w", encoding="utf-8") as f:
            f.write(text)
        got = [p.split(" (over")[0] for p in check(d)]
        if got != wanted:
            failures.append(f"{name}: expected {wanted}, got {got}")

    # 80 lines: the name's line, 78 statements, the closing brace.
    at_limit = "int f(int x) {\n" + body(78) + "}\n"
    over = "int g(int x) {\n" + body(79) + "}\n"
    expect("a function of 80 lines", at_limit, [])
    expect("a function of 81 lines", over, ["sbb/a.cpp:1: g is 81 lines"])
    expect("exempt with a reason", "// The table.\n// whole: one straight table of cases.\n"
           + over, [])
    expect("exempt without a reason", "// whole:\n" + over, ["sbb/a.cpp:2: g is 81 lines"])
    expect("a reason that belongs to the previous function",
           "// whole: one straight table of cases.\nint f() { return 1; }\n" + over,
           ["sbb/a.cpp:3: g is 81 lines"])
    expect("braces in comments and literals",
           "int g(int x) {\n  // }\n  /* } */ const char* s = \"}\";\n  char c = '}';\n"
           "  auto r = R\"x(}\n)\")x\";\n" + body(79) + "}\n",
           ["sbb/a.cpp:1: g is 86 lines"])
    expect("a multi-line signature counts from the name",
           "template <typename T>\nstatic std::vector<T>\nns::Kind::h(const T& a,\n"
           "            int b) const noexcept {\n" + body(78) + "}\n",
           ["sbb/a.cpp:3: ns::Kind::h is 81 lines"])
    expect("members of a class in a namespace, one by one",
           "namespace a {\nnamespace {\nstruct S : B {\n  int m() const override {\n"
           + body(40, "    ") + "  }\n  int n() {\n" + body(79, "    ") + "  }\n};\n}\n}\n",
           ["sbb/a.cpp:46: n is 81 lines"])
    expect("a constructor with brace initializers",
           "S::S(int a) : a_{a}, b_(a), c_{} {\n" + body(79) + "}\n",
           ["sbb/a.cpp:1: S::S is 81 lines"])
    expect("a lambda is part of its function, an initializer is no function",
           "const int kT[] = {\n" + body(90, "") + "};\nenum class E {\n" + body(90, "")
           + "};\nvoid k() {\n  auto l = [&](int y) {\n" + body(79) + "  };\n}\n",
           ["sbb/a.cpp:185: k is 83 lines"])
    expect("a preprocessor line with a brace",
           "#define OPEN {\nint f(int x) {\n#if A\n  x = 1;\n#endif\n" + body(40) + "}\n", [])
    for f in failures:
        print("FAIL", f)
    print(f"self-test: {11 - len(failures)} of 11 cases pass")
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
    print(f"function length: {len(problems)} function(s) over {LIMIT} lines without a reason")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

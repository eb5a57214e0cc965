#!/usr/bin/env python3
"""Sampled mutation: mutants that no one chose, planted at seeded random sites.

Where the curated list (mutants/*.patch, run.py) plants the bugs someone thought of, this
samples sites from every candidate in solver/, api/ and service/ and applies a standard
operator there:

  relational   <  <=  >  >=  ==  !=   each to its boundary or opposite (< to <=, == to !=)
  arithmetic   + - * /  and  += -= *= /=   (+ and - swapped, * and /)
  constant     a number literal +1, -1 or x10 (one of the three, by seed)
  negation     true and false swapped, a ! dropped, an if/while condition negated
  delete       an expression statement that fills its line removed
  swap-args    two neighbouring arguments of a call on one line swapped

A site is (file, line, column, operator); every site of every file is a candidate, and the
sample is uniform over sites (a file or layer weighs what its code weighs). The candidates
are sorted and shuffled with random.Random(SEED), so a SEED and a tree give the same
mutants. A mutant that does not compile is replaced by the next site in that order (counted
and listed), so that COUNT mutants really run. The tokenising is light: comments, string and
character literals are blanked before matching; #-lines, static_assert and lines that only
declare (no initialiser, no call) give no site.

Each mutant is handed to run.py's runner (scratch tree, one build dir reused, timeouts)
with the suites that cover its file: unit_tests then service_tests for solver/ and api/;
service_tests then the ctest integration, hostile and CLI tests for service/ (unit_tests
does not link service/). Mutants run one at a time. docs/testing.md has the last score.
"""
import argparse
import difflib
import os
import random
import re
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ left in the tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run  # noqa: E402  (the harness: scratch tree, builds, suites)

LAYERS = ("solver", "api", "service")
OPERATORS = ("relational", "arithmetic", "constant", "negation", "delete", "swap-args")
# ctest tests that drive the real server or CLI; lint, type checks and docs build no C++.
SERVICE_CTEST = r"^(integration_|hostile_|cli_end_to_end$)"
SERVICE_CTEST_EXCLUDE = r"^integration_(node_modules|openapi_lint|dashboard_types)$"


# ------------------------------------------------------------------------- tokenising

def blank_non_code(text):
    """text with comments, string and character literals (raw strings too) replaced by
    spaces, newlines kept, so that columns and lines still match the source."""
    out = list(text)
    i, n = 0, len(text)

    def blank(a, b):
        for j in range(a, b):
            if out[j] != "\n":
                out[j] = " "

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(i, j)
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            blank(i, j)
            i = j
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and not (i and text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            blank(i + 1, j)
            i = j
        elif c == '"' or (c == "'" and not (i and text[i - 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            blank(i, min(j + 1, n))
            i = j + 1
        else:
            i += 1
    return "".join(out)


TYPE_QUALIFIERS = r"(?:(?:const|constexpr|static|inline|unsigned|long|volatile|mutable|extern)\s+)*"
DECLARATION = re.compile(TYPE_QUALIFIERS + r"[A-Za-z_][\w:]*(?:<.*>)?[\s&*]+[A-Za-z_]\w*\s*"
                         r"(?:=|\{|\(|;|\[|,|\)|$)")
STATEMENT_KEYWORDS = {"return", "using", "typedef", "namespace", "struct", "class", "enum",
                      "template", "friend", "public", "private", "protected", "case", "default",
                      "else", "do", "for", "while", "switch", "try", "catch", "goto"}
CALL_KEYWORDS = {"if", "while", "for", "switch", "return", "sizeof", "catch", "alignof",
                 "decltype", "static_cast", "noexcept", "static_assert", "defined"}
ARGUMENT_DECLARATION = re.compile(r"^(?:const\s+)?[\w:]+(?:<[^()]*>)?(?:\s*[&*]+\s*|\s+)\w+$")
NUMBER = re.compile(r"(?<![\w.])(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?([uUlLfF]*)(?![\w.'])")


def only_declares(code):
    """A declaration with nothing to mutate: no initialiser, no call (a prototype, a member)."""
    s = code.strip()
    return bool(DECLARATION.match(s)) and "=" not in s and not re.search(r"\w\s*\(.*\(", s) \
        and not s.endswith("{") and ("(" not in s or ARGUMENT_DECLARATION_LIST.match(s))


ARGUMENT_DECLARATION_LIST = re.compile(r"^[^(]*\(([^()]*)\)[^()]*$")


def matching_paren(code, open_at):
    depth = 0
    for j in range(open_at, len(code)):
        if code[j] in "([{":
            depth += 1
        elif code[j] in ")]}":
            depth -= 1
            if depth == 0:
                return j
    return -1


def split_arguments(code, open_at, close_at):
    """[(start, end)] of the top-level, comma-separated arguments between the parentheses."""
    spans, depth, start = [], 0, open_at + 1
    for j in range(open_at + 1, close_at):
        if code[j] in "([{":
            depth += 1
        elif code[j] in ")]}":
            depth -= 1
        elif code[j] == "," and depth == 0:
            spans.append((start, j))
            start = j + 1
    spans.append((start, close_at))
    return spans


def beside_string(src, start, end):
    left, right = src[:start].rstrip(), src[end:].lstrip()
    return left.endswith('"') or right.startswith('"')


def balanced(code):
    return all(code.count(a) == code.count(b) for a, b in ("()", "[]", "{}"))


# ------------------------------------------------------------------------- sites

class Site:
    """One candidate: the operator at (file, line, column), and how to apply it."""

    def __init__(self, path, line, col, operator, variants):
        self.path, self.line, self.col, self.operator = path, line, col, operator
        self.variants = variants  # [(description, new line)]

    def key(self):
        return (self.path, self.line, self.col, self.operator)


def line_sites(path, number, src, code, previous_code):
    """The sites of one source line (src) and its blanked twin (code)."""
    stripped = code.strip()
    if not stripped or stripped.startswith("#") or "static_assert" in code or \
            only_declares(code):
        return []
    sites = []

    def add(col, operator, variants):
        variants = [(d, s) for d, s in variants if s != src]
        if variants:
            sites.append(Site(path, number, col, operator, variants))

    def replace(a, b, new):
        return src[:a] + new + src[b:]

    for m in re.finditer(r"(?<![<>=!])(==|!=|<=|>=)(?![=>])|(?<=\s)(<|>)(?=\s)", code):
        op = m.group(0)
        new = {"<": "<=", "<=": "<", ">": ">=", ">=": ">", "==": "!=", "!=": "=="}[op]
        add(m.start(), "relational", [(f"{op} -> {new}", replace(m.start(), m.end(), new))])

    for m in re.finditer(r"(?<=\s)([-+*/])(?=\s)|(?<![-+*/<>=!&|^%])([-+*/])=(?!=)", code):
        op = m.group(0)
        if op == "+" and beside_string(src, m.start(), m.end()):
            continue  # a string concatenation: "a" - b does not compile
        new = op.translate(str.maketrans("+-*/", "-+/*"))
        add(m.start(), "arithmetic", [(f"{op} -> {new}", replace(m.start(), m.end(), new))])

    for m in NUMBER.finditer(code):
        whole, exponent, suffix = m.group(1), m.group(2) or "", m.group(3)
        floating = "." in whole or exponent or "f" in suffix.lower()
        value = float(whole + exponent) if floating else int(whole)
        changed = [("+1", value + 1), ("-1", value - 1)] + ([("x10", value * 10)] if value else [])
        variants = []
        for how, v in changed:
            text = repr(float(v)) if floating else str(v)
            if not floating and v < 0 and "u" in suffix.lower():
                continue
            variants.append((f"{m.group(0)} {how}", replace(m.start(), m.end(), text + suffix)))
        add(m.start(), "constant", variants)

    for m in re.finditer(r"\b(true|false)\b", code):
        new = "false" if m.group(1) == "true" else "true"
        add(m.start(), "negation", [(f"{m.group(1)} -> {new}", replace(m.start(), m.end(), new))])
    for m in re.finditer(r"!(?!=)(?=[\w(])", code):
        add(m.start(), "negation", [("! dropped", replace(m.start(), m.end(), ""))])
    for m in re.finditer(r"\b(if|while)\s*\(", code):
        open_at = m.end() - 1
        close_at = matching_paren(code, open_at)
        if close_at > 0 and ";" not in code[open_at:close_at]:  # not an if with initialiser
            cond = src[open_at + 1:close_at]
            add(m.start(), "negation",
                [(f"{m.group(1)} condition negated", replace(open_at + 1, close_at, f"!({cond})"))])

    first_word = re.match(r"[A-Za-z_]\w*", stripped)
    prev = previous_code.strip()
    if stripped.endswith(";") and balanced(code) and (not prev or prev[-1] in ";{}:") and \
            not (first_word and first_word.group(0) in STATEMENT_KEYWORDS) and \
            not DECLARATION.match(stripped) and stripped not in ("break;", "continue;") and \
            not stripped.startswith(("}", "{", ")")):
        indent = src[:len(src) - len(src.lstrip())]
        add(len(indent), "delete", [("statement deleted", indent + "\n" if src.endswith("\n")
                                      else indent)])

    for m in re.finditer(r"\b([A-Za-z_][\w:]*)\s*(?:<[^()<>]*>)?\s*\(", code):
        if m.group(1).split("::")[-1] in CALL_KEYWORDS:
            continue
        open_at = m.end() - 1
        close_at = matching_paren(code, open_at)
        if close_at < 0:
            continue
        spans = split_arguments(code, open_at, close_at)
        args = [src[a:b] for a, b in spans]
        if len(args) < 2 or any(ARGUMENT_DECLARATION.match(a.strip()) for a in args):
            continue
        variants = []
        for i in range(len(args) - 1):
            (a0, a1), (b0, b1) = spans[i], spans[i + 1]
            x, y = src[a0:a1], src[b0:b1]
            if x.strip() == y.strip():
                continue
            # keep each argument's own leading space where it was
            lx, ly = len(x) - len(x.lstrip()), len(y) - len(y.lstrip())
            new = src[:a0] + x[:lx] + y.strip() + src[a1:b0] + y[:ly] + x.strip() + src[b1:]
            variants.append((f"arguments {i + 1} and {i + 2} of {m.group(1)} swapped", new))
        add(m.start(), "swap-args", variants)
    return sites


def source_files(root):
    files = []
    for layer in LAYERS:
        for top, _, names in os.walk(os.path.join(root, layer)):
            files += [os.path.relpath(os.path.join(top, f), root) for f in names
                      if f.endswith((".cpp", ".h"))]
    return sorted(files)


def all_sites(root):
    sites = []
    for rel in source_files(root):
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            text = f.read()
        src_lines = text.splitlines(keepends=True)
        code_lines = blank_non_code(text).splitlines(keepends=True)
        previous = ""
        for i, (src, code) in enumerate(zip(src_lines, code_lines), 1):
            sites += line_sites(rel, i, src, code, previous)
            if code.strip():
                previous = code
    return sorted(sites, key=Site.key)


def changed_lines(since):
    """(path, line) of every line of the layers that `git diff SINCE` adds or changes."""
    diff = subprocess.run(["git", "diff", "-U0", since, "--", *LAYERS], cwd=run.REPO,
                          check=True, capture_output=True, text=True).stdout
    lines, path = set(), None
    for row in diff.splitlines():
        if row.startswith("+++ "):
            path = row[len("+++ b/"):] if row.startswith("+++ b/") else None  # None: deleted
        elif row.startswith("@@") and path:
            start, _, count = row.split(" ")[2][1:].partition(",")  # "+START[,COUNT]"
            lines.update((path, int(start) + k) for k in range(int(count or 1)))
    return lines


def seeded_order(sites, seed):
    order = list(sites)
    random.Random(seed).shuffle(order)
    return order


def as_mutant(site, seed, root):
    """run.Mutant with the site's patch in memory; the variant chosen by seed and site."""
    chooser = random.Random(f"{seed}:{site.path}:{site.line}:{site.col}:{site.operator}")
    how, new_line = chooser.choice(site.variants)
    with open(os.path.join(root, site.path), encoding="utf-8") as f:
        lines = f.read().splitlines(keepends=True)
    old_line = lines[site.line - 1]
    mutated = lines[:site.line - 1] + [new_line] + lines[site.line:]
    diff = "".join(difflib.unified_diff(lines, mutated, f"a/{site.path}", f"b/{site.path}", n=1))
    layer = site.path.split("/")[0]
    name = f"{site.path}:{site.line} {site.operator}"
    m = run.Mutant(name=name, path="", summary=how, files=[site.path],
                   patch_text=f"diff --git a/{site.path} b/{site.path}\n" + diff)
    m.one_line = f"-{old_line.rstrip()}\n+{new_line.rstrip()}" if new_line.strip() \
        else f"-{old_line.rstrip()}"
    if layer == "service":
        m.suites = ["service_tests"]
        m.targets = ["service_tests", "buoyplan"]
        m.ctest = (SERVICE_CTEST, SERVICE_CTEST_EXCLUDE)
    else:
        m.suites = list(run.SUITES)
    return m


# ------------------------------------------------------------------------- main

def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--count", type=int, default=60)
    parser.add_argument("--only", nargs="*", metavar="FILE:LINE|#POSITION",
                        help="run only these sites (every one on a FILE:LINE) or positions of "
                             "the seeded order: survivors after a fix, or the rest of a sample")
    parser.add_argument("--start", type=int, default=0, metavar="POSITION",
                        help="begin at this position of the seeded order (a second runner, "
                             "with its own --scratch, can take the sample's later part)")
    parser.add_argument("--changed-since", metavar="REV",
                        help="sample only the lines that `git diff REV` adds or changes (what a "
                             "change put in, before it lands)")
    parser.add_argument("--list", action="store_true",
                        help="print the sample's mutants and their diffs, run nothing")
    parser.add_argument("--scratch", default=os.environ.get("MUTATE_DIR"))
    parser.add_argument("--jobs", type=int, default=int(os.environ.get("JOBS", 1)))
    parser.add_argument("--no-baseline", action="store_true",
                        help="skip running the suites on the unmutated tree first")
    parser.add_argument("--tests-at", metavar="COMMIT",
                        help="run the unit and service suites as they were at COMMIT (a first "
                             "run's score, after tests were added)")
    parser.add_argument("--timeout-factor", type=float, default=3.0,
                        help="a suite run longer than this times its unmutated time is a hang "
                             "(killed)")
    args = parser.parse_args()

    runner = None
    if not args.list:  # the sites of the scratch copy: the worktree may change during the run
        runner = run.Runner(args.scratch, args.jobs, timeout=1800, tests_at=args.tests_at)
        runner.prepare(baseline=not args.no_baseline, targets=(*run.SUITES, "buoyplan"),
                       ctest=(SERVICE_CTEST, SERVICE_CTEST_EXCLUDE))
        runner.timeout_factor = args.timeout_factor
    root = runner.src_root if runner else run.REPO
    sites = all_sites(root)
    if args.changed_since:
        changed = changed_lines(args.changed_since)
        sites = [s for s in sites if (s.path, s.line) in changed]
    order = seeded_order(sites, args.seed)
    per_layer = {l: sum(1 for s in sites if s.path.startswith(l + "/")) for l in LAYERS}
    per_operator = {o: sum(1 for s in sites if s.operator == o) for o in OPERATORS}
    run.log(f"{len(sites)} candidate sites (uniform over sites): " +
            ", ".join(f"{l} {n}" for l, n in per_layer.items()) + "; " +
            ", ".join(f"{o} {n}" for o, n in per_operator.items()))
    run.log(f"seed {args.seed}, count {args.count}")
    mutants = ((i, as_mutant(s, args.seed, root)) for i, s in enumerate(order) if i >= args.start)
    if args.only:
        wanted = set(args.only)
        mutants = ((i, m) for i, m in mutants
                   if m.name.split(" ")[0] in wanted or f"#{i}" in wanted)
    if args.list:
        for _, (i, m) in zip(range(args.count), mutants):
            run.log(f"[#{i}] {m.name}: {m.summary}\n{m.one_line}")
        return 0

    results, not_built = [], []
    count = len(args.only) if args.only else args.count
    t0 = time.monotonic()
    for position, m in mutants:
        if len(results) == count:
            break
        start = time.monotonic()
        run.log(f"[{len(results) + 1}/{count}] #{position} {m.name}: {m.summary}\n{m.one_line}")
        status, how = runner.mutate_one(m)
        run.log(f"      {status.upper()}: {how} ({time.monotonic() - start:.0f} s)")
        done = len(results) + (status != "does not build")
        if done:
            spent = time.monotonic() - t0
            run.log(f"      {spent / 60:.1f} min so far; about {spent / done * count / 60:.0f} min "
                    f"for all {count} at this pace")
        if status == "does not build":
            not_built.append(m)
            continue
        results.append((m, status))
    return report(results, not_built, args.seed, time.monotonic() - t0)


def report(results, not_built, seed, seconds):
    killed = [m for m, s in results if s == "killed"]
    survived = [m for m, s in results if s == "survived"]
    other = [(m, s) for m, s in results if s not in ("killed", "survived")]
    run.log()
    run.log(f"seed {seed}: {len(results)} mutants run; did not build (replaced by the next "
            f"site): {len(not_built)}")
    for m in not_built:
        run.log(f"  not built: {m.name}: {m.summary}")
    for m, s in other:
        run.log(f"  {s}: {m.name}: {m.summary}")
    run.log(f"\nsurvived: {len(survived)}")
    for m in survived:
        run.log(f"--- {m.name}: {m.summary}\n{m.one_line}")
    scored = len(killed) + len(survived)
    score = f"{100.0 * len(killed) / scored:.0f} %" if scored else "none"
    run.log(f"\nkilled {len(killed)}, survived {len(survived)} of {scored}: {score} "
            f"({seconds / 60:.1f} min)")
    return 1 if survived or other else 0


if __name__ == "__main__":
    run.install_signal_handler()
    sys.exit(main())

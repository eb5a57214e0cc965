#!/usr/bin/env python3
"""Mutation testing of the fast suites: plant each committed bug, rebuild, see it caught.

Each mutant in tests/mutation/mutants/*.patch is one small change to the sources, with a
header that says what it breaks and which tests should catch it (format: README.md here).
In a scratch copy of the tree, with one build directory reused from mutant to mutant (so a
mutant costs an incremental build: one object and the links), the harness

  1. applies the mutant ("does not apply" when the tree moved away from it),
  2. builds unit_tests and service_tests ("does not build" when the mutant breaks the build),
  3. runs the mutant's listed test cases first, then, if they all pass, both whole suites,
  4. reports KILLED (some test failed, or the run timed out) or SURVIVED,
  5. puts the original files back.

It exits non-zero when the unmutated tree fails its suites, or a mutant survives, does not
apply or does not build, or a mutant listed as equivalent is killed (its reason is wrong).
Not part of CI: every mutant costs a build. docs/testing.md has the last score.
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MUTANTS_DIR = os.path.join(REPO, "tests", "mutation", "mutants")
SUITES = ("unit_tests", "service_tests")
# Directories the scratch copy keeps between runs rather than mirroring the repo: the build
# at its top, the integration tests' node tools (installed once by their ctest fixture).
SCRATCH_ONLY = ("build",)
SCRATCH_ONLY_ANYWHERE = ("node_modules",)


@dataclass
class Mutant:
    name: str
    path: str
    summary: str = ""
    catch: list = field(default_factory=list)  # (suite, doctest -tc filter)
    equivalent: str = ""  # why no test can tell it apart; "" for a mutant to be killed
    files: list = field(default_factory=list)
    patch_text: str = ""  # the patch itself, for a mutant made in memory (sample.py)
    suites: list = field(default_factory=lambda: list(SUITES))  # whole suites to run
    targets: list = field(default_factory=lambda: list(SUITES))  # what to build
    ctest: tuple = None  # (regex, exclude regex) of ctest tests to run after the suites


def read_mutant(path):
    m = Mutant(name=os.path.basename(path)[: -len(".patch")], path=path)
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("diff --git "):
                m.files.append(line.split()[2][2:])  # "a/solver/model.h" -> solver/model.h
            key, _, value = line.partition(":")
            value = value.strip()
            if key == "# Mutant":
                m.summary = value
            elif key == "# Catch":
                suite, _, filters = value.partition(" ")
                if suite not in SUITES or not filters.strip():
                    sys.exit(f"{path}: '# Catch: <{'|'.join(SUITES)}> <doctest filters>'")
                m.catch.append((suite, filters.strip()))
            elif key == "# Equivalent":
                m.equivalent = value
            elif key == "# Ctest":  # a fault of the page (web/): the browser test, not the suites
                m.ctest, m.suites, m.targets = (value, "^$"), [], ["buoyplan"]
    if not m.summary or not m.files:
        sys.exit(f"{path}: needs a '# Mutant: ...' line and a git diff")
    if not m.catch and not m.equivalent and not m.ctest:
        sys.exit(f"{path}: needs '# Catch:' or '# Ctest:' lines, or '# Equivalent: <why>'")
    return m


def log(text=""):
    print(text, flush=True)


def run(cmd, cwd, timeout, env=None):
    """(exit code or None on timeout, combined output, seconds)."""
    start = time.monotonic()
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, timeout=timeout, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, errors="replace")
        return p.returncode, p.stdout, time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else e.stdout
        return None, out or "", time.monotonic() - start


# ------------------------------------------------------------------------- scratch tree

def repo_files():
    out = subprocess.run(["git", "-C", REPO, "ls-files", "-z", "-co", "--exclude-standard"],
                         check=True, stdout=subprocess.PIPE).stdout.decode()
    return sorted(f for f in out.split("\0") if f and os.path.isfile(os.path.join(REPO, f)))


def same_content(a, b):
    if not os.path.isfile(b) or os.path.getsize(a) != os.path.getsize(b):
        return False
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def copy_file(src, dst):
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copyfile(src, dst)  # a fresh mtime: make rebuilds what depends on it
    shutil.copymode(src, dst)


def sync_tree(src_root):
    """Mirrors the repo's working tree (tracked and untracked files) into src_root. Only
    files whose content differs are written, so that the build stays incremental, and a
    file left mutated by an interrupted run is put back and rebuilt."""
    wanted = set(repo_files())
    for rel in wanted:
        src, dst = os.path.join(REPO, rel), os.path.join(src_root, rel)
        if not same_content(src, dst):
            copy_file(src, dst)
    for top, dirs, files in os.walk(src_root):
        rel_top = os.path.relpath(top, src_root)
        if rel_top == ".":
            dirs[:] = [d for d in dirs if d not in SCRATCH_ONLY]
        dirs[:] = [d for d in dirs if d not in SCRATCH_ONLY_ANYWHERE]
        for name in files:
            rel = os.path.normpath(os.path.join(rel_top, name))
            if rel not in wanted:
                os.remove(os.path.join(top, name))


def use_tests_from(src_root, commit):
    """Replaces the scratch tree's test suites by those of an earlier commit."""
    for d in ("tests/unit", "tests/service"):
        shutil.rmtree(os.path.join(src_root, d), ignore_errors=True)
    archive = subprocess.run(["git", "-C", REPO, "archive", commit, "tests/unit",
                              "tests/service"], check=True, stdout=subprocess.PIPE).stdout
    subprocess.run(["tar", "-x", "-C", src_root], input=archive, check=True)


def configure(src_root, build_dir, env):
    cmd = ["cmake", "-S", src_root, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release"]
    if shutil.which("ccache"):
        cmd.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    code, out, _ = run(cmd, src_root, 600, env)
    if code != 0:
        log(out)
        sys.exit("cmake failed in the scratch tree")


# ------------------------------------------------------------------------- running tests

def test_cases_run(output):
    m = re.search(r"test cases:\s*(\d+)\s*\|\s*(\d+) passed\s*\|\s*(\d+) failed", output)
    return int(m.group(2)) + int(m.group(3)) if m else None


def run_suite(build_dir, suite, filters, timeout):
    """'pass', 'fail' or 'timeout', the number of test cases run, and the output."""
    cmd = [os.path.join(build_dir, suite), "--abort-after=1", "--no-colors"]
    if filters:
        cmd.append("--test-case=" + filters)
    code, out, _ = run(cmd, build_dir, timeout)
    verdict = "timeout" if code is None else "pass" if code == 0 else "fail"
    return verdict, test_cases_run(out), out


def run_ctest(build_dir, selection, timeout):
    """The ctest tests matching selection = (regex, exclude regex), one at a time, stopping
    at the first failure: 'pass', 'fail' or 'timeout', and the output."""
    include, exclude = selection
    cmd = ["ctest", "-R", include, "-E", exclude, "--stop-on-failure", "--output-on-failure"]
    code, out, _ = run(cmd, build_dir, timeout)
    return ("timeout" if code is None else "pass" if code == 0 else "fail"), out


def first_failure(output):
    """The first failing test case and its first failed check, from doctest's report."""
    case, check = "", ""
    for line in output.splitlines():
        if "TEST CASE:" in line and not case:
            case = line.split("TEST CASE:", 1)[1].strip()
        elif re.search(r": (ERROR|FATAL ERROR): ", line) and not check:
            check = re.split(r": (?:ERROR|FATAL ERROR): ", line, 1)[1].strip()
    return f"{case} [{check}]" if check else case


def first_ctest_failure(output):
    failed = re.findall(r"\d+ - (\S+) \((Failed|Timeout|SEGFAULT|Subprocess aborted)", output)
    return ", ".join(f"{name} ({why})" for name, why in failed)


# ------------------------------------------------------------------------- the runner

class Runner:
    """The scratch tree, its one build directory, and the runs of one mutant after another.
    run.py feeds it the committed mutants; sample.py, mutants sampled in memory."""

    def __init__(self, scratch, jobs, timeout, tests_at=None):
        tag = hashlib.sha1(REPO.encode()).hexdigest()[:8]
        scratch = scratch or os.path.join(tempfile.gettempdir(), f"buoyplan-mutate-{tag}")
        self.src_root = os.path.join(scratch, "src")
        self.build_dir = os.path.join(self.src_root, "build")
        self.env = dict(os.environ, CCACHE_BASEDIR=self.src_root)  # shares objects with worktrees
        self.jobs, self.timeout, self.tests_at = jobs, timeout, tests_at
        self.timeout_factor = None  # when set: a run longer than this x its unmutated time hangs
        self.unmutated_s = {}  # suite (or "ctest") -> seconds on the unmutated tree

    def time_limit(self, suite):
        if self.timeout_factor and suite in self.unmutated_s:
            return max(60, self.timeout_factor * self.unmutated_s[suite])
        return self.timeout

    def build(self, targets):
        return run(["cmake", "--build", self.build_dir, "-j", str(self.jobs), "--target",
                    *targets], self.build_dir, self.timeout, self.env)

    def prepare(self, baseline=True, targets=SUITES, ctest=None):
        """Mirrors the tree, builds it unmutated and (baseline) checks that its suites, and
        the ctest selection if given, pass there, timing each."""
        log(f"scratch tree {self.src_root}")
        os.makedirs(self.src_root, exist_ok=True)
        inside = run(["git", "-C", self.src_root, "rev-parse", "--is-inside-work-tree"],
                     self.src_root, 60)
        if inside[0] == 0:  # git apply would then take paths from that repository's top
            sys.exit(f"the scratch directory {self.src_root} must not be inside a git work tree")
        sync_tree(self.src_root)
        if self.tests_at:
            use_tests_from(self.src_root, self.tests_at)
            log(f"test suites as at {self.tests_at}")
        if ctest:
            link_node_modules(self.src_root)
        configure(self.src_root, self.build_dir, self.env)
        t0 = time.monotonic()
        code, out, secs = self.build(targets)
        if code != 0:
            log(out[-5000:])
            sys.exit("the unmutated tree does not build")
        log(f"unmutated build: {secs:.0f} s")
        times_file = os.path.join(os.path.dirname(self.src_root), "unmutated-times.json")
        if not baseline:  # the last baseline's times, if any, still bound a hang
            if os.path.isfile(times_file):
                with open(times_file, encoding="utf-8") as f:
                    self.unmutated_s = json.load(f)
            return
        for suite in [s for s in SUITES if s in targets]:
            start = time.monotonic()
            verdict, _, out = run_suite(self.build_dir, suite, "", self.timeout)
            if verdict != "pass":
                log(out[-5000:])
                sys.exit(f"the unmutated tree fails {suite}: fix that before mutating")
            self.unmutated_s[suite] = time.monotonic() - start
            log(f"unmutated {suite}: {self.unmutated_s[suite]:.0f} s")
        if ctest:
            start = time.monotonic()
            verdict, out = run_ctest(self.build_dir, ctest, self.timeout)
            if verdict != "pass":
                log(out[-5000:])
                sys.exit("the unmutated tree fails its ctest tests: fix that before mutating")
            self.unmutated_s["ctest"] = time.monotonic() - start
            log(f"unmutated ctest {ctest[0]}: {self.unmutated_s['ctest']:.0f} s")
        with open(times_file, "w", encoding="utf-8") as f:
            json.dump(self.unmutated_s, f)
        log(f"unmutated suites pass ({time.monotonic() - t0:.0f} s with the build)")

    def try_to_kill(self, m):
        """('killed' | 'survived', how)."""
        for suite, filters in m.catch:
            verdict, count, out = run_suite(self.build_dir, suite, filters, self.time_limit(suite))
            if count == 0:
                log(f"      note: '{filters}' matches no test case of {suite}")
            if verdict != "pass":
                return "killed", f"{suite} '{filters}': {verdict} {first_failure(out)}".rstrip()
        for suite in m.suites:
            verdict, _, out = run_suite(self.build_dir, suite, "", self.time_limit(suite))
            if verdict != "pass":
                note = "" if m.equivalent or not m.catch else " (not by its listed tests: list this one)"
                return "killed", f"{suite} (whole suite): {verdict} {first_failure(out)}{note}"
        if m.ctest:
            verdict, out = run_ctest(self.build_dir, m.ctest, self.time_limit("ctest"))
            if verdict != "pass":
                return "killed", f"ctest: {verdict} {first_ctest_failure(out)}"
        return "survived", "every test passed"

    def mutate_one(self, m):
        if m.patch_text:  # a mutant made in memory: its patch written beside the tree
            patch_file = os.path.join(os.path.dirname(self.src_root), "mutant.patch")
            with open(patch_file, "w", encoding="utf-8") as f:
                f.write(m.patch_text)
        else:  # the scratch tree's own copy of the patch: the repo may change while this runs
            patch_file = os.path.join(self.src_root, os.path.relpath(m.path, REPO))
        patch = ["git", "apply", "--whitespace=nowarn"]
        code, out, _ = run(patch + ["--check", patch_file], self.src_root, 60)
        if code != 0:
            return "does not apply", out.strip().replace("\n", " | ")
        originals = {}
        for rel in m.files:
            with open(os.path.join(self.src_root, rel), "rb") as f:
                originals[rel] = f.read()
        run(patch + [patch_file], self.src_root, 60)
        try:
            code, out, _ = self.build(m.targets)
            if code != 0:
                errors = [l for l in out.splitlines() if "error" in l][:3]
                return "does not build", " | ".join(errors) or "build timed out"
            status, how = self.try_to_kill(m)
            if m.equivalent:
                status = "equivalent, killed" if status == "killed" else "equivalent"
                how = how if status == "equivalent, killed" else m.equivalent
            return status, how
        finally:
            for rel, text in originals.items():  # rewritten: a fresh mtime, so it is rebuilt
                with open(os.path.join(self.src_root, rel), "wb") as f:
                    f.write(text)


def link_node_modules(src_root):
    """The integration tests' node tools: the repo's own when it has them (a symlink), else
    the ctest fixture installs them in the scratch tree once (sync_tree leaves both alone)."""
    here = os.path.join(REPO, "node_modules")
    there = os.path.join(src_root, "node_modules")
    if os.path.isdir(here) and not os.path.lexists(there):
        os.symlink(os.path.realpath(here), there)


# ------------------------------------------------------------------------- main

def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*",
                        help="run only mutants whose file name contains one of these")
    parser.add_argument("--scratch", default=os.environ.get("MUTATE_DIR"),
                        help="scratch directory, kept between runs (default: under $TMPDIR)")
    parser.add_argument("--jobs", type=int, default=int(os.environ.get("JOBS", os.cpu_count())))
    parser.add_argument("--tests-at", metavar="COMMIT",
                        help="run the test suites as they were at COMMIT (a 'before' score)")
    parser.add_argument("--no-baseline", action="store_true",
                        help="skip running the whole suites on the unmutated tree first")
    parser.add_argument("--timeout", type=int, default=1800,
                        help="seconds per build and per suite run (a hang counts as killed)")
    args = parser.parse_args()

    mutants = [read_mutant(os.path.join(MUTANTS_DIR, f))
               for f in sorted(os.listdir(MUTANTS_DIR)) if f.endswith(".patch")]
    if args.names:  # in the order the names are given
        mutants = [m for n in args.names for m in mutants if n in m.name]
        mutants = [m for i, m in enumerate(mutants) if m not in mutants[:i]]
    if not mutants:
        sys.exit("no mutant selected")

    runner = Runner(args.scratch, args.jobs, args.timeout, args.tests_at)
    log(f"{len(mutants)} mutants")
    t0 = time.monotonic()
    # Only page mutants: the binary and their browser tests, not the C++ suites.
    page_only = all(m.ctest and not m.catch for m in mutants)
    ctest = ("|".join(sorted({m.ctest[0] for m in mutants})), "^$") if page_only else None
    runner.prepare(baseline=not args.no_baseline, targets=["buoyplan"] if page_only else SUITES,
                   ctest=ctest)
    results = []
    for i, m in enumerate(mutants, 1):
        start = time.monotonic()
        log(f"[{i}/{len(mutants)}] {m.name}: {m.summary}")
        status, how = runner.mutate_one(m)
        results.append((m, status))
        log(f"      {status.upper()}: {how} ({time.monotonic() - start:.0f} s)")
    return report(results, time.monotonic() - t0)


def report(results, seconds):
    def count(status):
        return sum(1 for _, s in results if s == status)

    killed, survived = count("killed"), count("survived")
    scored = killed + survived
    log()
    log(f"{'mutant':44} result")
    for m, status in results:
        log(f"{m.name:44} {status}")
    log()
    score = f"{killed}/{scored} killed ({100.0 * killed / scored:.0f} %)" if scored else "none"
    log(f"score: {score}; equivalent: {count('equivalent')}; "
        f"does not apply: {count('does not apply')}; does not build: {count('does not build')}; "
        f"{seconds / 60:.1f} min")
    bad = [m.name for m, s in results if s not in ("killed", "equivalent")]
    if bad:
        log("needs attention: " + ", ".join(bad))
        return 1
    return 0


def stop(signum, _frame):
    # SystemExit unwinds through subprocess.run (which kills the running child) and through
    # mutate_one's finally (which puts the mutated file back).
    sys.exit(128 + signum)


def install_signal_handler():
    signal.signal(signal.SIGTERM, stop)


if __name__ == "__main__":
    install_signal_handler()
    sys.exit(main())

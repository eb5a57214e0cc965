"""The driver: every section adds its runs; they are solved (or read back from an earlier
bench); then every section reports, and the page and its records are written."""

import datetime
import shutil
import time
import traceback

from . import page
from .config import REPEAT_IF_FASTER_THAN_S, TIMING_REPEATS
from .files import START, dump_json, log
from .machine import git_state, machine_info, solver_version
from .results import RecordedResults, SolvedResults
from .running import Runner
from .sections import SECTIONS

TIMING_NOTE = ("medians of %d runs for solves under %.0f s, one run above (the `runs` column); "
               "two solves ran at once, one per core" % (TIMING_REPEATS, REPEAT_IF_FASTER_THAN_S))


class Bench:
    """What the sections share: the output directory, the --quick subset, the results. With
    `only` (section keys), just those sections report, and only the runs they read are solved."""

    def __init__(self, out, quick, results, only=None):
        self.out, self.quick, self.results = out, quick, results
        self.on_page = []  # summaries of the runs the page shows, in the page's order
        self.timing_note = TIMING_NOTE
        self.sections = {key: cls(self) for key, cls in SECTIONS}
        for section in self.sections.values():
            section.add_jobs()
        if only:
            self.sections = {key: self.sections[key] for key in only}
            results.keep_only({k for s in self.sections.values() for k in s.reads})

    def sample(self, xs):
        """The full list, or in --quick mode its first, middle and last values."""
        xs = list(xs)
        if not self.quick or len(xs) <= 3:
            return xs
        return sorted({xs[0], xs[len(xs) // 2], xs[-1]})

    def smallest(self, xs):
        """The full list, or in --quick mode its first three values (cheap sizes)."""
        return list(xs) if not self.quick else list(xs)[:3]

    def reports(self):
        texts = {}
        for key, section in self.sections.items():
            try:
                texts[key] = section.report()
            except Exception as e:  # one broken section must not hide the others
                traceback.print_exc()
                texts[key] = ("## %s\n\n**This section failed to report: %s: %s.**\n"
                              % (section.title, type(e).__name__, e))
        return texts

    def solver_params(self):
        """The solver echoes its parameters in every plan: take them from the first one."""
        for job in self.results.jobs.values():
            if job.plan and job.plan.get("params"):
                return job.plan["params"]
        return {}

    def write(self, texts, environment, date):
        """runs.json, bench.json and results.md (next to the results directory)."""
        jobs = self.results.jobs
        page.write_runs(self.out / "runs.json", jobs)
        info = page.run_info(environment(), jobs, self.on_page, date)
        dump_json(self.out / "bench.json", info)
        failed = [j.summary for j in jobs.values() if not j.summary.get("passed")]
        page.write_page(self.out.parent / "results.md", info, texts, self.solver_params(), failed)


def _clear_outputs(out, scenarios, work, reuse):
    out.mkdir(parents=True, exist_ok=True)
    for stale in list(out.glob("*.svg")) + list(out.glob("*.csv")) + list(out.glob("*.json")):
        stale.unlink()
    if scenarios.exists() and not reuse:
        shutil.rmtree(scenarios)
    scenarios.mkdir(exist_ok=True)
    if (out / "plans").exists():
        shutil.rmtree(out / "plans")
    work.mkdir(parents=True, exist_ok=True)
    if not reuse:
        for f in work.glob("*.plan.json"):
            f.unlink()


def solve_and_report(exe, out, work, workers, quick, reuse, only=None):
    """`make bench`: solves every run (or those of the sections `only`), then writes the page.
    Returns the exit code."""
    scenarios = out / "scenarios"
    _clear_outputs(out, scenarios, work, reuse)
    machine_start = machine_info()
    log("buoyplan bench: %s, %d CPUs (%s), load %s; %d workers%s"
        % (exe, machine_start["nproc"], machine_start["cpu_model"],
           " ".join(machine_start["loadavg_1_5_15"]), workers, ", QUICK subset" if quick else ""))
    runner = Runner(exe, work, scenarios, workers, reuse)
    bench = Bench(out, quick, SolvedResults(runner, out), only)
    t_solve = time.monotonic()
    runner.run_all()
    solve_wall = time.monotonic() - t_solve
    log("solves done in %.0f s; writing %s" % (solve_wall, out))
    texts = bench.reports()

    def environment():
        env = dict(machine_start=machine_start, machine_end=machine_info(), git=git_state(),
                   buoyplan=solver_version(exe), total_wall_s=time.monotonic() - START,
                   solve_wall_s=solve_wall, workers=workers, quick=quick, reuse=reuse)
        if only:
            env["only"] = only
        return env
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    bench.write(texts, environment, date)
    total = time.monotonic() - START
    log("total wall time %.0f s (%.1f min); page: %s"
        % (total, total / 60, out.parent / "results.md"))
    _warn_failed(bench)
    return 0


def rerender(source, out):
    """Writes the page again from the results of an earlier bench in SOURCE, solving nothing:
    the same data give the same page, byte for byte. Returns the exit code."""
    out.mkdir(parents=True, exist_ok=True)
    results = RecordedResults(source, out)
    results.copy_inputs()
    info = results.info
    bench = Bench(out, info["quick"], results, info.get("only"))
    texts = bench.reports()
    keys = ("machine_start", "machine_end", "git", "buoyplan", "total_wall_s", "solve_wall_s",
            "workers", "quick", "reuse", "only")
    bench.write(texts, lambda: {k: info[k] for k in keys if k in info}, info["date"])
    log("page re-rendered from %s: %s" % (source, out.parent / "results.md"))
    _warn_failed(bench)
    return 0


def _warn_failed(bench):
    bad = [s for s in bench.on_page if not s.get("passed")]
    if bad:
        log("WARNING: %d plans on the page did not pass the evaluator: %s"
            % (len(bad), ", ".join(s["key"] for s in bad)))

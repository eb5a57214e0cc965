"""Running solves: one `buoyplan solve` process each, at most --jobs at a time, never without
a timeout; every plan re-checked by `buoyplan check`, then summarised for the page."""

import concurrent.futures
import json
import os
import signal
import subprocess
import tempfile
import threading
import time

from .files import dump_json, load_json, log
from .stats import median
from .verdicts import energies_agree


class Job:
    """One scenario, solved `repeats` times (repeats only time the solve)."""

    def __init__(self, key, scenario, est_s=1.0, repeats=1, timeout_s=None):
        self.key, self.scenario, self.est_s = key, scenario, est_s
        self.repeats = repeats
        limit = scenario.get("solver", {}).get("time_limit_s", 60.0)
        # The solver stops itself at time_limit_s (cyclical sweeps may overrun it by one
        # refinement); past this the process is sent SIGTERM, then SIGKILL.
        self.timeout_s = timeout_s or (2.0 * limit + 60.0)
        self.runs = []        # one dict per repeat
        self.plan = None      # the parsed plan of repeat 0
        self.check = None     # `buoyplan check` of repeat 0
        self.summary = None


def wait_with_cpu_time(proc, timeout_s):
    """Waits for `proc` to end, like Popen.wait, but reaps it with os.wait4: returns the CPU
    time (user + system, seconds) the solve used, which the load of a shared machine hardly
    changes, unlike its wall time. Raises subprocess.TimeoutExpired after `timeout_s`."""
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG if deadline else 0)
        if pid:
            proc.returncode = os.waitstatus_to_exitcode(status)
            return usage.ru_utime + usage.ru_stime
        if time.monotonic() > deadline:
            raise subprocess.TimeoutExpired(proc.args, timeout_s)
        time.sleep(0.01)


class Runner:
    """Solves every job added to it, writing scenarios to `scenario_dir` and plans to `work`."""

    def __init__(self, exe, work, scenario_dir, workers, reuse=False):
        self.exe, self.work, self.scenario_dir = exe, work, scenario_dir
        self.workers, self.reuse = workers, reuse
        self.jobs = {}
        self.done = 0
        self.total = 0
        self.lock = threading.Lock()

    def add(self, job):
        """Registers a job once: a second job with the same key is the first one."""
        return self.jobs.setdefault(job.key, job)

    def scenario_path(self, job):
        return self.scenario_dir / (job.key + ".json")

    def plan_path(self, job, repeat=0):
        return self.work / ("%s.r%d.plan.json" % (job.key, repeat))

    def run_all(self):
        for job in self.jobs.values():
            path = self.scenario_path(job)
            text = json.dumps(job.scenario, indent=1) + "\n"
            if not (path.exists() and path.read_text() == text):  # --reuse keys on its mtime
                path.write_text(text)
        tasks = [(j, r) for j in self.jobs.values() for r in range(j.repeats)]
        # Longest first, repeat 0 before the others: the two cores stay busy to the end.
        tasks.sort(key=lambda t: (-t[0].est_s, t[1]))
        self.total = len(tasks)
        est = sum(j.est_s * j.repeats for j in self.jobs.values())
        log("%d solves (%d scenarios), about %.0f s of solver time on %d workers"
            % (self.total, len(self.jobs), est, self.workers))
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.workers) as pool:
            futures = [pool.submit(self._task, j, r) for j, r in tasks]
            for f in concurrent.futures.as_completed(futures):
                f.result()
        for job in self.jobs.values():
            job.runs.sort(key=lambda x: x["repeat"])
            job.summary = summarize(job)

    def render(self, job, out_svg):
        """Draws repeat 0's plan with `buoyplan render --format svg`; True if it was drawn."""
        src = self.plan_path(job)
        if not src.exists():
            return False
        try:
            r = subprocess.run([str(self.exe), "render", str(src), "--format", "svg", "-o",
                                str(out_svg)], capture_output=True, text=True, timeout=120)
            return r.returncode == 0 and out_svg.exists()
        except (subprocess.SubprocessError, OSError):
            return False

    def _reused_run(self, scenario, plan):
        """A plan of an earlier run whose scenario did not change since (--reuse), or None."""
        if not (self.reuse and plan.exists() and plan.stat().st_mtime > scenario.stat().st_mtime):
            return None
        try:
            p = load_json(plan)
            return {"rc": p.get("_bench_rc", 0), "wall_s": p["solver"]["wall_s"],
                    "reused": True, "stderr": ""}
        except (OSError, ValueError, KeyError):
            return None

    def _solve(self, job, repeat):
        scenario, plan = self.scenario_path(job), self.plan_path(job, repeat)
        reused = self._reused_run(scenario, plan)
        if reused:
            return reused
        if plan.exists():
            plan.unlink()
        start = time.monotonic()
        with tempfile.TemporaryFile("w+") as err_file:
            proc = subprocess.Popen([str(self.exe), "solve", str(scenario), "-o", str(plan)],
                                    stdout=subprocess.DEVNULL, stderr=err_file,
                                    start_new_session=True, text=True)
            timed_out = False
            try:
                cpu = wait_with_cpu_time(proc, job.timeout_s)
            except subprocess.TimeoutExpired:
                timed_out = True
                os.killpg(proc.pid, signal.SIGTERM)  # buoyplan writes its best plan and stops
                try:
                    cpu = wait_with_cpu_time(proc, 20)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    cpu = wait_with_cpu_time(proc, None)
            wall = time.monotonic() - start
            err_file.seek(0)
            err = err_file.read()
        rc = "timeout" if timed_out else proc.returncode
        if plan.exists() and self.reuse:
            try:
                p = load_json(plan)
                p["_bench_rc"] = rc
                dump_json(plan, p)
            except (OSError, ValueError):
                pass
        return {"rc": rc, "wall_s": wall, "cpu_s": cpu, "stderr": (err or "")[-400:]}

    def _check(self, job):
        """Re-evaluates repeat 0's plan with `buoyplan check` (the one evaluator)."""
        try:
            out = subprocess.run([str(self.exe), "check", str(self.scenario_path(job)),
                                  str(self.plan_path(job))], capture_output=True, text=True,
                                 timeout=120)
            if out.stdout.strip():
                return json.loads(out.stdout)
            return {"error": out.stderr[-300:]}
        except (subprocess.SubprocessError, ValueError, OSError) as e:
            return {"error": str(e)}

    def _task(self, job, repeat):
        res = self._solve(job, repeat)
        plan_file = self.plan_path(job, repeat)
        p = None
        if plan_file.exists():
            try:
                p = load_json(plan_file)
            except ValueError:
                p = None
        res["solver_wall_s"] = p["solver"]["wall_s"] if p else None
        res["energy_J"] = p.get("energy_J") if p else None
        job.runs.append(dict(res, repeat=repeat))
        if repeat == 0:
            job.plan = p
            job.check = self._check(job) if p else None
        elif p is not None and not self.reuse:
            plan_file.unlink()  # repeats only time the solve; repeat 0 keeps the plan
        with self.lock:
            self.done += 1
            n = self.done
        energy = p.get("energy_J") if p else None
        log("%3d/%d %-44s %7.1f s  rc=%s  %s%s" % (
            n, self.total, job.key + ("" if job.repeats == 1 else " #%d" % (repeat + 1)),
            res["wall_s"], res["rc"], ("%.2f kJ" % (energy / 1e3)) if energy else "no energy",
            " (%s)" % p["status"] if p and p.get("status") not in ("optimal",) else ""))


def longest_iteration_s(solver):
    """The longest wall time from one iteration of an optimiser run to the next (its records:
    nlp, Ipopt iterations; sca, SCA steps), and for a solve its time limit stopped also the
    last one, from its last record to the end, which left no record. None without records."""
    records = [r for r in solver.get("records") or [] if r.get("elapsed_s") is not None]
    gaps = [b["elapsed_s"] - a["elapsed_s"] for a, b in zip(records, records[1:])
            if b.get("iteration") == a.get("iteration") + 1]
    if records and solver.get("termination") == "time_limit" and solver.get("wall_s"):
        gaps.append(solver["wall_s"] - records[-1]["elapsed_s"])
    return max(gaps, default=None)


def summarize(job):
    """The numbers the page uses, from the plan, its re-check and the run times."""
    p, check = job.plan, job.check or {}
    s = {"key": job.key, "rc": job.runs[0]["rc"] if job.runs else None}
    walls = [r.get("solver_wall_s") for r in job.runs]
    s["wall_runs_s"] = [w for w in walls if w is not None]
    s["wall_s"] = median(s["wall_runs_s"])
    cpus = [r.get("cpu_s") for r in job.runs]
    s["cpu_runs_s"] = [c for c in cpus if c is not None]
    s["cpu_s"] = median(s["cpu_runs_s"])
    s["process_wall_s"] = median([r["wall_s"] for r in job.runs])
    s["repeats"] = len(s["wall_runs_s"])
    es = [r.get("energy_J") for r in job.runs if r.get("energy_J")]
    s["repeat_energy_spread"] = (max(es) - min(es)) / min(es) if len(es) > 1 else None
    if not p:
        s.update(status="no plan", feasible=False)
        return s
    v = p.get("violations") or {}
    solver = p.get("solver") or {}
    s.update(
        status=p.get("status"), message=p.get("message"), energy_J=p.get("energy_J"),
        duration_s=p.get("duration_s"), slot_s=p.get("slot_s"),
        N=len(p.get("trajectory") or []) - 1, feasible=bool(v.get("feasible")),
        worst_scaled=v.get("worst_scaled"), lower_bound_J=p.get("lower_bound_J"),
        gap=p.get("gap_to_lower_bound"), termination=solver.get("termination"),
        iterations=solver.get("iterations"), inner_iterations=solver.get("inner_iterations"),
        ipopt_solves=solver.get("ipopt_solves"), collected_bits=p.get("collected_bits"),
        infeasibility=p.get("infeasibility"), longest_iteration_s=longest_iteration_s(solver))
    b = p.get("benchmark") or {}
    s.update(bench_feasible=b.get("feasible"), bench_energy_J=b.get("energy_J"),
             bench_capacity_bits=b.get("capacity_bits"), bench_airspeed=b.get("airspeed"),
             bench_message=b.get("message"))
    if "laps" in p:
        lap, ini = p.get("lap") or {}, p.get("initial") or {}
        s.update(laps=p.get("laps"), pattern=p.get("pattern"), loops=p.get("loops"),
                 orientation_deg=p.get("orientation_deg"), lap_energy_J=lap.get("energy_J"),
                 lap_period_s=lap.get("duration_s"), initial_total_J=ini.get("total_energy_J"),
                 initial_period_s=ini.get("period_s"),
                 initial_radius_m=(ini.get("shape") or {}).get("radius_m"))
    # The independent re-check: `buoyplan check` recomputes energy and every violation.
    if check and "violations" in check:
        # `check` of a cyclical plan totals its laps, as the plan does.
        reference = s.get("energy_J")
        s["check_feasible"] = bool(check.get("feasible"))
        s["check_worst_scaled"] = check["violations"].get("worst_scaled")
        s["check_energy_agrees"] = energies_agree(check.get("energy_J"), reference)
    else:
        s["check_feasible"] = False
        s["check_error"] = (check or {}).get("error", "no check")
    s["passed"] = bool(s["feasible"] and s.get("check_feasible") and s.get("check_energy_agrees"))
    return s

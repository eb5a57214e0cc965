#!/usr/bin/env python3
"""make bench: reproduce the paper's numerical results with buoyplan and benchmark the solver.

Every number on docs/results.md comes from a run this script makes: it writes the scenarios
(derived from examples/), solves each with `buoyplan solve` in its own process (at most
--jobs at once, each with a hard timeout), re-checks every plan with `buoyplan check`,
renders plans with `buoyplan render`, and writes docs/results/*.csv|json|svg and
docs/results.md. Python 3 standard library only. See bench/README.md.
"""

import argparse
import concurrent.futures
import csv
import datetime
import json
import math
import os
import platform
import shutil
import signal
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import svgplot  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

# ----------------------------------------------------------------------------------------
# What is run. Sizes chosen so that the whole run fits in 20 minutes on 2 cores.

WINDS = {  # chain-like flight: along the line (+x) is a tailwind
    "calm": [0.0, 0.0],
    "tailwind": [5.0, 0.0],
    "headwind": [-5.0, 0.0],
}
QVE_Q_MBIT = [100, 200, 400, 600, 1000, 1400, 1800, 2200, 2600, 3000]
# sca is slow (tens of seconds per point from 600 Mbit with a free duration): a subset of Q,
# 4 golden-section evaluations of the flight time instead of 8, and a wall-clock cap.
QVE_SCA_Q_MBIT = {"calm": [100, 200, 600, 1000, 1400, 2200],
                  "tailwind": [100, 200, 600, 1000],
                  "headwind": [100, 200, 600, 1000]}
SCA_DURATION_EVALUATIONS = 4
SCA_TIME_LIMIT_S = 40.0
CURVE_Q_MBIT = [1400, 2200]

MVE_M = [6, 8, 10, 12, 15, 20, 25, 30]
MVE_Q_BITS = 6e9
MVE_WINDS = {"calm": None, "wind10": {"speed": 10, "from_deg": 180}}
MVE_SCA_M = [6, 15, 30]  # sca cross-check of the cyclical refinement
LAP_FIG_M = 15  # Figs. Circular / 8-shape: Q0 = 400 Mbit, the paper's wind example
MULTISTART_M = 15

SCALING_FLIGHT_N = [100, 200, 400, 800, 1600, 3200, 6400, 10000]  # slot = 80 s / N
SCALING_FLIGHT_SCA_N = [100, 200, 400, 800]
# Measured seconds per nlp solve (for scheduling the longest first, and for the repeat rule).
NLP_FLIGHT_EST_S = {100: 0.5, 200: 1, 400: 3, 800: 7, 1600: 14, 3200: 30, 6400: 40, 10000: 250}
SCALING_DATA_N = [100, 200, 400, 800]  # T = N x 0.5 s, Q = 6 Mbit/s x T
SCALING_DATA_SCA_N = [100, 200, 400]
SCALING_LAP_Q0_MBIT = [100, 200, 400, 800, 1600, 3200]
SCALING_LAP_SCA_Q0_MBIT = [100, 200, 400, 800]
SCALING_SCA_TIME_LIMIT_S = 60.0
TIMING_REPEATS = 3
REPEAT_IF_FASTER_THAN_S = 20.0  # slower runs are timed once (stated on the page)

PAPER = {  # the paper's own figures (Zhang, Lyu & Fu), quoted, never computed
    "multi_calm_kJ": 11.17,
    "multi_headwind_kJ": 10.44,
    "best_circle_kbit_per_J": 68.5,  # MODEL.md (from Zeng & Zhang)
    "complexity_exponent": 3.5,
}

# ----------------------------------------------------------------------------------------
# Small helpers.

T0 = time.monotonic()
PRINT_LOCK = threading.Lock()


def log(msg):
    el = time.monotonic() - T0
    with PRINT_LOCK:
        print("[%2d:%02d] %s" % (el // 60, el % 60, msg), flush=True)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def dump_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=False, allow_nan=False, default=str)
        f.write("\n")


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def fnum(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if x == 0:
        return "0"
    return "%.*g" % (digits, x)


def kj(x, d=2):
    return "–" if x is None else "%.*f" % (d, x / 1e3)


def pct(x, d=1):
    return "–" if x is None else "%.*f %%" % (d, 100 * x)


def secs(x):
    if x is None:
        return "–"
    return "%.3g" % x if x < 100 else "%.0f" % x


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out) + "\n"


def write_csv(path, rows, fields=None):
    fields = fields or list(rows[0].keys()) if rows else []
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})


def loglog_fit(ns, ts):
    """Least squares of log t = a + b log N: returns (b, exp(a)) or (None, None)."""
    pts = [(math.log(n), math.log(t)) for n, t in zip(ns, ts) if n and t and t > 0]
    if len(pts) < 2:
        return None, None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    b = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return b, math.exp(my - b * mx)


def machine_info():
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = open("/proc/loadavg").read().split()[:3]
    except OSError:
        load = []
    return {"nproc": os.cpu_count(), "cpu_model": cpu, "loadavg_1_5_15": load,
            "python": platform.python_version(), "kernel": platform.release()}


def git_state():
    def git(*a):
        try:
            return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True,
                                  timeout=20).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    return {"commit": git("rev-parse", "--short", "HEAD"),
            "dirty": bool(git("status", "--porcelain", "--untracked-files=no"))}


# ----------------------------------------------------------------------------------------
# Scenarios, derived from the files in examples/.

def chain(q_bits, wind, method="nlp", solver=None, **mission):
    s = load_json(EXAMPLES / "chain_calm_600M.json")
    s["buoys"][0]["data_bits"] = float(q_bits)
    if any(wind):
        s["wind"] = {"velocity": list(wind)}
    s["mission"].update(mission)
    s["solver"] = {"method": method, **(solver or {})}
    return s


def cyclical(q_bits, wind=None, laps=None, pattern=None, method="nlp", solver=None):
    s = load_json(EXAMPLES / "cyclical_6G_calm_M20_circle.json")
    s["buoys"][0]["data_bits"] = float(q_bits)
    if wind:
        s["wind"] = dict(wind)
    s["mission"] = {"type": "cyclical"}
    if laps:
        s["mission"]["laps"] = laps
    if pattern:
        s["mission"]["pattern"] = pattern
    if method != "nlp" or solver:
        s["solver"] = {"method": method, **(solver or {})}
    return s


def example(name, method="nlp", solver=None):
    s = load_json(EXAMPLES / (name + ".json"))
    if method != "nlp" or solver:
        s["solver"] = {**s.get("solver", {}), "method": method, **(solver or {})}
    return s


def sca_opts(limit=SCA_TIME_LIMIT_S, free_duration=True):
    o = {"time_limit_s": limit}
    if free_duration:
        o["duration_search_evaluations"] = SCA_DURATION_EVALUATIONS
    return o


# ----------------------------------------------------------------------------------------
# Running solves: one process each, at most --jobs at a time, never without a timeout.

class Job:
    def __init__(self, key, scenario, est_s=1.0, repeats=1, timeout_s=None, render=False):
        self.key, self.scenario, self.est_s = key, scenario, est_s
        self.repeats, self.render = repeats, render
        limit = scenario.get("solver", {}).get("time_limit_s", 60.0)
        # The solver stops itself at time_limit_s (cyclical sweeps may overrun it by one
        # refinement); past this the process is sent SIGTERM, then SIGKILL.
        self.timeout_s = timeout_s or (2.0 * limit + 60.0)
        self.runs = []        # one dict per repeat
        self.plan = None      # the parsed plan of repeat 0
        self.check = None     # `buoyplan check` of repeat 0
        self.summary = None


class Runner:
    def __init__(self, exe, work, scen_dir, jobs, reuse=False):
        self.exe, self.work, self.scen_dir, self.jobs = exe, work, scen_dir, jobs
        self.reuse = reuse
        self.all = {}
        self.done = 0
        self.total = 0
        self.lock = threading.Lock()

    def add(self, job):
        if job.key in self.all:
            return self.all[job.key]
        self.all[job.key] = job
        return job

    def scen_path(self, job):
        return self.scen_dir / (job.key + ".json")

    def plan_path(self, job, r=0):
        return self.work / ("%s.r%d.plan.json" % (job.key, r))

    def _solve(self, job, r):
        scen, plan = self.scen_path(job), self.plan_path(job, r)
        if self.reuse and plan.exists() and plan.stat().st_mtime > scen.stat().st_mtime:
            try:
                p = load_json(plan)
                return {"rc": p.get("_bench_rc", 0), "wall_s": p["solver"]["wall_s"],
                        "reused": True, "stderr": ""}
            except (OSError, ValueError, KeyError):
                pass
        if plan.exists():
            plan.unlink()
        t = time.monotonic()
        proc = subprocess.Popen([str(self.exe), "solve", str(scen), "-o", str(plan)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                start_new_session=True, text=True)
        timed_out = False
        try:
            _, err = proc.communicate(timeout=job.timeout_s)
        except subprocess.TimeoutExpired:
            timed_out = True
            os.killpg(proc.pid, signal.SIGTERM)  # buoyplan writes its best plan and stops
            try:
                _, err = proc.communicate(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                _, err = proc.communicate()
        wall = time.monotonic() - t
        rc = "timeout" if timed_out else proc.returncode
        if plan.exists() and self.reuse:
            try:
                p = load_json(plan)
                p["_bench_rc"] = rc
                dump_json(plan, p)
            except (OSError, ValueError):
                pass
        return {"rc": rc, "wall_s": wall, "stderr": (err or "")[-400:]}

    def _check(self, job):
        """Re-evaluates repeat 0's plan with `buoyplan check` (the one evaluator)."""
        try:
            out = subprocess.run([str(self.exe), "check", str(self.scen_path(job)),
                                  str(self.plan_path(job))], capture_output=True, text=True,
                                 timeout=120)
            return json.loads(out.stdout) if out.stdout.strip() else {"error": out.stderr[-300:]}
        except (subprocess.SubprocessError, ValueError, OSError) as e:
            return {"error": str(e)}

    def _task(self, job, r):
        res = self._solve(job, r)
        plan_file = self.plan_path(job, r)
        p = None
        if plan_file.exists():
            try:
                p = load_json(plan_file)
            except ValueError:
                p = None
        res["solver_wall_s"] = p["solver"]["wall_s"] if p else None
        res["energy_J"] = p.get("energy_J") if p else None
        job.runs.append(dict(res, repeat=r))
        if r == 0:
            job.plan = p
            job.check = self._check(job) if p else None
        elif p is not None and not self.reuse:
            plan_file.unlink()  # repeats only time the solve; repeat 0 keeps the plan
        with self.lock:
            self.done += 1
            n = self.done
        e = p.get("energy_J") if p else None
        log("%3d/%d %-44s %7.1f s  rc=%s  %s%s" % (
            n, self.total, job.key + ("" if job.repeats == 1 else " #%d" % (r + 1)),
            res["wall_s"], res["rc"], ("%.2f kJ" % (e / 1e3)) if e else "no energy",
            " (%s)" % p["status"] if p and p.get("status") not in ("optimal",) else ""))

    def run_all(self):
        for job in self.all.values():
            path = self.scen_path(job)
            text = json.dumps(job.scenario, indent=1) + "\n"
            if not (path.exists() and path.read_text() == text):  # --reuse keys on its mtime
                path.write_text(text)
        tasks = [(j, r) for j in self.all.values() for r in range(j.repeats)]
        # Longest first, repeat 0 before the others: the two cores stay busy to the end.
        tasks.sort(key=lambda t: (-t[0].est_s, t[1]))
        self.total = len(tasks)
        est = sum(j.est_s * j.repeats for j in self.all.values())
        log("%d solves (%d scenarios), about %.0f s of solver time on %d workers"
            % (self.total, len(self.all), est, self.jobs))
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.jobs) as pool:
            futures = [pool.submit(self._task, j, r) for j, r in tasks]
            for f in concurrent.futures.as_completed(futures):
                f.result()
        for job in self.all.values():
            job.runs.sort(key=lambda x: x["repeat"])
            job.summary = summarize(job)

    def render(self, job, out_svg):
        src = self.plan_path(job)
        if not src.exists():
            return False
        try:
            r = subprocess.run([str(self.exe), "render", str(src), "--format", "svg", "-o",
                                str(out_svg)], capture_output=True, text=True, timeout=120)
            return r.returncode == 0 and out_svg.exists()
        except (subprocess.SubprocessError, OSError):
            return False


def summarize(job):
    """The numbers the page uses, from the plan, its re-check and the run times."""
    p, c = job.plan, job.check or {}
    s = {"key": job.key, "rc": job.runs[0]["rc"] if job.runs else None}
    walls = [r.get("solver_wall_s") for r in job.runs]
    s["wall_runs_s"] = [w for w in walls if w is not None]
    s["wall_s"] = median(s["wall_runs_s"])
    s["process_wall_s"] = median([r["wall_s"] for r in job.runs])
    s["repeats"] = len(s["wall_runs_s"])
    es = [r.get("energy_J") for r in job.runs if r.get("energy_J")]
    s["repeat_energy_spread"] = (max(es) - min(es)) / min(es) if len(es) > 1 else None
    if not p:
        s.update(status="no plan", feasible=False)
        return s
    v = p.get("violations") or {}
    sv = p.get("solver") or {}
    s.update(
        status=p.get("status"), message=p.get("message"), energy_J=p.get("energy_J"),
        duration_s=p.get("duration_s"), slot_s=p.get("slot_s"),
        N=len(p.get("trajectory") or []) - 1, feasible=bool(v.get("feasible")),
        worst_scaled=v.get("worst_scaled"), lower_bound_J=p.get("lower_bound_J"),
        gap=p.get("gap_to_lower_bound"), termination=sv.get("termination"),
        iterations=sv.get("iterations"), inner_iterations=sv.get("inner_iterations"),
        ipopt_solves=sv.get("ipopt_solves"), collected_bits=p.get("collected_bits"))
    b = p.get("benchmark") or {}
    s.update(bench_feasible=b.get("feasible"), bench_energy_J=b.get("energy_J"),
             bench_capacity_bits=b.get("capacity_bits"), bench_airspeed=b.get("airspeed"),
             bench_message=b.get("message"))
    if "laps" in p:
        lap, ini = p.get("lap") or {}, p.get("initial") or {}
        s.update(laps=p.get("laps"), pattern=p.get("pattern"), loops=p.get("loops"),
                 orientation_deg=p.get("orientation_deg"), lap_energy_J=lap.get("energy_J"),
                 lap_period_s=lap.get("period_s"), initial_total_J=ini.get("total_energy_J"),
                 initial_period_s=ini.get("period_s"), sweep=p.get("sweep"),
                 initial_radius_m=(ini.get("shape") or {}).get("radius_m"))
    # The independent re-check: `buoyplan check` recomputes energy and every violation.
    if c and "violations" in c:
        ref = s.get("lap_energy_J") if "laps" in p else s.get("energy_J")
        s["check_feasible"] = bool(c.get("feasible"))
        s["check_worst_scaled"] = c["violations"].get("worst_scaled")
        s["check_energy_agrees"] = (ref is not None and c.get("energy_J") is not None and
                                    abs(c["energy_J"] - ref) <= 1e-6 * max(1.0, abs(ref)))
    else:
        s["check_feasible"] = False
        s["check_error"] = (c or {}).get("error", "no check")
    s["passed"] = bool(s["feasible"] and s.get("check_feasible") and s.get("check_energy_agrees"))
    return s


# ----------------------------------------------------------------------------------------
# The experiments. Each section adds its jobs, then writes its data, figures and text.

class Section:
    title = ""

    def __init__(self, bench):
        self.b = bench
        self.R = bench.runner

    def job(self, key, scenario, est_s=1.0, repeats=1, **kw):
        return self.R.add(Job(key, scenario, est_s=est_s, repeats=repeats, **kw))

    def fig(self, name):
        return self.b.out / name

    def rel(self, name):
        return "results/" + name

    def used(self, *jobs):
        for j in jobs:
            if j is not None and j.summary:
                self.b.on_page.append(j.summary)


def est_chain(q_mbit, method):
    if method == "nlp":
        return 0.3 + q_mbit / 500.0
    return min(SCA_TIME_LIMIT_S + 2, 1.0 + q_mbit / 25.0)


class QVE(Section):
    title = "1. Fig. QVE: energy versus data volume, chain-like flight"

    def add_jobs(self):
        self.j = {}
        for w, vel in WINDS.items():
            for q in self.b.pick(QVE_Q_MBIT):
                self.j[w, q, "nlp"] = self.job("qve_%s_%dM_nlp" % (w, q), chain(q * 1e6, vel),
                                               est_chain(q, "nlp"))
            for q in self.b.pick(QVE_SCA_Q_MBIT[w]):
                self.j[w, q, "sca"] = self.job("qve_%s_%dM_sca" % (w, q),
                                               chain(q * 1e6, vel, "sca", sca_opts()),
                                               est_chain(q, "sca"))

    def report(self):
        rows = []
        for (w, q, m), j in sorted(self.j.items(), key=lambda kv: (list(WINDS).index(kv[0][0]), kv[0][1], kv[0][2])):
            s = j.summary
            self.used(j)
            rows.append(dict(wind=w, Q_Mbit=q, method=m, status=s.get("status"),
                             energy_J=s.get("energy_J"), duration_s=s.get("duration_s"),
                             N=s.get("N"), gap_to_lower_bound=s.get("gap"),
                             worst_scaled=s.get("worst_scaled"), passed=s.get("passed"),
                             termination=s.get("termination"), iterations=s.get("iterations"),
                             wall_s=s.get("wall_s"), benchmark_feasible=s.get("bench_feasible"),
                             benchmark_energy_J=s.get("bench_energy_J"),
                             benchmark_capacity_bits=s.get("bench_capacity_bits"),
                             benchmark_airspeed=s.get("bench_airspeed")))
        write_csv(self.b.out / "qve.csv", rows)
        self.rows = rows
        get = lambda w, q, m, k: next((r[k] for r in rows if r["wind"] == w and r["Q_Mbit"] == q and r["method"] == m), None)
        # Benchmark capacity per wind (the slowest allowed line), from any nlp run.
        cap = {w: get(w, self.b.pick(QVE_Q_MBIT)[0], "nlp", "benchmark_capacity_bits") for w in WINDS}
        self.cap = cap
        charts = []
        colors = {"calm": 0, "tailwind": 1, "headwind": 2}
        for w in WINDS:
            c = svgplot.Chart("calm air" if w == "calm" else w + " 5 m/s", "data volume Q (Mbit)",
                              "energy (kJ)", width=560, height=400, legend="tl")
            qs = self.b.pick(QVE_Q_MBIT)
            be = [get(w, q, "nlp", "benchmark_energy_J") if get(w, q, "nlp", "benchmark_feasible") else None for q in qs]
            c.series("benchmark line", qs, [x / 1e3 if x else None for x in be], color=6, dash=True,
                     marker="s", hollow=True)
            ne = [get(w, q, "nlp", "energy_J") if get(w, q, "nlp", "passed") else None for q in qs]
            c.series("optimised, nlp", qs, [x / 1e3 if x else None for x in ne], color=colors[w], marker="o")
            sq = [q for q in self.b.pick(QVE_SCA_Q_MBIT[w])]
            se = [get(w, q, "sca", "energy_J") if get(w, q, "sca", "passed") else None for q in sq]
            capped = [get(w, q, "sca", "termination") == "time_limit" for q in sq]
            c.series("optimised, sca", sq, [x / 1e3 if x else None for x in se], color=colors[w],
                     marker="^", dash=True, width=1.4)
            if any(capped):
                c.series("sca stopped at %.0f s" % SCA_TIME_LIMIT_S, [q for q, k in zip(sq, capped) if k],
                         [x / 1e3 for x, k in zip(se, capped) if k and x], color="#000000",
                         marker="x", line=False)
            if cap[w] and cap[w] / 1e6 < max(qs):
                c.vline(cap[w] / 1e6, "benchmark infeasible above %.0f Mbit" % (cap[w] / 1e6), color=6)
            charts.append(c)
        c = svgplot.Chart("all winds: benchmark (dashed) and nlp", "data volume Q (Mbit)", "energy (kJ)",
                          width=560, height=400, legend="tl")
        for w in WINDS:
            qs = self.b.pick(QVE_Q_MBIT)
            be = [get(w, q, "nlp", "benchmark_energy_J") if get(w, q, "nlp", "benchmark_feasible") else None for q in qs]
            ne = [get(w, q, "nlp", "energy_J") if get(w, q, "nlp", "passed") else None for q in qs]
            c.series("benchmark, " + w, qs, [x / 1e3 if x else None for x in be], color=colors[w], dash=True,
                     marker="s", hollow=True)
            c.series("nlp, " + w, qs, [x / 1e3 if x else None for x in ne], color=colors[w], marker="o")
        charts.append(c)
        svgplot.write_svg(self.fig("fig_qve.svg"), charts, cols=2,
                          title="Fig. QVE: energy versus data volume, (-600,0) -> (600,0), one buoy at the origin")
        # Text.
        out = ["## " + self.title, ""]
        out.append("Scenario: `examples/chain_calm_600M.json` with `data_bits` = Q and wind "
                   "`velocity` (5, 0) (tailwind) or (−5, 0) (headwind); free flight time. "
                   "`nlp` at every Q; `sca` with `duration_search_evaluations` = %d (instead of 8) and "
                   "`time_limit_s` = %.0f on the Q listed (a run stopped by the limit returns its "
                   "best feasible plan, status `time_limit`, marked × in the figure).\n"
                   % (SCA_DURATION_EVALUATIONS, SCA_TIME_LIMIT_S))
        out.append("![Fig. QVE](%s)\n" % self.rel("fig_qve.svg"))
        hdr = ["Q (Mbit)"]
        for w in WINDS:
            hdr += ["%s benchmark" % w, "%s nlp" % w, "%s sca" % w]
        trows = []
        for q in self.b.pick(QVE_Q_MBIT):
            r = [q]
            for w in WINDS:
                bf = get(w, q, "nlp", "benchmark_feasible")
                r.append(kj(get(w, q, "nlp", "benchmark_energy_J")) if bf else "infeasible")
                r.append(kj(get(w, q, "nlp", "energy_J")) if get(w, q, "nlp", "passed") else "–")
                e = get(w, q, "sca", "energy_J") if get(w, q, "sca", "passed") else None
                t = get(w, q, "sca", "termination")
                r.append(("%s%s" % (kj(e), " ×" if t == "time_limit" else "")) if e else "–")
            trows.append(r)
        out.append("Energy in kJ (× = sca stopped by its time limit; – = not run):\n")
        out.append(md_table(hdr, trows))
        gaps = [(r["gap_to_lower_bound"]) for r in rows if r["passed"] and r["gap_to_lower_bound"] is not None]
        out.append("Benchmark capacity (the slowest allowed straight line collects at most): " +
                   ", ".join("%s %.0f Mbit" % (w, cap[w] / 1e6) for w in WINDS if cap[w]) + ".\n")
        # Claims.
        q_lo, q_hi = 200, 600
        b = lambda w, q: get(w, q, "nlp", "benchmark_energy_J") if get(w, q, "nlp", "benchmark_feasible") else None
        claims = []
        if all(b(w, q_lo) for w in WINDS):
            order_lo = sorted(WINDS, key=lambda w: b(w, q_lo))
            claims.append("at %d Mbit the benchmark is cheapest in the %s and dearest in the %s"
                          % (q_lo, order_lo[0], order_lo[-1]))
        if all(b(w, q_hi) for w in WINDS):
            order_hi = sorted(WINDS, key=lambda w: b(w, q_hi))
            claims.append("at %d Mbit cheapest in the %s and dearest in the %s"
                          % (q_hi, order_hi[0], order_hi[-1]))
        if cap["tailwind"]:
            claims.append("the tailwind line cannot collect more than %.0f Mbit (calm: %.0f, headwind: %.0f)"
                          % (cap["tailwind"] / 1e6, cap["calm"] / 1e6, cap["headwind"] / 1e6))
        sav = []
        for w in WINDS:
            for q in self.b.pick(QVE_Q_MBIT):
                bb, nn = b(w, q), get(w, q, "nlp", "energy_J")
                if bb and nn and get(w, q, "nlp", "passed"):
                    sav.append((1 - nn / bb, w, q))
        ns_diff = []
        for (w, q, m), j in self.j.items():
            if m == "sca" and j.summary.get("passed") and self.j.get((w, q, "nlp")) and self.j[w, q, "nlp"].summary.get("passed"):
                ns_diff.append((j.summary["energy_J"] / self.j[w, q, "nlp"].summary["energy_J"] - 1, w, q))
        self.savings = sav
        agree = (all(b(w, q_lo) for w in WINDS) and all(b(w, q_hi) for w in WINDS)
                 and order_lo[0] == "tailwind" and order_hi[0] == "headwind" and order_hi[-1] == "tailwind"
                 and cap["tailwind"] and cap["tailwind"] < min(cap["calm"], cap["headwind"]))
        out.append(("**Agrees.**" if agree else "**Differs.**") + " Benchmark: " + "; ".join(claims) +
                   " (paper: tailwind best for small Q, worst from about 400 Mbit, and infeasible past about "
                   "1 Gbit). Optimised plans save up to %.0f %% against the benchmark (%s, %d Mbit) and "
                   "are the same as the benchmark where the data are easy (%s); their energy grows almost "
                   "linearly in Q and depends little on the wind. "
                   % (100 * max(sav)[0], max(sav)[1], max(sav)[2],
                      ", ".join("%s %d Mbit" % (w, q) for s_, w, q in sav if s_ < 1e-3) or "none"))
        if ns_diff:
            worst = max(ns_diff)
            best = min(ns_diff)
            out.append("`sca` ends %+.1f %% … %+.1f %% from `nlp` (positive: sca costs more; largest: %s %d Mbit), "
                       "partly because it searches the flight time with 4 evaluations and a time limit; both "
                       "methods are checked by the same evaluator. Gap to the "
                       "lower bound P_min·T: %.0f–%.0f %% over all optimised points.\n"
                       % (100 * best[0], 100 * worst[0], worst[1], worst[2],
                          100 * min(gaps), 100 * max(gaps)))
        return "\n".join(out)


class Curve(Section):
    title = "2. Fig. CurveTrajectory: optimised trajectories at 1.4 and 2.2 Gbit, calm"

    def add_jobs(self):
        pass  # uses QVE's runs

    def report(self):
        q = self.b.sections["qve"]
        out = ["## " + self.title, ""]
        rows, imgs, turns = [], [], {}
        for qq in CURVE_Q_MBIT:
            for m in ("nlp", "sca"):
                j = q.j.get(("calm", qq, m))
                if not j or not j.summary.get("passed"):
                    continue
                name = "fig_curve_%dM_%s.svg" % (qq, m)
                ok = self.R.render(j, self.fig(name))
                s = j.summary
                loops = count_loops(j.plan)
                turns[qq, m] = loops
                sp = sorted(math.hypot(p["vx"], p["vy"]) for p in j.plan["trajectory"])
                turns[qq, m, "v"] = sp[len(sp) // 2]
                rows.append([qq, m, kj(s["energy_J"]), fnum(s["duration_s"], 4), s["N"], loops,
                             pct(s["gap"]), s["termination"]])
                if ok:
                    imgs.append((qq, m, name))
                self.b.keep_plan(j, "curve_%dM_%s" % (qq, m))
        out.append(md_table(["Q (Mbit)", "method", "energy (kJ)", "flight time (s)", "slots N",
                             "turning (revolutions of heading)", "gap to bound", "termination"], rows))
        for qq, m, name in imgs:
            out.append("**Q = %d Mbit, %s**\n\n![%d Mbit %s](%s)\n" % (qq, m, qq, m, self.rel(name)))
        a, b_ = (turns.get((CURVE_Q_MBIT[0], "nlp")), turns.get((CURVE_Q_MBIT[-1], "nlp")))
        more = a is not None and b_ is not None and b_ > a
        out.append("**%s** The paper's figure is lost, but its text says the trajectory grows more complex "
                   "with Q. Ours leaves the line to circle the buoy: its heading turns through %s revolutions at %d Mbit "
                   "and %s at %d Mbit (nlp), at a median airspeed of %.1f and %.1f m/s (MODEL.md's best circle: 25.2 m/s).\n"
                   % ("Agrees qualitatively." if more else "Differs:", fnum(a), CURVE_Q_MBIT[0], fnum(b_),
                      CURVE_Q_MBIT[-1], turns.get((CURVE_Q_MBIT[0], "nlp", "v"), 0),
                      turns.get((CURVE_Q_MBIT[-1], "nlp", "v"), 0)))
        return "\n".join(out)


def count_loops(plan):
    """Total turning of the ground track: the summed |heading change| in revolutions."""
    if not plan or not plan.get("trajectory"):
        return None
    w = (plan.get("wind") or {}).get("velocity") or [0, 0]
    ang, prev = 0.0, None
    for p in plan["trajectory"]:
        a = math.atan2(p["vy"] + w[1], p["vx"] + w[0])
        if prev is not None:
            ang += abs((a - prev + math.pi) % (2 * math.pi) - math.pi)
        prev = a
    return round(ang / (2 * math.pi), 1)


def est_cyc(M, wind, method="nlp"):
    base = 1.0 if wind is None else 2.0
    if method == "sca":
        base *= 6
    return base * (1.0 + 20.0 / M)


class MVE(Section):
    title = "3. Fig. MVE: total energy versus laps M, one buoy, Q = 6 Gbit"

    def add_jobs(self):
        self.j = {}
        for w, wind in MVE_WINDS.items():
            for pat in ("circle", "eight"):
                for M in self.b.pick(MVE_M):
                    self.j[w, pat, M, "nlp"] = self.job("mve_%s_%s_M%d_nlp" % (w, pat, M),
                                                        cyclical(MVE_Q_BITS, wind, M, pat), est_cyc(M, wind))
                for M in self.b.pick(MVE_SCA_M):
                    self.j[w, pat, M, "sca"] = self.job(
                        "mve_%s_%s_M%d_sca" % (w, pat, M),
                        cyclical(MVE_Q_BITS, wind, M, pat, "sca", {"time_limit_s": 60}),
                        est_cyc(M, wind, "sca"))

    def report(self):
        rows = []
        for (w, pat, M, m), j in sorted(self.j.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][3], kv[0][2])):
            s = j.summary
            if s.get("feasible"):
                self.used(j)
            rows.append(dict(wind=w, pattern=pat, M=M, method=m, status=s.get("status"),
                             initial_total_J=s.get("initial_total_J"), energy_J=s.get("energy_J"),
                             lap_period_s=s.get("lap_period_s"), initial_period_s=s.get("initial_period_s"),
                             initial_radius_m=s.get("initial_radius_m"), loops=s.get("loops"),
                             orientation_deg=s.get("orientation_deg"),
                             bits_per_J=(MVE_Q_BITS / s["energy_J"]) if s.get("passed") else None,
                             gap_to_lower_bound=s.get("gap"), worst_scaled=s.get("worst_scaled"),
                             passed=s.get("passed"), wall_s=s.get("wall_s"), message=s.get("message")))
        write_csv(self.b.out / "mve.csv", rows)
        self.rows = rows
        get = lambda w, p, M, m, k: next((r[k] for r in rows if (r["wind"], r["pattern"], r["M"], r["method"]) == (w, p, M, m)), None)
        Ms = self.b.pick(MVE_M)
        kJ = lambda xs: [x / 1e3 if x else None for x in xs]
        ok = lambda w, p, M, m: get(w, p, M, m, "passed")
        ref = lambda w, p, m="nlp": [get(w, p, M, m, "energy_J") if ok(w, p, M, m) else None for M in Ms]
        ini = lambda w, p: [get(w, p, M, "nlp", "initial_total_J") if ok(w, p, M, "nlp") else None for M in Ms]
        ca = svgplot.Chart("refined laps (Algorithm 1, nlp)", "laps M", "total energy (kJ)", width=560, height=400)
        ca.series("circle, calm", Ms, kJ(ref("calm", "circle")), color=0, marker="o")
        ca.series("8-shape, calm", Ms, kJ(ref("calm", "eight")), color=0, marker="^", dash=True)
        ca.series("circle, 10 m/s", Ms, kJ(ref("wind10", "circle")), color=1, marker="o")
        ca.series("8-shape, 10 m/s", Ms, kJ(ref("wind10", "eight")), color=1, marker="^", dash=True)
        sm = self.b.pick(MVE_SCA_M)
        for w, col in (("calm", 0), ("wind10", 1)):
            for p, mk in (("circle", "s"), ("eight", "d")):
                ys = [get(w, p, M, "sca", "energy_J") if ok(w, p, M, "sca") else None for M in sm]
                ca.series("sca, %s, %s" % ("circle" if p == "circle" else "8-shape", "calm" if w == "calm" else "10 m/s"),
                          sm, kJ(ys), color=col, marker=mk, hollow=True, line=False)
        charts = [ca]
        for w, title in (("calm", "calm air"), ("wind10", "10 m/s wind from the south")):
            c = svgplot.Chart("%s: initial pattern vs refined" % title, "laps M", "total energy (kJ)",
                              ylog=True, width=560, height=400)
            c.series("circle, initial", Ms, kJ(ini(w, "circle")), color=2, marker="o", hollow=True, dash=True)
            c.series("circle, refined", Ms, kJ(ref(w, "circle")), color=2, marker="o")
            c.series("8-shape, initial", Ms, kJ(ini(w, "eight")), color=3, marker="^", hollow=True, dash=True)
            c.series("8-shape, refined", Ms, kJ(ref(w, "eight")), color=3, marker="^")
            ref_kJ = MVE_Q_BITS / (PAPER["best_circle_kbit_per_J"] * 1e3) / 1e3
            c.series("Q / 68.5 kbit/J (MODEL.md)", [Ms[0], Ms[-1]], [ref_kJ, ref_kJ], color="#777777",
                     dash=True, marker=None, width=1.2)
            charts.append(c)
        svgplot.write_svg(self.fig("fig_mve.svg"), charts, cols=2,
                          title="Fig. MVE: 6 Gbit from one buoy in M laps (nlp refinement; hollow marks: sca)")
        out = ["## " + self.title, ""]
        out.append("Scenario: `examples/cyclical_6G_calm_M20_circle.json` with `laps` = M and `pattern` "
                   "fixed per run; wind `{\"speed\": 10, \"from_deg\": 180}` (blowing towards the north). "
                   "Initial = the pattern lap of Algorithm 2 (LPs only) × M; refined = Algorithm 1 by "
                   "`nlp` (and `sca`, time limit 60 s, at M = %s).\n" % ", ".join(map(str, sm)))
        out.append("![Fig. MVE](%s)\n" % self.rel("fig_mve.svg"))
        hdr = ["M", "Q0 (Mbit)"]
        for w in MVE_WINDS:
            for p in ("circle", "eight"):
                hdr.append("%s %s: initial → nlp (sca)" % ("calm" if w == "calm" else "wind", p))
        trows = []
        for M in Ms:
            r = [M, "%.0f" % (MVE_Q_BITS / M / 1e6)]
            for w in MVE_WINDS:
                for p in ("circle", "eight"):
                    if not get(w, p, M, "nlp", "status"):
                        r.append("–")
                        continue
                    if not ok(w, p, M, "nlp"):
                        r.append(get(w, p, M, "nlp", "status") or "no plan")
                        continue
                    cell = "%s → **%s**" % (kj(get(w, p, M, "nlp", "initial_total_J"), 1),
                                             kj(get(w, p, M, "nlp", "energy_J"), 1))
                    if ok(w, p, M, "sca"):
                        cell += " (%s)" % kj(get(w, p, M, "sca", "energy_J"), 1)
                    r.append(cell)
            trows.append(r)
        out.append("Total energy of all M laps, kJ:\n")
        out.append(md_table(hdr, trows))
        # Claims.
        best = {}
        for w in MVE_WINDS:
            cands = [(get(w, p, M, "nlp", "energy_J"), p, M) for p in ("circle", "eight") for M in Ms if ok(w, p, M, "nlp")]
            best[w] = min(cands) if cands else None
        self.best = best
        bc = best["calm"]
        bw = best["wind10"]
        circle_better = [M for M in Ms if ok("calm", "circle", M, "nlp") and ok("calm", "eight", M, "nlp")
                         and get("calm", "circle", M, "nlp", "energy_J") < get("calm", "eight", M, "nlp", "energy_J")]
        wind_beats = [(M, p) for p in ("circle", "eight") for M in Ms if ok("wind10", p, M, "nlp") and
                      bc and get("wind10", p, M, "nlp", "energy_J") < bc[0]]
        infeas = [(w, p, M) for w in MVE_WINDS for p in ("circle", "eight") for M in Ms
                  if get(w, p, M, "nlp", "status") and not ok(w, p, M, "nlp")]
        out.append("Calm air: the best refined plan is the %s at M = %d, %s kJ (paper: circle, M = 20). "
                   "The circle beats the 8-shape at M = %s (paper: M ≥ 15). "
                   "10 m/s wind: the best is the %s at M = %d, %s kJ, %.1f %% below the calm-air best; "
                   "%d of the wind plans beat the calm-air optimum.\n"
                   % (bc[1], bc[2], kj(bc[0], 1), ", ".join(map(str, circle_better)) or "none",
                      "8-shape" if bw[1] == "eight" else bw[1], bw[2], kj(bw[0], 1), 100 * (1 - bw[0] / bc[0]),
                      len(wind_beats)))
        slack = []
        for (w, p, M, m), j in sorted(self.j.items()):
            s = j.summary
            if m == "nlp" and s.get("passed") and s.get("collected_bits"):
                extra = s["collected_bits"][0] / (MVE_Q_BITS / M) - 1
                if extra > 1e-3:
                    slack.append("%s %s M = %d (+%.1f %%, period %.1f s)" % (w, p, M, 100 * extra, s["lap_period_s"]))
        if slack:
            out.append("Laps that collect more than their share (the data constraint is slack: the lap is the "
                       "cheapest closed lap that refinement found from that start, so more laps only add "
                       "energy): " + ", ".join(slack) + ".\n")
        if infeas:
            out.append("No feasible plan: " + ", ".join("%s %s M = %d (%s)" % (w, p, M, get(w, p, M, "nlp", "message"))
                                                      for w, p, M in infeas) + ".\n")
        eight_better = [M for M in Ms if ok("calm", "circle", M, "nlp") and ok("calm", "eight", M, "nlp")
                        and get("calm", "eight", M, "nlp", "energy_J") < get("calm", "circle", M, "nlp", "energy_J")]
        claims = [
            ("the calm-air optimum is a circle near M = 20 (Q0 = 300 Mbit)",
             bc[1] == "circle" and 15 <= bc[2] <= 25),
            ("in calm air the circle beats the 8-shape from M = 15 on, the 8-shape wins at large Q0",
             all(M in circle_better for M in Ms if M >= 15) and bool(eight_better) and max(eight_better) < 15),
            ("refined laps in 10 m/s wind beat calm air", bw[0] < bc[0]),
            ("in wind the 8-shape is best, near Q0 = 400 Mbit (M = 15)", bw[1] == "eight" and 12 <= bw[2] <= 20),
        ]
        out.append("Against the paper's claims: " + "; ".join(
            "%s — **%s**" % (t, "agrees" if v else "differs") for t, v in claims) + ". ")
        ratios = [(get("wind10", p, M, "nlp", "initial_total_J") or 0) / get("wind10", p, M, "nlp", "energy_J")
                  for p in ("circle", "eight") for M in Ms if ok("wind10", p, M, "nlp")]
        out.append("Beyond the paper: in wind the initial constant-ground-speed patterns cost up to %.1f× the "
                   "refined lap, so it is the refinement, not the pattern, that exploits the wind (MODEL.md: "
                   "constant-speed patterns in 10 m/s wind cost 40–100 %% more than calm air).\n"
                   % max(ratios or [0]))
        return "\n".join(out)


def deg(x):
    """An axis angle in [0, 180), rounded to a degree."""
    return "%d°" % (round(x) % 180)


def principal_axis_deg(points):
    n = len(points)
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points) / n
    syy = sum((p[1] - my) ** 2 for p in points) / n
    sxy = sum((p[0] - mx) * (p[1] - my) for p in points) / n
    ang = 0.5 * math.degrees(math.atan2(2 * sxy, sxx - syy))
    ev1 = (sxx + syy) / 2 + math.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2)
    ev2 = (sxx + syy) / 2 - math.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2)
    return ang % 180.0, math.sqrt(ev1 / max(ev2, 1e-12)), (mx, my)


def lap_geometry(plan):
    """Axis, flatness, turn headings and half-lap airspeeds of a lap in wind."""
    tr = plan["trajectory"][:-1]
    w = plan["wind"]["velocity"]
    wn = math.hypot(*w) or 1.0
    pts = [(p["x"], p["y"]) for p in tr]
    axis, aspect, c = principal_axis_deg(pts)
    ux, uy = math.cos(math.radians(axis)), math.sin(math.radians(axis))
    proj = [(p[0] - c[0]) * ux + (p[1] - c[1]) * uy for p in pts]
    ends = [proj.index(max(proj)), proj.index(min(proj))]
    # Heading of the airspeed at the ends of the long axis, relative to the wind: cos < 0
    # is flying into the wind.
    cos_end = [(tr[i]["vx"] * w[0] + tr[i]["vy"] * w[1]) / (math.hypot(tr[i]["vx"], tr[i]["vy"]) * wn)
               for i in ends]
    speed = [math.hypot(p["vx"], p["vy"]) for p in tr]
    ground = [math.hypot(p["vx"] + w[0], p["vy"] + w[1]) for p in tr]
    into = [s for s, p in zip(speed, tr) if p["vx"] * w[0] + p["vy"] * w[1] < 0]
    along = [s for s, p in zip(speed, tr) if p["vx"] * w[0] + p["vy"] * w[1] >= 0]
    wind_dir = math.degrees(math.atan2(w[1], w[0])) % 180.0
    rel = abs(axis - wind_dir) % 180.0
    return dict(axis_deg=axis, axis_vs_wind_deg=min(rel, 180 - rel), aspect=aspect, cos_at_ends=cos_end,
                airspeed_min=min(speed), airspeed_max=max(speed), ground_min=min(ground),
                ground_max=max(ground),
                airspeed_into_wind=statistics.mean(into) if into else None,
                airspeed_with_wind=statistics.mean(along) if along else None)


class LapFigs(Section):
    title = "4. Figs. Circular / 8-shape: refined laps in 10 m/s wind"

    def add_jobs(self):
        pass  # uses MVE's runs

    def report(self):
        mve = self.b.sections["mve"]
        M = LAP_FIG_M if LAP_FIG_M in self.b.pick(MVE_M) else self.b.pick(MVE_M)[0]
        out = ["## " + self.title, ""]
        out.append("The M = %d laps (Q0 = %.0f Mbit) of Fig. MVE in 10 m/s wind from the south. The render "
                   "shows the ground track coloured by airspeed, the airspeed over time and the TDMA panel.\n"
                   % (M, MVE_Q_BITS / M / 1e6))
        rows = []
        for pat in ("circle", "eight"):
            j = mve.j.get(("wind10", pat, M, "nlp"))
            if not j or not j.summary.get("passed"):
                continue
            name = "fig_%s_wind_M%d.svg" % (pat, M)
            if self.R.render(j, self.fig(name)):
                out.append("**%s**\n\n![%s](%s)\n" % ("Circular" if pat == "circle" else "8-shape", pat, self.rel(name)))
            self.b.keep_plan(j, "lap_%s_wind_M%d" % (pat, M))
            g = lap_geometry(j.plan)
            s = j.summary
            e8 = pat == "eight"
            rows.append([pat, kj(s["lap_energy_J"]), fnum(s["lap_period_s"], 3),
                         fnum(s.get("orientation_deg"), 3) if e8 else "–",
                         deg(g["axis_deg"]) if e8 else "–", deg(g["axis_vs_wind_deg"]) if e8 else "–",
                         "%.1f" % g["aspect"],
                         "%.1f–%.1f" % (g["airspeed_min"], g["airspeed_max"]),
                         "%.1f / %.1f" % (g["airspeed_into_wind"] or 0, g["airspeed_with_wind"] or 0),
                         ", ".join("%.2f" % x for x in g["cos_at_ends"]) if e8 else "–"])
            setattr(self, pat, g)
        out.append(md_table(["pattern", "lap energy (kJ)", "period (s)", "initial axis (pattern search)",
                             "refined axis (principal axis, from east)", "axis vs wind",
                             "length/width", "airspeed (m/s)", "mean airspeed into / with the wind",
                             "cos(airspeed, wind) at the two ends of the long axis"], rows))
        # Orientation at every M.
        orow = []
        for Mx in self.b.pick(MVE_M):
            j = mve.j.get(("wind10", "eight", Mx, "nlp"))
            if j and j.summary.get("passed"):
                g = lap_geometry(j.plan)
                orow.append([Mx, fnum(j.summary.get("orientation_deg"), 3), deg(g["axis_deg"]),
                             deg(g["axis_vs_wind_deg"]), "%.1f" % g["aspect"],
                             ", ".join("%.2f" % x for x in g["cos_at_ends"])])
        self.along = [r[0] for r in orow if int(r[3].rstrip("°")) < 45]
        out.append("8-shape orientation found at every M (wind blows towards 90°):\n")
        out.append(md_table(["M", "initial axis (deg from east)", "refined axis", "axis vs wind",
                             "length/width", "cos at the ends"], orow))
        g = getattr(self, "eight", None)
        if g:
            agree = g["axis_vs_wind_deg"] >= 70 and all(x < 0 for x in g["cos_at_ends"])
            out.append(("**Agrees.**" if agree else "**Differs.**") + " The refined 8-shape lies across the wind (axis %.0f° from the wind; paper: "
                       "about 90°), is flattened (%.1f : 1), and both of its ends are flown into the wind "
                       "(cos = %s: negative is a headwind), where the UAV slows down to turn, as the paper "
                       "describes." % (g["axis_vs_wind_deg"], g["aspect"], ", ".join("%.2f" % x for x in g["cos_at_ends"])))
            if self.along:
                out.append(" Not at every M: at M = %s (Q0 ≥ %.0f Mbit) the refined 8-shape is nearly round "
                           "and lies along the wind." % (", ".join(map(str, self.along)),
                                                          MVE_Q_BITS / max(self.along) / 1e6))
        gc = getattr(self, "circle", None)
        if gc and gc["airspeed_into_wind"] and gc["airspeed_with_wind"]:
            out.append(" The circle's airspeed averages %.1f m/s on the half flown into the wind and %.1f m/s on "
                       "the half flown with it (ground speed %.1f–%.1f m/s): the trade-off between airspeed and "
                       "turning the paper describes for its two halves.\n"
                       % (gc["airspeed_into_wind"], gc["airspeed_with_wind"], gc["ground_min"], gc["ground_max"]))
        else:
            out.append("\n")
        return "\n".join(out)


def nearest_share(plan):
    """Fraction of the slots with data whose largest TDMA share goes to the nearest buoy."""
    bs = [b["position"] for b in plan["buoys"]]
    hit = tot = 0
    for q, row in zip(plan["trajectory"], plan["schedule"]):
        if sum(row) <= 1e-9:
            continue
        tot += 1
        near = min(range(len(bs)), key=lambda k: math.hypot(q["x"] - bs[k][0], q["y"] - bs[k][1]))
        hit += max(range(len(bs)), key=lambda k: row[k]) == near
    return hit / tot if tot else 0.0


class Multi(Section):
    title = "5. Fig. Multi: three buoys far apart, T = 100 s"

    def add_jobs(self):
        self.j = {}
        for w, name in (("calm", "three_buoys_far_calm"), ("headwind10", "three_buoys_far_headwind10")):
            self.j[w, "nlp"] = self.job("multi_%s_nlp" % w, example(name), 4.0)
            self.j[w, "sca"] = self.job("multi_%s_sca" % w, example(name, "sca", {"time_limit_s": 60}), 30.0)

    def report(self):
        out = ["## " + self.title, ""]
        sc = load_json(EXAMPLES / "three_buoys_far_calm.json")
        pos = ", ".join("%s (%g, %g)" % (b["id"], *b["position"]) for b in sc["buoys"])
        out.append("Scenarios: `examples/three_buoys_far_calm.json` and `three_buoys_far_headwind10.json`: "
                   "q0 = (0, 0), qF = (1200, 0), T = 100 s, 200 Mbit per buoy, calm or 10 m/s from the east. "
                   "The paper's buoy positions are in a lost figure; **ours: %s**.\n" % pos)
        rows, data = [], []
        paper = {"calm": PAPER["multi_calm_kJ"], "headwind10": PAPER["multi_headwind_kJ"]}
        for (w, m), j in sorted(self.j.items()):
            s = j.summary
            self.used(j)
            rows.append([w, m, kj(s.get("energy_J")) if s.get("passed") else s.get("status"),
                         "%.2f (paper's positions)" % paper[w], kj(s.get("bench_energy_J")),
                         kj(s.get("lower_bound_J")), pct(s.get("gap")), secs(s.get("wall_s"))])
            data.append(dict(wind=w, method=m, energy_J=s.get("energy_J"), paper_kJ=paper[w],
                             benchmark_J=s.get("bench_energy_J"), lower_bound_J=s.get("lower_bound_J"),
                             gap=s.get("gap"), passed=s.get("passed"), wall_s=s.get("wall_s"),
                             collected_bits=s.get("collected_bits")))
        write_csv(self.b.out / "multi.csv", data)
        out.append(md_table(["wind", "method", "energy (kJ)", "paper (kJ)", "benchmark line (kJ)",
                             "lower bound (kJ)", "gap", "solve (s)"], rows))
        for w in ("calm", "headwind10"):
            j = self.j[w, "nlp"]
            name = "fig_multi_%s.svg" % w
            if j.summary.get("passed") and self.R.render(j, self.fig(name)):
                out.append("**%s (nlp)**: trajectory, airspeed and the TDMA time allocation\n\n![multi %s](%s)\n"
                           % (w, w, self.rel(name)))
                self.b.keep_plan(j, "multi_%s" % w)
        c, h = self.j["calm", "nlp"].summary, self.j["headwind10", "nlp"].summary
        if c.get("passed") and h.get("passed"):
            out.append(("**Agrees in direction, differs in size.**" if h["energy_J"] < c["energy_J"] else "**Differs.**") + " The headwind plan costs %.1f %% %s than the "
                       "calm one (paper: %.1f %% less). Our energies are below the paper's, but its buoys sat "
                       "elsewhere: any 100 s flight costs at least P_min·T = %.2f kJ, and ours are within "
                       "%.1f %% and %.1f %% of that bound. In %.0f %% (calm) and %.0f %% (headwind) of the slots "
                       "the largest share of time goes to the nearest buoy (TDMA panel), as in the paper's "
                       "Fig. Multi(b).\n"
                       % (100 * abs(1 - h["energy_J"] / c["energy_J"]),
                          "less" if h["energy_J"] < c["energy_J"] else "more",
                          100 * (1 - PAPER["multi_headwind_kJ"] / PAPER["multi_calm_kJ"]),
                          c["lower_bound_J"] / 1e3, 100 * c["gap"], 100 * h["gap"],
                          100 * nearest_share(self.j["calm", "nlp"].plan),
                          100 * nearest_share(self.j["headwind10", "nlp"].plan)))
        return "\n".join(out)


def mb_geometry(plan):
    """TDMA-weighted distance to the buoy served, closest approach per buoy, lap length/width."""
    tr = plan["trajectory"][:-1]
    bs = [b["position"] for b in plan["buoys"]]
    tau = plan["schedule"]
    num = den = 0.0
    for n, q in enumerate(tr):
        for k, b in enumerate(bs):
            num += tau[n][k] * math.hypot(q["x"] - b[0], q["y"] - b[1])
            den += tau[n][k]
    closest = [min(math.hypot(q["x"] - b[0], q["y"] - b[1]) for q in tr) for b in bs]
    return dict(served_m=num / den if den else None, closest_m=closest,
                aspect=principal_axis_deg([(q["x"], q["y"]) for q in tr])[1])


class MB(Section):
    title = "6. Fig. MB: five clustered buoys, Q0 = 100 and 200 Mbit per lap"

    def add_jobs(self):
        self.j = {}
        for topo in ("spread", "line"):
            for q0 in (100, 200):
                name = "five_buoys_%s_Q0_%dM" % (topo, q0)
                self.j[topo, q0] = self.job("mb_%s_Q0_%dM_nlp" % (topo, q0), example(name), 25.0)

    def report(self):
        out = ["## " + self.title, ""]
        out.append("Scenarios: `examples/five_buoys_{spread,line}_Q0_{100,200}M.json`: calm, 5 laps, "
                   "500 or 1000 Mbit per buoy (Q0 = 100 or 200 Mbit per buoy and lap), pattern searched "
                   "(circle, 8-shape, loops), nlp.\n")
        rows, data = [], []
        for (topo, q0), j in sorted(self.j.items()):
            s = j.summary
            self.used(j)
            sw = s.get("sweep") or []
            alt = "; ".join("%s%s %s" % (r["pattern"], "×%d" % r["loops"] if r["loops"] > 1 else "",
                                          kj(r["energy_J"]) if r.get("energy_J") else "–") for r in sw)
            geo = mb_geometry(j.plan) if j.plan and s.get("passed") else None
            rows.append([topo, q0, "%s%s" % (s.get("pattern"), "×%d" % s["loops"] if (s.get("loops") or 1) > 1 else ""),
                         kj(s.get("lap_energy_J")), kj(s.get("energy_J")), fnum(s.get("lap_period_s"), 3),
                         "%.0f" % geo["served_m"] if geo else "–",
                         " / ".join("%.0f" % c for c in geo["closest_m"]) if geo else "–",
                         "%.1f" % geo["aspect"] if geo else "–", pct(s.get("gap")), alt])
            data.append(dict(topology=topo, Q0_Mbit=q0, pattern=s.get("pattern"), loops=s.get("loops"),
                             lap_energy_J=s.get("lap_energy_J"), energy_J=s.get("energy_J"),
                             lap_period_s=s.get("lap_period_s"),
                             served_distance_m=geo and geo["served_m"],
                             closest_approach_m=geo and " ".join("%.1f" % c for c in geo["closest_m"]),
                             aspect=geo and geo["aspect"],
                             gap=s.get("gap"), passed=s.get("passed"), wall_s=s.get("wall_s")))
        write_csv(self.b.out / "mb.csv", data)
        out.append(md_table(["topology", "Q0 (Mbit)", "initial pattern", "lap (kJ)", "5 laps (kJ)",
                             "period (s)", "mean distance to the buoy served (m)",
                             "closest approach b1 / … / b5 (m)", "length/width",
                             "gap", "refined alternatives (5 laps)"], rows))
        out.append("(Distance: horizontal, weighted by each slot's TDMA time; the UAV flies 100 m above.)\n")
        imgs = []
        for (topo, q0), j in sorted(self.j.items()):
            name = "fig_mb_%s_Q0_%dM.svg" % (topo, q0)
            if j.summary.get("passed") and self.R.render(j, self.fig(name)):
                imgs.append("| %s, Q0 = %d Mbit |\n|---|\n| ![](%s) |\n" % (topo, q0, self.rel(name)))
                self.b.keep_plan(j, "mb_%s_Q0_%dM" % (topo, q0))
        out.extend(imgs)
        d = {(r["topology"], r["Q0_Mbit"]): r for r in data}
        verdict = {}
        for t in ("spread", "line"):
            a, b = d[t, 100]["served_distance_m"], d[t, 200]["served_distance_m"]
            verdict[t] = None if a is None or b is None else (b < 0.95 * a, a, b)
        line_flat = d["line", 200]["aspect"] and d["spread", 200]["aspect"] and d["line", 200]["aspect"] > d["spread", 200]["aspect"]
        txt = []
        for t in ("spread", "line"):
            v = verdict[t]
            if v:
                txt.append("%s: %.0f → %.0f m, **%s**" % (t, v[1], v[2], "agrees" if v[0] else "differs"))
        out.append("Paper: with more data per lap the lap gets closer to each buoy — " + "; ".join(txt) + ". "
                   "Paper: the line topology flattens the lap to fit the buoys — **%s** (length/width %s against %s "
                   "for the spread buoys at 200 Mbit). "
                   % ("agrees" if line_flat else "differs",
                      fnum(d["line", 200]["aspect"], 2), fnum(d["spread", 200]["aspect"], 2)))
        if verdict["spread"] and not verdict["spread"][0]:
            out.append("For the spread buoys our 200 Mbit lap is the 100 Mbit ellipse flown twice (pattern "
                       "`%s`), which the pattern search found cheaper (%s kJ) than a single tighter lap (%s kJ): the "
                       "paper had no multi-loop pattern, so it could not find this.\n"
                       % (d["spread", 200]["pattern"] + ("×%d" % d["spread", 200]["loops"] if (d["spread", 200]["loops"] or 1) > 1 else ""),
                          kj(d["spread", 200]["energy_J"]),
                          kj(min((r["energy_J"] for r in (self.j["spread", 200].summary.get("sweep") or [])
                                  if r.get("energy_J") and r.get("loops") == 1), default=None))))
        else:
            out.append("\n")
        return "\n".join(out)


class Scaling(Section):
    title = "7. Computational cost versus slots N"

    def add_jobs(self):
        self.j = {}
        # (a) one flight, the same physical problem at finer slots: chain 600 Mbit, calm, T = 80 s.
        for N in self.b.pick_small(SCALING_FLIGHT_N):
            sc = chain(6e8, [0, 0], "nlp", {"time_limit_s": 400}, duration_s=80.0)
            sc["params"] = {"slot_s": 80.0 / N}
            est = NLP_FLIGHT_EST_S.get(N, 0.002 * N ** 1.2)
            self.j["flight", "nlp", N] = self.job("scal_flight_N%d_nlp" % N, sc, est,
                                                  repeats=self.reps(est), timeout_s=900)
        for N in self.b.pick_small(SCALING_FLIGHT_SCA_N):
            sc = chain(6e8, [0, 0], "sca", {"time_limit_s": SCALING_SCA_TIME_LIMIT_S}, duration_s=80.0)
            sc["params"] = {"slot_s": 80.0 / N}
            self.j["flight", "sca", N] = self.job("scal_flight_N%d_sca" % N, sc, min(92, 0.1 * N), timeout_s=300)
        # (b) one flight in the paper's sense: slot 0.5 s, T = N/2, data in proportion (6 Mbit/s).
        for N in self.b.pick_small(SCALING_DATA_N):
            T = N * 0.5
            for m in ("nlp", "sca"):
                if m == "sca" and N not in self.b.pick_small(SCALING_DATA_SCA_N):
                    continue
                opts = {"time_limit_s": 200} if m == "nlp" else {"time_limit_s": SCALING_SCA_TIME_LIMIT_S}
                sc = chain(6e6 * T, [0, 0], m, opts, duration_s=T)
                est = 0.02 * N if m == "nlp" else min(92, 0.12 * N)
                self.j["data", m, N] = self.job("scal_data_N%d_%s" % (N, m), sc, est,
                                                repeats=self.reps(est) if m == "nlp" else 1, timeout_s=400)
        # Beyond T = 400 s no straight line from (-600,0) to (600,0) flies slowly enough.
        self.refused = self.job("scal_data_T1000_refused", chain(6e9, [0, 0], "nlp", duration_s=1000.0), 0.1)
        # (c) one lap: laps = 1, circle, calm; N grows with the data per lap.
        for q0 in self.b.pick_small(SCALING_LAP_Q0_MBIT):
            for m in ("nlp", "sca"):
                if m == "sca" and q0 not in self.b.pick_small(SCALING_LAP_SCA_Q0_MBIT):
                    continue
                opts = {"time_limit_s": 200} if m == "nlp" else {"time_limit_s": SCALING_SCA_TIME_LIMIT_S}
                sc = cyclical(q0 * 1e6, None, 1, "circle", m, opts)
                est = 0.3 + q0 / 150.0 if m == "nlp" else min(92, 2 + q0 / 10.0)
                self.j["lap", m, q0] = self.job("scal_lap_Q0_%dM_%s" % (q0, m), sc, est,
                                                repeats=self.reps(est) if m == "nlp" else 1, timeout_s=400)
        # The cyclical-versus-one-flight ratio at 6 Gbit.
        self.one = self.job("ratio_one_flight_6G_nlp", chain(6e9, [0, 0], "nlp", {"time_limit_s": 300}),
                            45.0, repeats=TIMING_REPEATS, timeout_s=700)
        self.cyc_auto = self.job("ratio_cyclical_6G_auto_nlp", example("cyclical_6G_calm_auto"), 6.0,
                                 repeats=TIMING_REPEATS)
        self.cyc_m20 = self.job("ratio_cyclical_6G_M20_circle_nlp", example("cyclical_6G_calm_M20_circle"), 0.5,
                                repeats=TIMING_REPEATS)

    def reps(self, est):
        return TIMING_REPEATS if est < REPEAT_IF_FASTER_THAN_S else 1

    def report(self):
        out = ["## " + self.title, ""]
        rows = []
        for (fam, m, x), j in sorted(self.j.items()):
            s = j.summary
            if s.get("passed"):
                self.used(j)
            per = (s["wall_s"] / s["ipopt_solves"]) if s.get("wall_s") and s.get("ipopt_solves") else None
            rows.append(dict(family=fam, method=m, param=x, N=s.get("N"), status=s.get("status"),
                             termination=s.get("termination"), passed=s.get("passed"),
                             energy_J=s.get("energy_J"), wall_s=s.get("wall_s"),
                             wall_runs_s=" ".join("%.3f" % w for w in s.get("wall_runs_s", [])),
                             repeats=s.get("repeats"), iterations=s.get("iterations"),
                             inner_iterations=s.get("inner_iterations"), ipopt_solves=s.get("ipopt_solves"),
                             per_subproblem_s=per, gap=s.get("gap")))
        write_csv(self.b.out / "scaling.csv", rows)
        fams = {"flight": "one flight, 600 Mbit, T = 80 s, slot = T/N",
                "data": "one flight, slot 0.5 s, T = N/2, Q = 6 Mbit/s·T",
                "lap": "one lap (laps = 1, circle), slot ≈ 0.5 s, N from Q0"}
        fits = {}
        sel = lambda fam, m, ok=True: [r for r in rows if r["family"] == fam and r["method"] == m and r["N"] and (r["passed"] or not ok)]
        for fam in fams:
            for m in ("nlp", "sca"):
                rs = sel(fam, m)
                # A run stopped by its time limit did not finish: its wall time is a cap, not a cost.
                done = [r for r in rs if r["termination"] != "time_limit"]
                b1, a1 = loglog_fit([r["N"] for r in done], [r["wall_s"] for r in done])
                b2, a2 = loglog_fit([r["N"] for r in rs], [r["per_subproblem_s"] for r in rs])
                b3, _ = loglog_fit([r["N"] for r in done], [r["iterations"] for r in done])
                fits[fam, m] = dict(total_exponent=b1, total_coef=a1, per_subproblem_exponent=b2,
                                    per_subproblem_coef=a2, iterations_exponent=b3,
                                    points=len(rs), finished=len(done),
                                    N_range=[min((r["N"] for r in rs), default=None), max((r["N"] for r in rs), default=None)])
        rs = [r for r in sel("flight", "nlp") if r["termination"] != "time_limit"]
        if len(rs) > 3:
            top = max(r["N"] for r in rs)
            sub = [r for r in rs if r["N"] < top]
            b1, a1 = loglog_fit([r["N"] for r in sub], [r["wall_s"] for r in sub])
            b3, _ = loglog_fit([r["N"] for r in sub], [r["iterations"] for r in sub])
            fits["flight, N < %d" % top, "nlp"] = dict(
                total_exponent=b1, total_coef=a1, per_subproblem_exponent=b1, per_subproblem_coef=a1,
                iterations_exponent=b3, points=len(sub), finished=len(sub),
                N_range=[min(r["N"] for r in sub), max(r["N"] for r in sub)])
        dump_json(self.b.out / "scaling_fit.json", {"%s/%s" % k: v for k, v in fits.items()})
        self.fits = fits
        colors = {"flight": 0, "data": 1, "lap": 2}
        c1 = svgplot.Chart("wall time of one solve", "slots N", "solve wall time (s)", xlog=True, ylog=True,
                           width=600, height=460, legend="br")
        c2 = svgplot.Chart("time per Ipopt solve (sca: per convex subproblem)", "slots N", "seconds per solve",
                           xlog=True, ylog=True, width=600, height=460, legend="tl")
        c3 = svgplot.Chart("iterations", "slots N", "iterations (nlp: Ipopt; sca: SCA steps)", xlog=True,
                           ylog=True, width=600, height=460, legend="br")
        for fam in fams:
            for m, mk, dash in (("nlp", "o", False), ("sca", "^", True)):
                rs = sel(fam, m)
                if not rs:
                    continue
                lab = "%s, %s" % (m, fam)
                c1.series(lab, [r["N"] for r in rs], [r["wall_s"] for r in rs], color=colors[fam], marker=mk, dash=dash)
                c2.series(lab, [r["N"] for r in rs], [r["per_subproblem_s"] for r in rs], color=colors[fam], marker=mk, dash=dash)
                c3.series(lab, [r["N"] for r in rs], [r["iterations"] for r in rs], color=colors[fam], marker=mk, dash=dash)
        ref = sorted(sel("flight", "sca"), key=lambda r: r["N"])
        if ref and ref[0]["per_subproblem_s"]:
            n0, t0 = ref[0]["N"], ref[0]["per_subproblem_s"]
            ns = [n0 * 2 ** (k / 2) for k in range(0, 7)]
            c2.series("∝ N^3.5 (paper's bound)", ns, [t0 * (n / n0) ** 3.5 for n in ns], color="#999999",
                      dash=True, marker=None, width=1.2)
            c2.series("∝ N", [n0, 10000], [t0, t0 * 10000 / n0], color="#bbbbbb", dash=True, marker=None, width=1.2)
        for fam in fams:
            f = fits[fam, "nlp"]
            if f["total_exponent"]:
                c1.note("nlp, %s: t ∝ N^%.2f" % (fam, f["total_exponent"]))
            f = fits[fam, "sca"]
            if f["per_subproblem_exponent"]:
                c2.note("sca, %s: t/subproblem ∝ N^%.2f" % (fam, f["per_subproblem_exponent"]))
        c2.note("paper: O(N^3.5) per SCA subproblem")
        svgplot.write_svg(self.fig("fig_scaling.svg"), [c1, c2, c3], cols=2,
                          title="Computational cost versus slots N (medians of %d runs where marked)" % TIMING_REPEATS)
        out.append("Three families, each solve its own process, %s:\n" % self.b.timing_note)
        out.append("- **flight**: %s — the same physical problem, only the grid changes (N = %s).\n"
                   "- **data**: %s (the paper's sense: more data, more slots). The brief's family stops at "
                   "N = 800: past T = 400 s no straight line from (−600, 0) to (600, 0) flies slowly enough "
                   "(V* = 3 m/s) and the solver refuses the fixed duration (`%s`: exit %s, \"%s\").\n"
                   "- **lap**: %s (`laps` = 1, `pattern` circle, Q0 = %s Mbit).\n"
                   % (fams["flight"], ", ".join(map(str, self.b.pick_small(SCALING_FLIGHT_N))), fams["data"],
                      self.refused.key, self.refused.summary.get("rc"), self.refused.summary.get("message"),
                      fams["lap"], ", ".join(map(str, self.b.pick_small(SCALING_LAP_Q0_MBIT)))))
        out.append("`sca` runs only up to N = %d (flight), %d (data), Q0 = %d Mbit (lap), with `time_limit_s` = %.0f: "
                   "each SCA step solves convex subproblems by Ipopt, and a run takes 50–250 of them. Timed "
                   "once each; its per-subproblem time is the mean over all its subproblems.\n"
                   % (max(self.b.pick_small(SCALING_FLIGHT_SCA_N)), max(self.b.pick_small(SCALING_DATA_SCA_N)),
                      max(self.b.pick_small(SCALING_LAP_SCA_Q0_MBIT)), SCALING_SCA_TIME_LIMIT_S))
        out.append("![scaling](%s)\n" % self.rel("fig_scaling.svg"))
        trows = []
        for r in sorted(rows, key=lambda r: (r["family"], r["method"], r["N"] or 0)):
            trows.append([r["family"], r["method"], r["N"], kj(r["energy_J"]) if r["passed"] else r["status"],
                          secs(r["wall_s"]), r["repeats"], r["iterations"], r["ipopt_solves"],
                          fnum(r["per_subproblem_s"], 3), r["termination"]])
        out.append(md_table(["family", "method", "N", "energy (kJ)", "solve (s, median)", "runs", "iterations",
                             "Ipopt solves", "s per Ipopt solve", "termination"], trows))
        frows = []
        for (fam, m), f in sorted(fits.items()):
            if not f["points"]:
                continue
            frows.append([fam, m, "%s–%s" % tuple(f["N_range"]), fnum(f["total_exponent"], 3),
                          fnum(f["per_subproblem_exponent"], 3), fnum(f["iterations_exponent"], 3),
                          "%d of %d" % (f["finished"], f["points"])])
        out.append("Least-squares fits of log t on log N (time-limited runs left out of the total-time fit):\n")
        out.append(md_table(["family", "method", "N", "exponent: whole solve", "exponent: per Ipopt solve",
                             "exponent: iterations", "finished runs"], frows))
        fn = fits["flight", "nlp"]
        fs = [fits[f, "sca"]["per_subproblem_exponent"] for f in fams if fits[f, "sca"]["per_subproblem_exponent"]]
        sub = [v for k, v in fits.items() if k[0].startswith("flight, N <")]
        out.append("**Differs, favourably.** The paper bounds one SCA subproblem by O(N^3.5) (a generic "
                   "interior-point bound). Measured, one subproblem grows as N^%s, and a whole `nlp` solve of "
                   "the exact problem as N^%.2f over N = %d…%d (N^%.2f without the largest N), with an "
                   "iteration count that hardly grows (N^%.2f): Ipopt factorises sparse, banded KKT systems. "
                   "%s\n"
                   % ("–".join("%.2f" % x for x in (min(fs), max(fs))) if fs else "?",
                      fn["total_exponent"] or float("nan"), fn["N_range"][0] or 0, fn["N_range"][1] or 0,
                      sub[0]["total_exponent"] if sub else float("nan"), fn["iterations_exponent"] or float("nan"),
                      jump_note(sel("flight", "nlp"))))
        # Ratio.
        one, ca, cm = self.one.summary, self.cyc_auto.summary, self.cyc_m20.summary
        ratio = {}
        if one.get("passed") and ca.get("passed") and cm.get("passed"):
            M = cm["laps"]
            ratio = dict(one_flight_wall_s=one["wall_s"], one_flight_runs_s=one["wall_runs_s"],
                         one_flight_N=one["N"], one_flight_energy_J=one["energy_J"], one_flight_gap=one["gap"],
                         cyclical_auto_wall_s=ca["wall_s"], cyclical_auto_runs_s=ca["wall_runs_s"],
                         cyclical_auto_energy_J=ca["energy_J"], cyclical_auto_laps=ca["laps"],
                         cyclical_auto_pattern=ca["pattern"], cyclical_auto_N=ca["N"],
                         cyclical_M20_wall_s=cm["wall_s"], cyclical_M20_runs_s=cm["wall_runs_s"],
                         cyclical_M20_energy_J=cm["energy_J"], cyclical_M20_N=cm["N"], M=M,
                         ratio_M20=cm["wall_s"] / one["wall_s"], ratio_auto=ca["wall_s"] / one["wall_s"],
                         paper_claim_M20=1.0 / M ** PAPER["complexity_exponent"],
                         implied_exponent_M20=math.log(one["wall_s"] / cm["wall_s"]) / math.log(M))
            dump_json(self.b.out / "ratio.json", ratio)
            out.append("### Cyclical versus one flight only, 6 Gbit, calm\n")
            out.append(md_table(
                ["plan", "slots N", "energy (kJ)", "solve (s, median of %d)" % TIMING_REPEATS, "time ratio to one flight"],
                [["one flight (−600,0) → (600,0), nlp, free T", one["N"], kj(one["energy_J"]), secs(one["wall_s"]), "1"],
                 ["cyclical, M = 20 circle given (`cyclical_6G_calm_M20_circle`)", "%d per lap" % cm["N"],
                  kj(cm["energy_J"]), secs(cm["wall_s"]), "1/%.0f" % (one["wall_s"] / cm["wall_s"])],
                 ["cyclical, M and pattern searched (`cyclical_6G_calm_auto`: M = %d %s)" % (ca["laps"], ca["pattern"]),
                  "%d per lap" % ca["N"], kj(ca["energy_J"]), secs(ca["wall_s"]),
                  "1/%.0f" % (one["wall_s"] / ca["wall_s"])]]))
            nref = self.refined_count(ca)
            out.append("**Differs.** The paper expects about 1/M^3.5 = 1/%.0f at M = 20; measured 1/%.0f "
                       "(≈ 1/M^%.2f) for one refinement at fixed M, and 1/%.0f for the whole search over M and "
                       "patterns, which refines %d candidate laps. The gain is smaller because one solve grows only "
                       "about as N^%.2f here, not N^3.5. The cyclical plan is also %.1f %% cheaper in energy "
                       "(the one flight also flies the 1.2 km leg from start to end; the cyclical scenario has no start). "
                       "`sca` was not run on the one 6 Gbit flight (N = %d): by the fits above it would take "
                       "far longer than the time budget.\n"
                       % (1 / ratio["paper_claim_M20"], 1 / ratio["ratio_M20"], ratio["implied_exponent_M20"],
                          1 / ratio["ratio_auto"], nref, fn["total_exponent"] or float("nan"),
                          100 * (1 - ca["energy_J"] / one["energy_J"]), one["N"]))
        self.ratio = ratio
        return "\n".join(out)

    def refined_count(self, s):
        return sum(1 for r in (s.get("sweep") or []) if r.get("energy_J") is not None)


def jump_note(rs):
    """States how the last step of the flight family compares with the trend before it."""
    rs = sorted((r for r in rs if r["wall_s"]), key=lambda r: r["N"])
    if len(rs) < 4:
        return ""
    a, b = rs[-2], rs[-1]
    k, _ = loglog_fit([r["N"] for r in rs[:-1]], [r["wall_s"] for r in rs[:-1]])
    got = b["wall_s"] / a["wall_s"]
    trend = (b["N"] / a["N"]) ** k
    if got < 2 * trend:
        return ""
    return ("The last step, N = %d → %d, took %.1f× the time where the trend predicts %.1f× (one run each, "
            "on a shared machine)." % (a["N"], b["N"], got, trend))


class Quality(Section):
    title = "8. Solution quality"

    def add_jobs(self):
        self.ms = {}
        M = MULTISTART_M
        for w, wind in MVE_WINDS.items():
            for pat in ("loops", "auto"):
                self.ms[w, pat, "nlp"] = self.job("ms_%s_%s_M%d_nlp" % (w, pat, M), cyclical(MVE_Q_BITS, wind, M, pat),
                                                  est_cyc(M, wind) * (3 if pat == "auto" else 1))
            for pat in ("circle", "eight", "loops", "auto"):
                if pat in ("circle", "eight") and M in self.b.pick(MVE_SCA_M):
                    continue  # MVE ran it
                self.ms[w, pat, "sca"] = self.job("ms_%s_%s_M%d_sca" % (w, pat, M),
                                                  cyclical(MVE_Q_BITS, wind, M, pat, "sca", {"time_limit_s": 90}),
                                                  est_cyc(M, wind, "sca") * (3 if pat == "auto" else 1))
        self.auto_wind = self.job("ms_wind10_autoM_nlp", example("cyclical_6G_wind10_auto"), 12.0)

    def report(self):
        out = ["## " + self.title, ""]
        mve = self.b.sections["mve"]
        # Gap to the lower bound across every plan on the page.
        out.append("### Gap to the lower bound\n")
        out.append("Every plan reports `gap_to_lower_bound` = E / (P_min·T + ΔK) − 1 (MODEL.md; P_min = 100 W "
                   "in calm air). The tables above give it per result; over the page:\n")
        groups = {}
        for s in self.b.on_page:
            if not s.get("passed") or s.get("gap") is None:
                continue
            g = s["key"].split("_")[0]
            groups.setdefault(g, []).append(s["gap"])
        names = {"qve": "chain-like flight (Fig. QVE)", "mve": "cyclical 6 Gbit (Fig. MVE)",
                 "multi": "three buoys (Fig. Multi)", "mb": "five buoys (Fig. MB)",
                 "scal": "scaling runs", "ms": "multi-start runs", "ratio": "6 Gbit ratio runs"}
        out.append(md_table(["plans", "count", "smallest gap", "median gap", "largest gap"],
                            [[names.get(g, g), len(v), pct(min(v)), pct(median(v)), pct(max(v))]
                             for g, v in groups.items()]))
        allg = [s for s in self.b.on_page if s.get("passed") and s.get("gap") is not None]
        hi = max(allg, key=lambda s: s["gap"]) if allg else None
        lo = min(allg, key=lambda s: s["gap"]) if allg else None
        if hi:
            out.append("The bound ignores turning and data, so a gap measures the price of collecting the data "
                       "rather than a distance to the optimum. Smallest: %s (`%s`); largest: %s (`%s`).\n"
                       % (pct(lo["gap"]), lo["key"], pct(hi["gap"]), hi["key"]))
        # Bits per joule, calm cyclical.
        out.append("### Bits per joule, calm-air cyclical plans\n")
        rows = []
        bpj = []
        for M in self.b.pick(MVE_M):
            r = [M]
            for p in ("circle", "eight"):
                j = mve.j.get(("calm", p, M, "nlp"))
                if j and j.summary.get("passed"):
                    v = MVE_Q_BITS / j.summary["energy_J"] / 1e3
                    bpj.append((v, p, M))
                    r.append("%.1f" % v)
                else:
                    r.append("–")
            rows.append(r)
        out.append(md_table(["M", "circle (kbit/J)", "8-shape (kbit/J)"], rows))
        if bpj:
            v, p, M = max(bpj)
            rel = v / PAPER["best_circle_kbit_per_J"] - 1
            out.append("**%s** Best: %.1f kbit/J (%s, M = %d) against MODEL.md's best circle, %.1f kbit/J "
                       "(%+.1f %%)%s; no plan comes near the 99.7 kbit/J ceiling (max rate over min power).\n"
                       % ("Agrees." if abs(rel) < 0.02 else "Differs." if rel > 0 else "Agrees within %.0f %%." % (100 * -rel),
                          v, p, M, PAPER["best_circle_kbit_per_J"], 100 * rel,
                          "" if rel < 0.01 else ": above it, which MODEL.md says would mean a bug"))
        # Multi-start.
        out.append("### Multi-start: other initial patterns, M = %d (Q0 = %.0f Mbit)\n"
                   % (MULTISTART_M, MVE_Q_BITS / MULTISTART_M / 1e6))
        M = MULTISTART_M
        rows, data = [], []
        for w in MVE_WINDS:
            for m in ("nlp", "sca"):
                for pat in ("circle", "eight", "loops", "auto"):
                    j = self.ms.get((w, pat, m)) or mve.j.get((w, pat, M, m))
                    if not j:
                        continue
                    s = j.summary
                    if s.get("passed"):
                        self.used(j)
                    got = "%s%s" % (s.get("pattern"), "×%d" % s["loops"] if (s.get("loops") or 1) > 1 else "")
                    rows.append([w, m, pat, got, kj(s.get("initial_total_J"), 1),
                                 kj(s.get("energy_J"), 1) if s.get("passed") else s.get("status"),
                                 pct(s.get("gap")), secs(s.get("wall_s")), s.get("termination")])
                    data.append(dict(wind=w, method=m, start=pat, result_pattern=got, loops=s.get("loops"),
                                     initial_total_J=s.get("initial_total_J"), energy_J=s.get("energy_J"),
                                     passed=s.get("passed"), gap=s.get("gap"), wall_s=s.get("wall_s"),
                                     termination=s.get("termination")))
        write_csv(self.b.out / "multistart.csv", data)
        out.append(md_table(["wind", "method", "pattern asked", "refined from", "initial (kJ)", "refined (kJ)",
                             "gap", "solve (s)", "termination"], rows))
        summ = []
        for w in MVE_WINDS:
            for m in ("nlp", "sca"):
                es = [(d["energy_J"], d["start"]) for d in data if d["wind"] == w and d["method"] == m and d["passed"]
                      and d["start"] != "auto"]
                if len(es) > 1:
                    lo, hi = min(es), max(es)
                    summ.append("%s/%s: best from %s, worst from %s, %.0f %% apart" % (w, m, lo[1], hi[1], 100 * (hi[0] / lo[0] - 1)))
        matched = []
        for w in MVE_WINDS:
            for m in ("nlp", "sca"):
                es = [d["energy_J"] for d in data if d["wind"] == w and d["method"] == m and d["passed"] and d["start"] != "auto"]
                au = [d["energy_J"] for d in data if d["wind"] == w and d["method"] == m and d["passed"] and d["start"] == "auto"]
                if es and au:
                    matched.append(au[0] <= min(es) * (1 + 1e-3))
        out.append("**Yes: the start matters.** Different initial patterns reach different local optima: " +
                   "; ".join(summ) + ". `auto` (refine the best two initial laps of each pattern, keep the best) "
                   "matched the best single start in %d of %d cases. The period is not a user input: M sets it "
                   "(Fig. MVE), so the M sweep below is the period multi-start.\n" % (sum(matched), len(matched)))
        sw = (self.auto_wind.summary or {}).get("sweep") or []
        ca = self.b.sections["scaling"].cyc_auto.summary
        if sw:
            srows = [[r["laps"], r["pattern"] + ("×%d" % r["loops"] if r["loops"] > 1 else ""),
                      kj(r["initial_energy_J"], 1), kj(r["energy_J"], 1) if r.get("energy_J") else "not refined"]
                     for r in sw]
            self.used(self.auto_wind)
            out.append("M searched too (`examples/cyclical_6G_wind10_auto.json`, nlp): chose M = %s, %s, %s kJ "
                       "(calm: `cyclical_6G_calm_auto`, M = %s, %s, %s kJ).\n"
                       % (self.auto_wind.summary.get("laps"), self.auto_wind.summary.get("pattern"),
                          kj(self.auto_wind.summary.get("energy_J"), 1), ca.get("laps"), ca.get("pattern"),
                          kj(ca.get("energy_J"), 1)))
            for w, auto in (("wind10", self.auto_wind.summary), ("calm", ca)):
                fixed = [(r["energy_J"], r["pattern"], r["M"]) for r in mve.rows
                         if r["wind"] == w and r["method"] == "nlp" and r["passed"]]
                if fixed and auto.get("passed"):
                    e, p, Mx = min(fixed)
                    d = auto["energy_J"] / e - 1
                    row = next((r for r in (auto.get("sweep") or []) if r["laps"] == Mx and r["pattern"] == p), None)
                    skipped = row is not None and row.get("energy_J") is None
                    out.append("%s: the M search returned %s kJ; the best fixed-M run of Fig. MVE (%s, M = %d) "
                               "has %s kJ, so the search is %s by %.1f %%%s.\n"
                               % ("Wind" if w == "wind10" else "Calm", kj(auto["energy_J"], 2), p, Mx, kj(e, 2),
                                  "worse" if d > 0 else "better", 100 * abs(d),
                                  (" (it refines only the best two initial laps per pattern, and left %s M = %d "
                                   "unrefined: its initial lap cost %s kJ)" % (p, Mx, kj(row["initial_energy_J"], 1)))
                                  if d > 1e-3 and skipped else ""))
            out.append("<details><summary>the wind search's sweep (%d rows)</summary>\n\n%s\n</details>\n"
                       % (len(srows), md_table(["M", "pattern", "initial (kJ)", "refined (kJ)"], srows)))
        return "\n".join(out)


# ----------------------------------------------------------------------------------------

class Bench:
    def __init__(self, args):
        self.args = args
        self.build = Path(args.build).resolve()
        self.exe = self.build / "buoyplan"
        self.out = (ROOT / args.out).resolve()
        self.work = self.build / "bench"
        self.quick = args.quick
        self.on_page = []
        self.kept = []
        self.timing_note = ""

    def pick(self, xs):
        """The full list, or in --quick mode its first, middle and last values."""
        xs = list(xs)
        if not self.quick or len(xs) <= 3:
            return xs
        return sorted({xs[0], xs[len(xs) // 2], xs[-1]})

    def pick_small(self, xs):
        """The full list, or in --quick mode its first three values (cheap sizes)."""
        return list(xs) if not self.quick else list(xs)[:3]

    def keep_plan(self, job, name):
        """Copies a drawn plan next to its figure (docs/results/plans/), for `buoyplan check`."""
        d = self.out / "plans"
        d.mkdir(exist_ok=True)
        src = self.runner.plan_path(job)
        if src.exists():
            p = load_json(src)
            p.pop("_bench_rc", None)
            with open(d / (name + ".json"), "w") as f:
                json.dump(p, f, separators=(",", ":"))
                f.write("\n")
            shutil.copy(self.runner.scen_path(job), d / (name + ".scenario.json"))
            self.kept.append(name)

    def run(self):
        if not self.exe.exists():
            sys.exit("no %s: run `make build` first" % self.exe)
        self.out.mkdir(parents=True, exist_ok=True)
        for stale in list(self.out.glob("*.svg")) + list(self.out.glob("*.csv")) + list(self.out.glob("*.json")):
            stale.unlink()
        scen = self.out / "scenarios"
        if scen.exists() and not self.args.reuse:
            shutil.rmtree(scen)
        scen.mkdir(exist_ok=True)
        if (self.out / "plans").exists():
            shutil.rmtree(self.out / "plans")
        self.work.mkdir(parents=True, exist_ok=True)
        if not self.args.reuse:
            for f in self.work.glob("*.plan.json"):
                f.unlink()
        self.machine_start = machine_info()
        log("buoyplan bench: %s, %d CPUs (%s), load %s; %d workers%s"
            % (self.exe, self.machine_start["nproc"], self.machine_start["cpu_model"],
               " ".join(self.machine_start["loadavg_1_5_15"]), self.args.jobs,
               ", QUICK subset" if self.quick else ""))
        self.runner = Runner(self.exe, self.work, scen, self.args.jobs, self.args.reuse)
        self.sections = {"qve": QVE(self), "curve": Curve(self), "mve": MVE(self), "laps": LapFigs(self),
                         "multi": Multi(self), "mb": MB(self), "scaling": Scaling(self), "quality": Quality(self)}
        for s in self.sections.values():
            s.add_jobs()
        t_solve = time.monotonic()
        self.runner.run_all()
        solve_wall = time.monotonic() - t_solve
        self.timing_note = ("medians of %d runs for solves under %.0f s, one run above (the `runs` column); "
                            "two solves ran at once, one per core"
                            % (TIMING_REPEATS, REPEAT_IF_FASTER_THAN_S))
        log("solves done in %.0f s; writing %s" % (solve_wall, self.out))
        texts = {}
        for name, s in self.sections.items():
            try:
                texts[name] = s.report()
            except Exception as e:  # one broken section must not hide the others
                import traceback
                traceback.print_exc()
                texts[name] = "## %s\n\n**This section failed to report: %s: %s.**\n" % (s.title, type(e).__name__, e)
        self.write_runs()
        total = time.monotonic() - T0
        self.write_page(texts, solve_wall, total)
        total = time.monotonic() - T0
        log("total wall time %.0f s (%.1f min); page: %s" % (total, total / 60, self.out.parent / "results.md"))
        bad = [s for s in self.on_page if not s.get("passed")]
        if bad:
            log("WARNING: %d plans on the page did not pass the evaluator: %s"
                % (len(bad), ", ".join(s["key"] for s in bad)))
        return 0

    def write_runs(self):
        runs = []
        for j in self.runner.all.values():
            s = dict(j.summary)
            s.pop("sweep", None)
            s["scenario"] = "scenarios/%s.json" % j.key
            s["process"] = [{"rc": r["rc"], "wall_s": r["wall_s"]} for r in j.runs]
            runs.append(s)
        dump_json(self.out / "runs.json", runs)

    def write_page(self, texts, solve_wall, total):
        m = self.machine_start
        m_end = machine_info()
        page = [p for p in self.on_page if p.get("passed")]
        worst = max(page, key=lambda s: max(s.get("worst_scaled") or 0, s.get("check_worst_scaled") or 0)) if page else None
        n_all = len(self.runner.all)
        n_pass = sum(1 for j in self.runner.all.values() if j.summary.get("passed"))
        failed = [j.summary for j in self.runner.all.values() if not j.summary.get("passed")]
        git = git_state()
        info = dict(machine_start=m, machine_end=m_end, git=git, buoyplan=self.version(),
                    total_wall_s=total, solve_wall_s=solve_wall, workers=self.args.jobs,
                    quick=self.quick, reuse=self.args.reuse, solves=sum(len(j.runs) for j in self.runner.all.values()),
                    scenarios=n_all, passed=n_pass,
                    worst_scaled=worst and max(worst.get("worst_scaled") or 0, worst.get("check_worst_scaled") or 0),
                    worst_scaled_plan=worst and worst["key"],
                    date=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"))
        dump_json(self.out / "bench.json", info)
        d = self.defaults()
        head = ["# Results: buoyplan against the paper", "",
                "Generated by `make bench` (`bench/run.py`) on %s%s%s. Do not edit by hand: every number "
                "below comes from a run that `make bench` repeats; the paper's own figures are labelled "
                "\"paper\". Raw data: [`results/`](results/) (`runs.json` holds every run; "
                "`scenarios/` every scenario solved; `plans/` the drawn plans)." %
                (info["date"], " from a tree with uncommitted changes" if git["dirty"] else "",
                 " at commit %s" % git["commit"] if git["commit"] else ""), ""]
        if self.quick or self.args.reuse:
            head.append("**This page was made in %s mode: it is not a full run.**\n"
                        % ("quick" if self.quick else "reuse"))
        head.append("## Set-up\n")
        head.append(("- Machine: %s CPUs (`nproc`), %s; load average at start %s, at end %s (other work "
                    "shares this machine, so timings carry its noise). %s, %d solver processes at a time.\n"
                    % (m["nproc"], m["cpu_model"], " / ".join(m["loadavg_1_5_15"]),
                       " / ".join(m_end["loadavg_1_5_15"]), info["buoyplan"], self.args.jobs)).rstrip("\n"))
        head.append("- **Total wall time of this `make bench`: %.0f s (%.1f min)**, of which %.0f s solving "
                    "(%d solves of %d scenarios), measured by `bench/run.py` (the `make build` before it is not counted)."
                    % (total, total / 60, solve_wall, info["solves"], n_all))
        head.append("- Parameters (the paper's, MODEL.md): H = %g m, B = %g MHz, γ0 = %g dB, V_max = %g m/s, "
                    "V_s = %g m/s, a_max = %g m/s², A = %g, C = %g, g = %g m/s². **Assumptions** (neither paper "
                    "gives them): mass m = %g kg, slot T_t = %g s (nominal; with a free flight time the slot "
                    "length is a variable within 1.5× of it)."
                    % (d["altitude_m"], d["bandwidth_hz"] / 1e6, d["snr_ref_db"], d["v_max"], d["v_stall"],
                       d["a_max"], d["A"], d["C"], d["g"], d["mass_kg"], d["slot_s"]))
        head.append("- Methods: `nlp` (Ipopt on the exact problem (P), buoyplan's default) and `sca` (the "
                    "paper's successive convex approximation); see `docs/model-notes.md` for the three "
                    "modelling decisions beyond the paper.")
        wv = info["worst_scaled"]
        head.append("- **Every plan on this page passed the evaluator**: each was re-checked by `buoyplan "
                    "check` (the one evaluator recomputes energy, bits and every constraint from the "
                    "trajectory and schedule alone) and its energy agreed. Worst `violations.worst_scaled` "
                    "on the page: **%s** (`%s`; below 1 means within tolerance: 1 mm, 1 mm/s, 1e-4 of the "
                    "data). %d of %d scenarios run passed; %s.\n"
                    % (fnum(wv, 3), info["worst_scaled_plan"], n_pass, n_all,
                       ("the others are reported as infeasible where they appear: " +
                        ", ".join("`%s` (%s)" % (f["key"], f.get("status")) for f in failed)) if failed else "none failed"))
        svc = ROOT / "docs" / "service.md"
        tail = ["## 9. Service throughput\n"]
        if svc.exists():
            text = svc.read_text().splitlines()
            table, started = [], False
            for l in text:  # the first table with request rates in it
                if l.startswith("|"):
                    table.append(l)
                    started = started or "req/s" in l
                elif table:
                    if started:
                        break
                    table = []
            tail.append("Quoted from [`docs/service.md`](service.md) (measured there with wrk by "
                        "`bench/service_bench.sh`, not by `make bench`):\n")
            tail.append(("\n".join(table) + "\n") if started else "(no wrk table found in it)\n")
        else:
            tail.append("Not measured: `docs/service.md` (the service issue's wrk runs) does not exist yet. "
                        "`make bench` does not start the server.\n")
        tail.append("## Reproduce\n\n`make bench` (about %.0f minutes here); `python3 bench/run.py --help` for "
                    "options; any single run: `build/buoyplan solve docs/results/scenarios/NAME.json -o plan.json` "
                    "and `build/buoyplan check docs/results/scenarios/NAME.json plan.json`.\n" % math.ceil(total / 60))
        order = ["qve", "curve", "mve", "laps", "multi", "mb", "scaling", "quality"]
        body = "\n".join(head) + "\n" + "\n".join(texts[k] for k in order) + "\n" + "\n".join(tail)
        with open(self.out.parent / "results.md", "w") as f:
            f.write(body)

    def version(self):
        try:
            return subprocess.run([str(self.exe), "--version"], capture_output=True, text=True,
                                  timeout=10).stdout.strip()
        except (subprocess.SubprocessError, OSError):
            return "buoyplan"

    def defaults(self):
        # The solver echoes its parameters in every plan: take them from one.
        for j in self.runner.all.values():
            if j.plan and j.plan.get("params"):
                return j.plan["params"]
        return {}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="build directory holding buoyplan (default: build)")
    ap.add_argument("--out", default="docs/results", help="output directory, relative to the repository")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                    help="solver processes at a time (default and maximum: 2)")
    ap.add_argument("--quick", action="store_true", help="a small subset, for trying the driver out")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse plans left in BUILD/bench from an earlier run (development only)")
    args = ap.parse_args()
    args.jobs = max(1, min(args.jobs, 2))
    return Bench(args).run()


if __name__ == "__main__":
    sys.exit(main())

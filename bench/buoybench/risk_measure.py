"""Issue 24's measurements, made after the solves with processes of their own: a plan's risk
on seeded draws (`buoyplan check` against the scenario with solver.risk {samples, seed}), the
breaches of single flights (`buoyplan simulate`), the naive baseline's search (solves judged
by checks) and the 1000-draw timing (`risk_bench`). The search logic is pure and tested."""

import json
import math
import subprocess
import threading
import time
from collections import Counter

from .files import dump_json, load_json, log
from .scenarios import with_draws

CHECK_TIMEOUT_S = 300
SOLVE_TIMEOUT_S = 120


# ---- the naive baseline's search: pure ----------------------------------------------------

class SearchBudget:
    """At most `max_solves` candidates and `max_wall_s` seconds from the first one (thread
    safe): `take()` is False once either is spent, and says which in `stopped`."""

    def __init__(self, max_solves, max_wall_s, clock=time.monotonic):
        self.max_solves, self.max_wall_s, self.clock = max_solves, max_wall_s, clock
        self.used, self.started, self.stopped = 0, None, None
        self.lock = threading.Lock()

    def take(self):
        with self.lock:
            now = self.clock()
            if self.started is None:
                self.started = now
            if self.used >= self.max_solves:
                self.stopped = "%d solves" % self.max_solves
            elif now - self.started > self.max_wall_s:
                self.stopped = "%.0f s" % self.max_wall_s
            else:
                self.used += 1
                return True
            return False


def least_meeting_scale(meets, lo, hi, steps):
    """The least data scale in [lo, hi] whose candidate meets the bound, to (hi - lo) / 2^steps:
    `meets(s)` is True, False, or None once the budget is spent (the search stops there and
    keeps the least scale found to meet). None if `hi` does not meet (or was not tried)."""
    if not meets(hi):
        return None
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        met = meets(mid)
        if met is None:
            break
        lo, hi = (lo, mid) if met else (mid, hi)
    return hi


def cheapest_meeting(candidates, eps):
    """The candidate of least in-sample mean energy whose in-sample P(any) is at most eps
    (None if none is): the naive baseline's choice."""
    meeting = [c for c in candidates
               if c.get("p_any") is not None and c["p_any"] <= eps and c.get("energy_mean_J")]
    return min(meeting, key=lambda c: c["energy_mean_J"], default=None)


def clearly_beyond(row, eps):
    """A risk whose 95 % interval lies wholly above eps: more draws would not bring it under."""
    ci = row.get("p_any_ci95")
    return ci is not None and ci[0] > eps


def naive_candidate(scenario, plan_params, wind_speed, scale, margin, amax_scale):
    """The scenario with every buoy's data x scale, v_stall raised to max(|wind|, v_stall) +
    margin and a_max x amax_scale (the nominal plan's parameters as the base)."""
    s = json.loads(json.dumps(scenario))
    for buoy in s["buoys"]:
        buoy["data_bits"] = buoy["data_bits"] * scale
    s["params"] = {**s.get("params", {}),
                   "v_stall": max(wind_speed, plan_params["v_stall"]) + margin,
                   "a_max": plan_params["a_max"] * amax_scale}
    return s


def wind_speed(scenario):
    """|mean wind| of a scenario (m/s)."""
    wind = scenario.get("wind") or {}
    if "velocity" in wind:
        return math.hypot(*wind["velocity"])
    return float(wind.get("speed", 0.0))


# ---- processes -----------------------------------------------------------------------------

def _run(args, timeout_s):
    try:
        return subprocess.run([str(a) for a in args], capture_output=True, text=True,
                              timeout=timeout_s)
    except (subprocess.SubprocessError, OSError):
        return None


def risk_on_draws(exe, scenario, plan_path, draws, scenario_path):
    """The plan's risk as `check` measures it on `draws` = (samples, seed) of the scenario's
    uncertainty; None if the check gave none. SCENARIO_PATH: where the check's scenario goes."""
    dump_json(scenario_path, with_draws(scenario, *draws))
    out = _run([exe, "check", scenario_path, plan_path], CHECK_TIMEOUT_S)
    try:
        return json.loads(out.stdout).get("risk") if out and out.stdout.strip() else None
    except ValueError:
        return None


def solve(exe, scenario, scenario_path, plan_path):
    """Solves the scenario; (plan or None, the solve process's wall seconds)."""
    dump_json(scenario_path, scenario)
    start = time.monotonic()
    _run([exe, "solve", scenario_path, "-o", plan_path], SOLVE_TIMEOUT_S)
    wall = time.monotonic() - start
    try:
        return load_json(plan_path), wall
    except (OSError, ValueError):
        return None, wall


def breach_kinds(exe, scenario_path, plan_path, flights):
    """In how many of FLIGHTS single drawn flights (seeds 1 ...) each kind of envelope breach
    occurs, and how many fall short of data: what the nominal plans' failures are."""
    counts = Counter()
    for seed in range(1, flights + 1):
        out = _run([exe, "simulate", scenario_path, plan_path, "--seed", seed], 60)
        try:
            flight = json.loads(out.stdout)
        except (AttributeError, ValueError):
            counts["no flight"] += 1
            continue
        counts.update({b["kind"] for b in flight.get("breaches", [])})
        if (flight.get("outcome") or {}).get("data_shortfall"):
            counts["data_shortfall"] += 1
    return dict(sorted(counts.items()))


def risk_bench_timing(exe_dir):
    """`risk_bench`'s JSON line (1000 draws of the 6 Gbit 8-shape on one thread), or None."""
    exe = exe_dir / "risk_bench"
    if not exe.exists():
        return None
    out = _run([exe], 300)
    try:
        line = json.loads(out.stdout.strip().splitlines()[-1])
    except (AttributeError, ValueError, IndexError):
        return None
    line.pop("risk", None)  # the figure is the time; the section measures risk on its own
    return line


class NaiveSearch:
    """The naive baseline of one scenario: for every (margin, a_max scale), the least data
    scale whose plan meets eps in sample, judged against the ORIGINAL scenario."""

    def __init__(self, exe, work, key, scenario, nominal_params, config):
        self.exe, self.work, self.key, self.scenario = exe, work, key, scenario
        self.params, self.config = nominal_params, config
        self.budget = SearchBudget(config["max_solves"], config["max_wall_s"])
        self.tried, self.lock = [], threading.Lock()

    def combos(self):
        return [(m, c) for c in sorted(self.config["amax_scales"])
                for m in self.config["margins_mps"]]

    def search(self, margin, amax_scale):
        lo, hi = self.config["scale_range"]
        least_meeting_scale(lambda s: self._meets(s, margin, amax_scale), lo, hi,
                            self.config["steps"])

    def _meets(self, scale, margin, amax_scale):
        if not self.budget.take():
            return None
        name = "%s_naive_m%g_c%g_s%.4f" % (self.key, margin, amax_scale, scale)
        candidate = naive_candidate(self.scenario, self.params, wind_speed(self.scenario),
                                    scale, margin, amax_scale)
        plan_path = self.work / (name + ".plan.json")
        plan, wall = solve(self.exe, candidate, self.work / (name + ".json"), plan_path)
        row = dict(margin_mps=margin, amax_scale=amax_scale, scale=scale, solve_s=wall,
                   status=plan.get("status") if plan else "no plan",
                   plan_energy_J=plan.get("energy_J") if plan else None, plan=str(plan_path))
        if plan and plan.get("status") in ("optimal", "feasible"):
            row.update(self._judge(plan_path, name))
        with self.lock:
            self.tried.append(row)
        log("risk naive %s m=%g c=%g s=%.4f: %s, P(any) %s" % (
            self.key, margin, amax_scale, scale, row["status"], row.get("p_any")))
        return row.get("p_any") is not None and row["p_any"] <= self.config["eps"]

    def _judge(self, plan_path, name):
        """The candidate's in-sample risk against the original scenario: the screening draws
        first, all the in-sample draws only if those leave it in question."""
        samples, seed = self.config["draws"]
        for n in (self.config["screen_draws"], samples):
            start = time.monotonic()
            row = risk_row(risk_on_draws(self.exe, self.scenario, plan_path, (n, seed),
                                         self.work / (name + ".check.json")))
            row["check_s"] = time.monotonic() - start
            if not row.get("p_any_ci95") or clearly_beyond(row, self.config["eps"]):
                break
        return row


def risk_row(risk):
    """The figures of a `risk` the page shows."""
    if not risk:
        return {}
    p = risk["probability"]
    return dict(p_any=p["any"]["value"], p_any_ci95=p["any"]["ci95"],
                p_shortfall=p["data_shortfall"]["value"], p_envelope=p["envelope"]["value"],
                energy_mean_J=risk["energy_J"]["mean"], energy_p95_J=risk["energy_J"]["p95"],
                worst_fraction_p5=risk["worst_buoy_fraction"]["p5"], samples=risk["samples"],
                seed=risk["seed"], out_of_sample=risk.get("out_of_sample"))

"""What the `fleets` section measures (issue 26) with processes of its own: fleet jobs of the
real service (`buoyplan serve --workers 2`, in-memory store; and Redis with `buoyplan worker`
processes), timed on the client and by their job records, each aircraft's tour plan re-checked
by `buoyplan check` against the tour scenario it echoes, and the pure figures the page reads:
clusters, flight times in the wind (solver/tour.cpp's formula), assignments, plans compared.

`buoyplan check` of a whole fleet plan is refused (exit 2, "/trajectory: needs at least 2
points"): a fleet's figures are the sums of its aircraft's, so each aircraft is checked alone."""

import itertools
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

from . import verdicts
from .files import dump_json, log
from .machine import machine_info
from .replan_measure import Client

sys.path.insert(0, str(Path(__file__).resolve().parent.parent.parent / "tests" / "integration"))
import harness  # noqa: E402  (the integration tests' processes: Redis, serve, worker)

FLEET_JOB_TIMEOUT_S = 600
CHECK_TIMEOUT_S = 120
POLL_WAIT_S = 5  # the long-poll of one GET: the job's end is seen within it


# ---- the wind and the clusters (pure) -------------------------------------------------------

def flight_time(a, b, wind, airspeed):
    """solver/tour.cpp's flight_time: the ground speed along the track is u.w +
    sqrt(V^2 - |w_perp|^2)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    if length < 1e-9:
        return 0.0
    ux, uy = dx / length, dy / length
    along = ux * wind[0] + uy * wind[1]
    across2 = max(0.0, wind[0] ** 2 + wind[1] ** 2 - along * along)
    return length / (along + math.sqrt(max(airspeed * airspeed - across2, 1e-9)))


def range_airspeed(params, wind):
    """solver/tour.cpp's range_airspeed: (C/A)^(1/4), or 1 m/s above V* = max(|w|, V_s)."""
    v_star = max(math.hypot(wind[0], wind[1]), params["v_stall"])
    return max((params["C"] / params["A"]) ** 0.25, v_star + 1.0)


def round_trip_s(launch, point, wind, airspeed):
    return flight_time(launch, point, wind, airspeed) + flight_time(point, launch, wind, airspeed)


def clusters(buoys, radius_m):
    """solver/tour.cpp's clusters_of: single linkage within radius_m; lists of buoy ids, each
    in the scenario's order, the clusters by their first buoy."""
    label = list(range(len(buoys)))

    def root(i):
        while label[i] != i:
            i = label[i]
        return i
    for i, j in itertools.combinations(range(len(buoys)), 2):
        a, b = buoys[i]["position"], buoys[j]["position"]
        if math.hypot(a[0] - b[0], a[1] - b[1]) <= radius_m:
            label[root(i)] = root(j)
    groups = {}
    for i, buoy in enumerate(buoys):
        groups.setdefault(root(i), []).append(buoy["id"])
    return list(groups.values())


def centroid(buoys, ids):
    points = [b["position"] for b in buoys if b["id"] in ids]
    return [sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points)]


def tour_time_s(launch, points, wind, airspeed):
    """The least flight time from LAUNCH through every point and back, over every order."""
    best = 0.0 if not points else math.inf
    for order in itertools.permutations(points):
        t, at = 0.0, launch
        for p in order:
            t, at = t + flight_time(at, p, wind, airspeed), p
        best = min(best, t + flight_time(at, launch, wind, airspeed))
    return best


def ranked_assignments(groups, buoys, launches, wind, airspeed, most_per_aircraft=2):
    """Every assignment of the clusters to the aircraft (launch id -> point) with at most
    MOST_PER_AIRCRAFT clusters each, by its transit flight time (each aircraft's cluster
    centres in their best order, out and back), least first: [(seconds, owners)]."""
    centres = [centroid(buoys, g) for g in groups]
    ranked = []
    for owners in itertools.product(list(launches), repeat=len(groups)):
        if max(owners.count(uav) for uav in launches) > most_per_aircraft:
            continue
        t = sum(tour_time_s(launch, [c for c, o in zip(centres, owners) if o == uav], wind,
                            airspeed) for uav, launch in launches.items())
        ranked.append((t, owners))
    return sorted(ranked)


# ---- a fleet plan's figures (pure) ----------------------------------------------------------

def assignment(plan):
    """Aircraft id -> the sorted ids of the buoys it serves."""
    return {part["uav"]: sorted(part["buoys"]) for part in plan.get("fleet") or []}


def cluster_owners(plan, groups):
    """Each cluster (a list of buoy ids) -> the aircraft serving all of it, or None."""
    served = {b: uav for uav, ids in assignment(plan).items() for b in ids}
    owners = []
    for group in groups:
        uavs = {served.get(b) for b in group}
        owners.append(uavs.pop() if len(uavs) == 1 else None)
    return owners


def same_plan(a, b, rel_tol=verdicts.FLEET_SAME_PLAN_REL_TOL):
    """Two fleet plans alike: the same buoys per aircraft, each aircraft's energy to rel_tol."""
    if not a or not b or assignment(a) != assignment(b):
        return False
    energy_b = {part["uav"]: part["energy_J"] for part in b["fleet"]}
    return all(verdicts.energies_agree(energy_b[part["uav"]], part["energy_J"], rel_tol)
               for part in a["fleet"])


def part_scenario(fleet_plan, part):
    """The tour scenario an aircraft's plan echoes (what `buoyplan check` takes with it)."""
    plan = part["plan"]
    scenario = {k: plan[k] for k in ("buoys", "wind", "mission", "params") if k in plan}
    if fleet_plan.get("origin"):
        scenario["origin"] = fleet_plan["origin"]
    return scenario


def collected_by_buoy(parts):
    """Buoy id -> the bits its aircraft's checked plan collects from it."""
    return {buoy: bits for part in parts
            for buoy, bits in zip(part["plan_buoys"], part["checked_bits"] or [])}


def fleet_figures(plan, parts, data_bits):
    """A fleet plan's verdict figures: every buoy served once with its data in (by the
    checks), every aircraft within its battery by its checked energy, the checked energies
    summing to the plan's, and never worse than the baseline."""
    served = [b for part in parts for b in part["buoys"]]
    bits = collected_by_buoy(parts)
    baseline = plan.get("baseline") or {}
    objective = "makespan_s" if plan.get("objective") == "makespan" else "energy_J"
    checked = [p["checked_energy_J"] for p in parts if p["flies"]]
    return dict(
        each_buoy_once=sorted(served) == sorted(data_bits),
        all_data_in=verdicts.fleet_data_in(bits, data_bits),
        all_within_battery=all(p["within_battery"] for p in parts),
        all_checked=all(p["checked"] for p in parts if p["flies"]),
        energy_agrees=(None not in checked and
                       verdicts.energies_agree(sum(checked), plan.get("energy_J"))),
        never_worse=verdicts.never_worse_than_baseline(
            plan.get(objective), baseline.get(objective), baseline.get("fits")))


# ---- processes: check, render, the service ------------------------------------------------

def check_part(exe, fleet_plan, part):
    """`buoyplan check` of one aircraft's tour plan against its echoed scenario: the
    evaluator's energy, bits and feasibility, or an error."""
    with tempfile.TemporaryDirectory(prefix="buoyplan-fleet-check-") as tmp:
        scenario, plan = Path(tmp) / "scenario.json", Path(tmp) / "plan.json"
        dump_json(scenario, part_scenario(fleet_plan, part))
        dump_json(plan, part["plan"])
        try:
            out = subprocess.run([str(exe), "check", str(scenario), str(plan)],
                                 capture_output=True, text=True, timeout=CHECK_TIMEOUT_S)
            return json.loads(out.stdout) if out.stdout.strip() else {"error": out.stderr[-300:]}
        except (subprocess.SubprocessError, ValueError, OSError) as e:
            return {"error": str(e)}


def checked_parts(exe, plan):
    """One row per aircraft: the plan's figures and its re-check's."""
    return [_part_row(exe, plan, part) for part in plan.get("fleet") or []]


def _part_row(exe, plan, part):
    """An aircraft's figures; one that flies re-checked (feasible, the same energy), one
    that does not fly uses no energy."""
    row = dict(uav=part["uav"], buoys=part["buoys"], battery_J=part.get("battery_J"),
               energy_J=part.get("energy_J"), battery_used=part.get("battery_used"),
               duration_s=part.get("duration_s"),
               flies=bool(part.get("plan")) and bool(part["buoys"]))
    if row["flies"]:
        check = check_part(exe, plan, part)
        row.update(checked_energy_J=check.get("energy_J"), check_error=check.get("error"),
                   checked=bool(check.get("feasible")) and verdicts.energies_agree(
                       check.get("energy_J"), part.get("energy_J")),
                   checked_bits=check.get("collected_bits"),
                   plan_buoys=[b["id"] for b in part["plan"]["buoys"]])
    else:
        row.update(checked_energy_J=0.0, check_error=None, checked=True, checked_bits=[],
                   plan_buoys=[])
    row["within_battery"] = verdicts.within_battery(row["checked_energy_J"], row["battery_J"])
    return row


def render_svg(exe, plan, svg):
    """`buoyplan render PLAN --format svg` of a fleet plan: True if it was drawn."""
    with tempfile.NamedTemporaryFile("w", suffix=".plan.json") as f:
        json.dump(plan, f)
        f.flush()
        r = subprocess.run([str(exe), "render", f.name, "--format", "svg", "-o", str(svg)],
                           capture_output=True, text=True, timeout=CHECK_TIMEOUT_S)
    return r.returncode == 0 and Path(svg).exists()


def iso_seconds(ts):
    """An RFC 3339 timestamp of a job record, in seconds since the epoch."""
    return datetime.fromisoformat(ts.replace("Z", "+00:00")).timestamp() if ts else None


def run_fleet_job(port, scenario, timeout_s=FLEET_JOB_TIMEOUT_S):
    """Submits one fleet job and follows it to its end: the client's time from submit to the
    end seen, the job record's own times, its child jobs (its progress counts them), and the
    plan (None without one). A job past timeout_s is cancelled."""
    client = Client(port)
    try:
        start = time.monotonic()
        status, job = client.request("POST", "/v1/jobs", scenario)
        if status not in (200, 201, 202):
            return dict(error="POST /v1/jobs answered %s: %s" % (status, job))
        job = _wait_terminal(client, job["id"], start + timeout_s)
        client_s = time.monotonic() - start
        if job["state"] not in ("succeeded", "failed", "cancelled"):
            client.request("POST", "/v1/jobs/%s/cancel" % job["id"])
        status, plan = client.request("GET", "/v1/jobs/%s/result" % job["id"])
    finally:
        client.close()
    created, started, finished = (iso_seconds(job.get(k))
                                  for k in ("created_at", "started_at", "finished_at"))
    return dict(state=job["state"], attempts=job.get("attempts"), client_s=client_s,
                record_s=finished - created if finished and created else None,
                record_running_s=finished - started if finished and started else None,
                children=((job.get("progress") or {}).get("children") or {}).get("total"),
                plan=plan if status == 200 else None)


def _wait_terminal(client, job_id, deadline):
    while True:
        status, job = client.request("GET", "/v1/jobs/%s?wait=%d" % (job_id, POLL_WAIT_S))
        if status != 200:
            raise RuntimeError("GET /v1/jobs/%s answered %s" % (job_id, status))
        if job["state"] in ("succeeded", "failed", "cancelled") or time.monotonic() > deadline:
            return job


def cpu_s(pid):
    """The CPU seconds (user + system) of process PID and of its children it has reaped: a
    server's own and its finished solver processes' (/proc/PID/stat, fields 14 to 17)."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return sum(int(x) for x in fields[11:15]) / os.sysconf("SC_CLK_TCK")


def machine_busy_s():
    """The CPU seconds every core of the machine has been busy since boot (/proc/stat: user,
    nice, system, irq, softirq, steal), whoever's work it was."""
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:9]]
    user, nice, system, _idle, _iowait, irq, softirq, steal = fields
    return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")


def timed_job(port, scenario, processes):
    """run_fleet_job with the CPU seconds its PROCESSES (and their solvers) spent on it, the
    machine's busy CPU seconds meanwhile (others' work among them), and the load average."""
    load, busy = machine_info()["loadavg_1_5_15"], machine_busy_s()
    cpu = sum(cpu_s(p.pid) for p in processes)
    run = run_fleet_job(port, scenario)
    return dict(run, cpu_s=sum(cpu_s(p.pid) for p in processes) - cpu,
                machine_busy_s=machine_busy_s() - busy, loadavg_start=load,
                loadavg_end=machine_info()["loadavg_1_5_15"])


def _process(exe, *args, workers=0, role="serve"):
    """`buoyplan serve` (or ROLE) with WORKERS solver processes, on 127.0.0.1: the
    integration harness's Server, with the bench's binary (the harness reads its module
    global BUOYPLAN when it starts a process)."""
    harness.BUOYPLAN = str(exe)
    return harness.Server(*args, "--workers", workers, role=role)


def memory_store_jobs(exe, scenarios):
    """Each scenario (name -> document) as a job of one `buoyplan serve --workers 2` (memory
    store), one after another: name -> run_fleet_job's record."""
    server = _process(exe, "--store", "memory", workers=2)
    try:
        runs = {}
        for name, scenario in scenarios.items():
            runs[name] = timed_job(server.port, scenario, [server])
            log("fleets: %s %s in %.1f s" % (name, runs[name].get("state"),
                                             runs[name].get("client_s") or 0))
        return runs
    finally:
        server.stop()


def redis_job(exe, scenario, worker_processes):
    """The scenario as a job of an API replica (--workers 0) over a fresh Redis (nothing
    answered from a cache), solved by WORKER_PROCESSES `buoyplan worker --workers 1`."""
    redis = harness.RedisServer()
    servers = []
    try:
        servers.append(_process(exe, "--store", redis.url, workers=0))
        servers += [_process(exe, "--store", redis.url, workers=1, role="worker")
                    for _ in range(worker_processes)]
        run = timed_job(servers[0].port, scenario, servers)
        log("fleets: %d worker process(es): %s in %.1f s"
            % (worker_processes, run.get("state"), run.get("client_s") or 0))
        return dict(run, worker_processes=worker_processes)
    finally:
        for server in servers:
            server.stop()
        redis.close()


def plan_summary(plan):
    """What the page reads of a fleet plan, without its trajectories."""
    if not plan:
        return None
    keep = ("status", "message", "objective", "energy_J", "makespan_s", "collected_bits",
            "baseline", "search", "violations")
    summary = {k: plan.get(k) for k in keep}
    summary["fleet"] = [{k: v for k, v in part.items() if k != "plan"}
                        for part in plan.get("fleet") or []]
    summary["params"] = plan.get("params")
    return summary


def examined(exe, run, scenario):
    """A fleet job's record with its scenario, its plan summarised, each aircraft
    re-checked; and the whole plan."""
    plan = run.pop("plan", None)
    run.update(plan=plan_summary(plan), scenario=scenario)
    if plan:
        run["parts"] = checked_parts(exe, plan)
        data = {b["id"]: b["data_bits"] for b in scenario["buoys"]}
        run["figures"] = fleet_figures(plan, run["parts"], data)
        run["data_bits"] = sum(data.values())
    return run, plan


def measure_fleets(exe, examples, large, scale_scenario, svg_name, svg_path, keep,
                   scale_repeats):
    """The section's raw results. EXAMPLES and LARGE: name -> scenario; every example and
    the large fleet as jobs of the memory store (the large one on a server of its own, timed);
    the scale scenario on Redis with one and two worker processes, SCALE_REPEATS times in
    turn; the plan SVG_NAME drawn to SVG_PATH; KEEP(name, plan, scenario) keeps each fleet
    plan whole."""
    out = dict(examples={}, args="serve --store memory --workers 2")
    for name, run in memory_store_jobs(exe, examples).items():
        out["examples"][name], plan = examined(exe, run, examples[name])
        if plan:
            keep(name, plan, examples[name])
        if plan and name == svg_name:
            out["svg_drawn"] = render_svg(exe, plan, svg_path)
    (name, scenario), = large.items()
    run = memory_store_jobs(exe, large)[name]
    out["large"], plan = examined(exe, run, scenario)
    out["large"]["name"] = name
    if plan:
        keep(name, plan, scenario)
    out["scale"] = []
    for repeat in range(scale_repeats):  # in turn: a change of the machine's load hits both
        for processes in (1, 2):
            run = dict(redis_job(exe, scale_scenario, processes), repeat=repeat)
            run["same_as_memory"] = same_plan(run.get("plan"), out["examples"].get(
                svg_name, {}).get("plan"))
            run["plan"] = plan_summary(run.get("plan"))
            out["scale"].append(run)
    out["scale_same_plan"] = all(same_plan(out["scale"][0]["plan"], r["plan"])
                                 for r in out["scale"])
    out["cpus"] = os.cpu_count()
    return out

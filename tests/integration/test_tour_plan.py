"""A tour's whole plan (issue 13): GET /result of examples/tour_far_apart.json is one
trajectory for the whole flight, its legs index ranges of it, and the plan as it comes passes
POST /v1/evaluate and `buoyplan check` with the plan's own figures. Likewise a cyclical plan
with an entry leg (issue 21): its totals add the entry to the laps, and /v1/evaluate checks
the entry too. Through Prism, so the plans and the evaluations match openapi.yaml too."""

import json
import os
import subprocess
import tempfile

from harness import BUOYPLAN, Checks, Service, example, submit, wait_terminal

checks = Checks("tour_plan")
check = checks.check
svc = Service(checks, "--workers", "1", "--job-time-limit", "600")
api = svc.api


def close(a, b, rel=1e-9):
    return abs(a - b) <= rel * max(abs(a), abs(b))


try:
    scenario = example("tour_far_apart")
    # Loaded machines are slow; a tour stopped early is not a whole flight.
    scenario["solver"] = {"time_limit_s": 600}
    job = submit(api, scenario).json()["id"]
    done = wait_terminal(api, job, 170)
    check(done and done["state"] == "succeeded", "the tour job succeeds", done)
    r = api.get("/v1/jobs/%s/result" % job)
    plan = r.json() if r.status == 200 else {}
    check(r.status == 200 and plan.get("status") == "optimal", "GET /result of the tour", r)

    points, legs = plan.get("trajectory", []), plan.get("legs", [])
    check("slot_s" not in plan and len(points) > 2 and len(plan["schedule"]) == len(points) - 1,
          "the tour's trajectory is its flight, with no one slot_s", plan.get("slot_s"))
    times = [p["t"] for p in points]
    check(times == sorted(set(times)), "its points' times increase", times[:5])
    bounds = [(leg["first_point"], leg["last_point"]) for leg in legs]
    check(bounds and bounds[0][0] == 0 and bounds[-1][1] == len(points) - 1
          and all(a[1] == b[0] for a, b in zip(bounds, bounds[1:])),
          "the legs tile the trajectory, each from where the last one ends", bounds)
    check(all(close(points[leg["last_point"]]["t"] - points[leg["first_point"]]["t"],
                    leg["laps"] * leg["duration_s"], 1e-9) for leg in legs),
          "each leg spans all its laps of its own duration", legs)
    check(close(sum(leg["total_energy_J"] for leg in legs), plan["energy_J"], 1e-9),
          "the legs' energies add up to the plan's", plan["energy_J"])

    r = api.post("/v1/evaluate", {"scenario": scenario, "plan": plan})
    ev = r.json() if r.status == 200 else {}
    check(r.status == 200 and ev.get("feasible") is True, "POST /v1/evaluate of the whole plan",
          r)
    check(ev and close(ev["energy_J"], plan["energy_J"]) and ev["duration_s"] == plan["duration_s"]
          and all(close(a, b) for a, b in zip(ev["collected_bits"], plan["collected_bits"])),
          "the evaluation is the plan's own: energy, duration, bits", ev)

    with tempfile.TemporaryDirectory() as tmp:
        scenario_path, plan_path = os.path.join(tmp, "s.json"), os.path.join(tmp, "p.json")
        for path, doc in ((scenario_path, scenario), (plan_path, plan)):
            with open(path, "w") as f:
                json.dump(doc, f)
        run = subprocess.run([BUOYPLAN, "check", scenario_path, plan_path],
                             capture_output=True, text=True, timeout=60)
        out = json.loads(run.stdout) if run.returncode == 0 else {}
        check(run.returncode == 0 and out.get("feasible") is True
              and close(out["energy_J"], plan["energy_J"]),
              "buoyplan check passes the whole plan with its energy", run.stderr or run.stdout)

    # A cyclical plan entered from a start: the entry is counted and checked.
    scenario = example("cyclical_6G_wind10_M15_eight")
    scenario["mission"]["start"] = [-800, -300]
    job = submit(api, scenario).json()["id"]
    done = wait_terminal(api, job, 170)
    r = api.get("/v1/jobs/%s/result" % job)
    plan = r.json() if r.status == 200 else {}
    entry = plan.get("entry", {})
    check(plan.get("status") == "optimal" and entry.get("feasible") is True,
          "GET /result of a cyclical mission with a start: optimal, its entry feasible",
          {k: plan.get(k) for k in ("status", "message")})
    check(entry and close(plan["energy_J"],
                          entry["energy_J"] + plan["laps"] * plan["lap"]["energy_J"]),
          "its energy is the entry's plus laps times the lap's", plan.get("energy_J"))
    r = api.post("/v1/evaluate", {"scenario": scenario, "plan": plan})
    ev = r.json() if r.status == 200 else {}
    check(r.status == 200 and ev.get("feasible") is True and close(ev["energy_J"], plan["energy_J"])
          and ev.get("entry", {}).get("feasible") is True,
          "POST /v1/evaluate of the entered plan agrees with it", ev)
    if entry:
        for point in entry["trajectory"][4:7]:
            point["vx"], point["vy"] = 0.2 * point["vx"], 0.2 * point["vy"]
    r = api.post("/v1/evaluate", {"scenario": scenario, "plan": plan})
    ev = r.json() if r.status == 200 else {}
    check(r.status == 200 and ev.get("feasible") is False
          and ev.get("entry", {}).get("violations", {}).get("min_airspeed_mps", 0) > 1,
          "an entry slowed below V* fails the plan, and the verdict says where", ev)
finally:
    svc.close()
checks.exit()

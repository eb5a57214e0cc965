"""A fleet job fans out its tours as child jobs (issue 26), on the memory store with two
workers, through Prism: its progress counts its children (done rises to total), its
children are listed by ?parent=, each a job of its own; the result is a fleet of two
parts, each a tour plan; DELETE of the fleet job deletes its children; and cancelling
another fleet job cancels its unfinished children. The jobs are read through Prism (the
Job schema: parent, progress.children); the fleet scenario and plan go direct, until
openapi.yaml declares the fleet mission."""

import copy
import time

from harness import Checks, Service, example, submit, wait_for, wait_terminal

checks = Checks("fleet_fanout")
check = checks.check
FLEET = example("fleet_two_aircraft")  # two round trips of two buoys each: seconds


def children_of(client, fleet_id):
    return client.get("/v1/jobs?limit=100&parent=" + fleet_id).json()["jobs"]


svc = Service(checks, "--workers", "2")
api, direct = svc.api, svc.direct
try:
    fleet = submit(direct, FLEET).json()
    check(fleet["parent"] is None, "a client's job has no parent", fleet)
    counts, deadline, job = [], time.time() + 300, None
    while time.time() < deadline:
        job = api.get("/v1/jobs/" + fleet["id"]).json()
        progress = job["progress"] or {}
        if progress.get("children"):
            counts.append((progress["children"]["done"], progress["children"]["total"]))
        if job["state"] in ("succeeded", "failed", "cancelled"):
            break
        time.sleep(0.2)
    print("children (done, total) seen:", sorted(set(counts)), flush=True)
    check(job and job["state"] == "succeeded", "the fleet job succeeds", job)
    check(job["progress"]["phase"] == "fleet", "its progress is the fleet's", job["progress"])
    done_seen = sorted({done for done, _ in counts})
    check(len(done_seen) >= 3 and any(done < total for done, total in counts),
          "its children's done count rises while they run", counts)
    check(all(done <= total for done, total in counts), "done never exceeds total", counts)
    check(job["progress"]["best_energy_J"] is not None, "it reports the best fleet energy")

    children = children_of(api, fleet["id"])
    final = job["progress"]["children"]
    check(len(children) == final["total"] == final["done"] and len(children) >= 2,
          "?parent= lists every child (%d), all ended" % len(children), final)
    # A tour the search tries may have no plan (failed no_plan_found): a result, too.
    check(all(c["parent"] == fleet["id"] and c["state"] in ("succeeded", "failed")
              and c["result_available"] for c in children),
          "each child is a job of this fleet job that ended with a plan",
          [(c["parent"], c["state"], c["plan_status"]) for c in children])
    check(sum(c["state"] == "succeeded" for c in children) >= 2,
          "the two parts' tours, at least, succeeded")
    everything = [j["id"] for j in api.get("/v1/jobs?limit=100").json()["jobs"]]
    check(all(c["id"] in everything for c in children), "children are listed beside every job")

    plan = direct.get("/v1/jobs/%s/result" % fleet["id"]).json()
    parts = plan.get("fleet") or []
    check(len(parts) == 2, "the plan is a fleet of two parts", [p.get("uav") for p in parts])
    check(all(isinstance(p.get("plan"), dict) and p["plan"].get("trajectory") for p in parts),
          "each part is a tour plan", [p.get("message") for p in parts])
    verdict = direct.post("/v1/evaluate", {"scenario": FLEET, "plan": plan})
    check(verdict.status == 200 and verdict.json()["feasible"] is True
          and abs(verdict.json()["energy_J"] - plan["energy_J"]) <= 1e-9 * plan["energy_J"]
          and len(verdict.json()["fleet"]) == 2,
          "POST /v1/evaluate judges the fleet plan aircraft by aircraft, as it was planned",
          verdict.json())
    check(abs(plan["energy_J"] - job["energy_J"]) <= 1e-9 * plan["energy_J"],
          "the job's energy is the plan's")

    # The same field for the least makespan, on larger batteries: another fleet job (not
    # answered from the first's cache), whose tours of the same aircraft and buoys are the
    # first's children's (a battery changes nothing a tour solves).
    faster = copy.deepcopy(FLEET)
    faster["mission"]["objective"] = "makespan"
    for uav in faster["mission"]["uavs"]:
        uav["battery_J"] += 5000
    second = submit(direct, faster).json()
    end = wait_terminal(direct, second["id"], 300)
    check(end and end["state"] == "succeeded" and not end["cached"],
          "the same field for the least makespan is a fleet job of its own", end)
    reused = [c for c in children_of(direct, second["id"]) if c["cached"]]
    check(reused, "its tours already solved come from the result cache, as any job's",
          [(c["id"], c["cached"]) for c in children_of(direct, second["id"])])
    r = api.delete("/v1/jobs/" + second["id"])
    check(r.status == 204, "DELETE of the second fleet job", r)

    r = api.delete("/v1/jobs/" + fleet["id"])
    check(r.status == 204, "DELETE of the finished fleet job", r)
    gone = [api.get("/v1/jobs/" + c["id"]).status for c in children]
    check(all(s == 404 for s in gone), "deletes its children", gone)

    # --- cancel: another fleet (other data: no child is answered from the cache) --------
    other = copy.deepcopy(FLEET)
    for b in other["buoys"]:
        b["data_bits"] *= 1.1
    cancelled = submit(direct, other).json()
    running = wait_for(lambda: [c for c in children_of(direct, cancelled["id"])
                                if c["state"] == "running"], 60, 0.1)
    check(running, "the other fleet job's children run")
    r = api.post("/v1/jobs/%s/cancel" % cancelled["id"])
    check(r.status == 202, "cancel of the running fleet job answers 202", r)
    end = wait_terminal(api, cancelled["id"], 30)
    check(end and end["state"] == "cancelled", "the fleet job ends cancelled", end)
    left = wait_for(lambda: all(c["state"] in ("succeeded", "failed", "cancelled")
                                for c in children_of(direct, cancelled["id"])), 20, 0.1)
    states = [c["state"] for c in children_of(direct, cancelled["id"])]
    check(left and "cancelled" in states, "its unfinished children are cancelled", states)
finally:
    svc.close()
checks.exit()

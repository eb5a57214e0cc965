"""A fleet job on Redis (issue 26): an API process (--workers 0) and two `buoyplan worker`
processes. The worker that coordinates the fleet job is killed with SIGKILL (its solver
children with it) once some of the fleet's children are done: after its lease the other
worker takes the fleet job again (attempts 2), its search finds the same children by their
Idempotency-Keys, the killed worker's child runs again, and the fleet ends with the same
plan (each aircraft's buoys, energy to 1e-9) as an undisturbed run of the same scenario.
The result cache is off, so that the second run solves its tours again."""

import time

from harness import (Checks, Client, RedisServer, Server, example, kill_tree, submit,
                     wait_for, wait_terminal)

checks = Checks("redis_fleet_fanout")
check = checks.check
# Long enough to be killed in the middle of: 4 loiters, then rounds of tours (the
# two-aircraft fleet's round trips end within seconds now).
FLEET = example("fleet_twelve_buoys_three_aircraft")


def parts(client, job_id):
    plan = client.get("/v1/jobs/%s/result" % job_id).json()
    return {p["uav"]: (p["buoys"], p["energy_J"]) for p in plan["fleet"]}, plan["energy_J"]


def coordinator(workers, job_id):
    for w in workers:
        if any(e.get("event") == "fleet_coordinating" and e.get("job_id") == job_id
               for e in w.events()):
            return w
    return None


redis = RedisServer()
common = ["--store", redis.url, "--lease", "3", "--result-cache", "0"]
api_server = Server(*common, "--workers", "0")
workers = [Server(*common, "--workers", "1", role="worker") for _ in range(2)]
api = Client(api_server.port, checks, through_prism=False)
try:
    undisturbed = submit(api, FLEET).json()
    end = wait_terminal(api, undisturbed["id"], 300)
    check(end and end["state"] == "succeeded", "an undisturbed fleet job succeeds", end)
    reference, reference_energy = parts(api, undisturbed["id"])
    reference_children = api.get("/v1/jobs?limit=100&parent=" + undisturbed["id"]).json()["jobs"]

    disturbed = submit(api, FLEET).json()
    some_done = wait_for(lambda: ((api.get("/v1/jobs/" + disturbed["id"]).json()["progress"]
                                   or {}).get("children") or {}).get("done", 0) >= 2, 120, 0.1)
    check(some_done, "the second fleet job has children done")
    victim = coordinator(workers, disturbed["id"])
    check(victim is not None, "one worker coordinates it")
    survivor = [w for w in workers if w is not victim][0]
    kill_tree(victim)
    retaken = wait_for(lambda: api.get("/v1/jobs/" + disturbed["id"]).json()["attempts"] == 2,
                       60, 0.2)
    check(retaken, "after its lease the other worker takes the fleet job again (attempts 2)")
    end = wait_terminal(api, disturbed["id"], 300)
    check(end and end["state"] == "succeeded", "the fleet job still succeeds", end)
    got, energy = parts(api, disturbed["id"])
    check(set(got) == set(reference)
          and all(got[u][0] == reference[u][0] for u in got),
          "each aircraft collects the same buoys", {"got": got, "reference": reference})
    check(all(abs(got[u][1] - reference[u][1]) <= 1e-9 * max(1.0, abs(reference[u][1]))
              for u in got) and abs(energy - reference_energy) <= 1e-9 * reference_energy,
          "with the same energy, aircraft by aircraft", {"got": got, "reference": reference})
    children = api.get("/v1/jobs?limit=100&parent=" + disturbed["id"]).json()["jobs"]
    # A tour the search tried may fail (no_plan_found) in both runs alike.
    check(sorted(c["state"] for c in children)
          == sorted(c["state"] for c in reference_children),
          "one child per tour, ended as the undisturbed run's (%d, %d)"
          % (len(children), len(reference_children)),
          [(c["state"], c["attempts"]) for c in children])
    print("children taken again:", sum(c["attempts"] > 1 for c in children), flush=True)
finally:
    api_server.stop()
    for w in workers:
        if w.proc.poll() is None:
            w.stop()
    redis.close()
checks.exit()

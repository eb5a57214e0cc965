"""redis-server stopped mid-run and started again (AOF on): during the outage POST and
/readyz answer 503 (problem+json with Retry-After; the reason named) and no process
crashes; afterwards the API and the worker reconnect by themselves, every acknowledged job
is still there and ends, and new jobs run."""

import time

from harness import (Checks, Client, RedisServer, Server, medium_scenario, small_scenario,
                     submit, wait_for, wait_running, wait_terminal)

checks = Checks("redis_outage")
check = checks.check

redis = RedisServer()
common = ["--store", redis.url, "--lease", "3"]
api = Server(*common, "--workers", "0")
worker = Server(*common, "--workers", "1", role="worker")
client = Client(api.port, checks, through_prism=False, timeout=30)
try:
    acknowledged = []
    for i in range(4):
        r = submit(client, medium_scenario(40 + i))
        check(r.status == 202, "job %d accepted" % i, r)
        acknowledged.append(r.json()["id"])
    check(wait_running(client, acknowledged[0], 60, with_progress=False) is not None,
          "the first job runs")

    redis.stop()
    r = submit(client, small_scenario(50))
    check(r.status == 503 and r.content_type == "application/problem+json"
          and r.json()["code"] == "store-unavailable" and r.header("Retry-After"),
          "POST during the outage: 503 store-unavailable with Retry-After", r)
    r = client.get("/readyz")
    check(r.status == 503 and any("store unavailable" in x for x in r.json()["reasons"]),
          "/readyz during the outage: 503 with the reason", r)
    r = client.get("/v1/jobs/" + acknowledged[0])
    check(r.status == 503 and r.json()["code"] == "store-unavailable",
          "GET during the outage: 503, not a hang", r)
    check(client.get("/healthz").status == 200, "the API process lives (healthz)")
    # Long enough for the worker to meet the outage too (its lease renewal is due every
    # lease / 3 = 1 s, and it polls for jobs every second).
    time.sleep(4)
    check(api.proc.poll() is None and worker.proc.poll() is None, "no process crashed")
    check(client.post("/v1/jobs", small_scenario(52)).status == 503, "POST still answers 503")

    redis.start()
    check(wait_for(lambda: client.get("/readyz").status == 200, 30, 0.2),
          "after the restart the API is ready again by itself")
    ends = {i: wait_terminal(client, i, 180) for i in acknowledged}
    check(all(j and j["state"] == "succeeded" for j in ends.values()),
          "every acknowledged job is still there and succeeds",
          {i: j and (j["state"], j["error"]) for i, j in ends.items()})
    fresh = submit(client, small_scenario(51))
    check(fresh.status == 202, "a new job is accepted", fresh)
    done = wait_terminal(client, fresh.json()["id"], 120)
    check(done and done["state"] == "succeeded", "and runs on the reconnected worker", done)
    met = {e.get("event") for e in worker.events()} & {
        "worker_waiting_for_store", "job_end_waiting_for_store", "lease_not_renewed"}
    check(met, "the worker met the outage, waited, and went on", met)
    check(api.proc.poll() is None and worker.proc.poll() is None, "no process crashed")
finally:
    api.stop()
    worker.stop()
    redis.close()
checks.exit()

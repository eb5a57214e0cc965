"""Attempts on a real redis-server (issue 22, bug classes of the outside audit):
- a live lease is never stolen: a job that runs for more than two leases on a worker that
  keeps renewing, beside an idle worker polling for lost leases (XAUTOCLAIM), ends with
  attempts = 1, never run by the idle worker;
- --max-attempts 2 is two takings: the job's worker killed (SIGKILL) twice, the next
  worker ends it failed worker_lost with attempts = 2, and runs no solver for it."""

from harness import (Checks, Client, RedisServer, Server, kill_tree, slow_scenario, submit,
                     wait_for, wait_running, wait_terminal)

checks = Checks("redis_attempts")
check = checks.check
LEASE = 2


def attempts(client, job_id):
    return client.get("/v1/jobs/" + job_id).json()["attempts"]


def ran(server, job_id):
    """The takings of the job this worker logged (it started running it)."""
    return [e for e in server.events() if e.get("event") == "job" and e.get("job_id") == job_id
            and e.get("state") == "running"]


redis = RedisServer()
common = ["--store", redis.url, "--lease", str(LEASE), "--max-attempts", "2"]
api = Server(*common, "--workers", "0")
client = Client(api.port, checks, through_prism=False, timeout=60)
servers = [api]
try:
    # --- a live lease stays its worker's ---------------------------------------------
    busy = Server(*common, "--workers", "1", role="worker")
    servers.append(busy)
    job = submit(client, slow_scenario(3)).json()
    check(wait_running(client, job["id"], 60) is not None, "live: the job runs")
    idle = Server(*common, "--workers", "1", role="worker")  # polls XAUTOCLAIM every second
    servers.append(idle)
    lasted = wait_for(lambda: (client.get("/v1/jobs/" + job["id"]).json()["progress"] or {})
                      .get("elapsed_s", 0) > 2 * LEASE + 1, 120, 0.2)
    check(lasted, "live: the job has run for more than two leases")
    check(client.post("/v1/jobs/%s/cancel" % job["id"]).status == 202, "live: it is cancelled")
    end = wait_terminal(client, job["id"], 60)
    check(end and end["state"] == "cancelled" and end["attempts"] == 1,
          "live: it ends with attempts = 1 (its lease was never taken over)", end)
    check(not ran(idle, job["id"]), "live: the idle worker never ran it", ran(idle, job["id"]))
    for s in (busy, idle):
        s.stop()
    servers = [api]

    # --- --max-attempts 2 -------------------------------------------------------------
    job = submit(client, slow_scenario(4)).json()
    for taking in (1, 2):
        worker = Server(*common, "--workers", "1", role="worker")
        servers.append(worker)
        check(wait_for(lambda: attempts(client, job["id"]) == taking and worker.children(),
                       60, 0.1),
              "max: taking %d runs a solver (attempts = %d)" % (taking, taking))
        kill_tree(worker)
    last = Server(*common, "--workers", "1", role="worker")
    servers.append(last)
    end = wait_terminal(client, job["id"], 60)
    check(end and end["state"] == "failed" and end["error"]["code"] == "worker_lost"
          and end["attempts"] == 2,
          "max: after two lost workers the job fails worker_lost with attempts = 2", end)
    check(not ran(last, job["id"]) and not last.children(),
          "max: the third worker ran no third attempt", ran(last, job["id"]))
finally:
    for s in servers:
        if s.proc.poll() is None:
            s.stop()
    redis.close()
checks.exit()

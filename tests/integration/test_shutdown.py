"""Graceful shutdown under load: SIGTERM stops new jobs (503 shutting-down), cancels the
queued ones, lets running ones finish within the grace period, cancels the rest, and the
server exits 0 leaving no worker behind. A second SIGTERM cuts the grace short; a SIGHUP
(reload the keys) does not."""

import os
import signal
import time

from harness import (Checks, Client, Server, Service, medium_scenario, slow_scenario,
                     small_scenario, submit, wait_running)


checks = Checks("shutdown")
check = checks.check
GRACE = 8
KEEP_ALIVE = 6  # idle connections (Prism's) may hold the exit up to this
svc = Service(checks, "--workers", "2", "--shutdown-grace", GRACE, "--kill-grace", "2",
              "--keep-alive", KEEP_ALIVE)
api, server = svc.api, svc.server
try:
    slow = submit(api, slow_scenario(1)).json()
    wait_running(api, slow["id"], 20)
    small = submit(api, medium_scenario(1)).json()   # about 0.4 s on the second worker
    wait_running(api, small["id"], 20, with_progress=False)
    queued = [submit(api, slow_scenario(2 + i)).json() for i in range(3)]
    children = server.children()
    check(len(children) >= 1, "workers are running", children)
    t0 = time.time()
    server.signal(signal.SIGTERM)
    time.sleep(0.3)
    r = svc.direct.post("/v1/jobs", small_scenario(9))
    check(r.status == 503 and r.json()["code"] == "shutting-down" and r.header("Retry-After"),
          "during the grace period a new job is 503 shutting-down", r)
    r = svc.direct.get("/readyz")
    check(r.status == 503 and "shutting down" in r.json()["reasons"], "readyz is 503", r)
    r = svc.direct.get("/v1/jobs/" + queued[0]["id"])
    check(r.status == 200 and r.json()["state"] == "cancelled"
          and r.json()["error"]["code"] == "shutdown",
          "queued jobs are cancelled at once (shutdown), and jobs can still be read", r)
    code = server.wait(GRACE + 2 + KEEP_ALIVE + 10)
    took = time.time() - t0
    check(code == 0, "the server exits 0 (after %.1f s)" % took, code)
    check(took < GRACE + 2 + KEEP_ALIVE + 3,
          "within grace + kill grace + keep-alive + margin (%.1f s)" % took)
    final = {}
    for e in server.events():
        if e.get("event") == "job":
            final[e["job_id"]] = e
    started = next(e["ts"] for e in server.events() if e.get("event") == "shutdown_started")
    check(final[small["id"]]["state"] == "succeeded" and final[small["id"]]["ts"] >= started,
          "a job running at SIGTERM that needs less than the grace period finished",
          (started, final[small["id"]]))
    check(final[slow["id"]]["state"] == "cancelled"
          and final[slow["id"]]["error_code"] == "shutdown",
          "the long running job was cancelled at the end of the grace period", final[slow["id"]])
    check(all(final[q["id"]]["state"] == "cancelled" for q in queued),
          "every queued job was cancelled")
    check(any(e.get("event") == "shutdown_complete" for e in server.events()), "shutdown is logged")
    alive = [p for p in children if os.path.exists("/proc/%d" % p)
             and open("/proc/%d/stat" % p).read().split(") ")[1].split()[0] != "Z"]
    check(not alive, "no worker process is left", alive)
finally:
    svc.close()


def second_signal():
    """A grace of 120 s: SIGHUP during it changes nothing, a second SIGTERM ends it."""
    server = Server("--workers", "1", "--shutdown-grace", 120, "--kill-grace", "2")
    try:
        client = Client(server.port, checks, through_prism=False)
        job = submit(client, slow_scenario(7)).json()
        wait_running(client, job["id"], 20)
        server.signal(signal.SIGTERM)
        time.sleep(0.5)
        server.signal(signal.SIGHUP)
        time.sleep(1.0)
        hurried = [e for e in server.events() if e.get("event") == "shutdown_hurried"]
        check(server.proc.poll() is None and not hurried,
              "SIGHUP during the grace period does not cut it short", hurried)
        server.signal(signal.SIGTERM)
        code = server.wait(60)
        hurried = [e for e in server.events() if e.get("event") == "shutdown_hurried"]
        check(code == 0 and hurried and hurried[0].get("signal") == signal.SIGTERM,
              "a second SIGTERM cuts the 120 s grace short, and the server exits 0", hurried)
    finally:
        if server.proc.poll() is None:
            server.stop()


second_signal()
checks.exit()

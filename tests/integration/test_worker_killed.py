"""A worker process killed mid-solve fails only its job, with a reason; the next succeeds."""

import os
import signal

from harness import (Checks, Service, slow_scenario, small_scenario, submit, wait_running,
                     wait_terminal)

checks = Checks("worker_killed")
check = checks.check
svc = Service(checks, "--workers", "1")
api = svc.api
try:
    victim = submit(api, slow_scenario(1)).json()
    check(wait_running(api, victim["id"], 20) is not None, "the slow job is running with progress")
    children = svc.server.children()
    check(len(children) == 1, "one worker process is a child of the server", children)
    with open("/proc/%d/cmdline" % children[0], "rb") as f:
        cmdline = f.read().split(b"\0")
    check(cmdline[1:4] == [b"solve", b"-", b"--progress"], "it runs `buoyplan solve - --progress`",
          cmdline)
    os.kill(children[0], signal.SIGKILL)
    job = wait_terminal(api, victim["id"], 15)
    check(job and job["state"] == "failed", "the killed worker's job failed", job)
    check(job["error"]["code"] == "worker_crashed" and "signal 9" in job["error"]["message"],
          "its reason names the signal", job["error"])
    r = api.get("/v1/jobs/%s/result" % victim["id"])
    check(r.status == 409 and r.json()["code"] == "no-result",
          "it has no result (409 no-result)", r)
    after = submit(api, small_scenario(1)).json()
    done = wait_terminal(api, after["id"], 30)
    check(done and done["state"] == "succeeded", "the next job succeeds on a new worker", done)
    r = api.get("/healthz")
    check(r.status == 200, "the server lives on", r)
    crashed = [e for e in svc.server.events() if e.get("event") == "worker_crashed"]
    check(len(crashed) == 1 and crashed[0]["signal"] == 9, "the crash is logged", crashed)
finally:
    svc.close()
checks.exit()

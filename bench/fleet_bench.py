"""Dispatch latency and the re-run of a killed worker's job (bench/service_bench.sh runs
this; it prints numbers and asserts nothing). Uses the integration harness's processes:
a real redis-server on a free loopback port, `buoyplan serve` and `buoyplan worker`.

- dispatch: N tiny jobs one after the other (the queue is empty each time), started_at
  minus created_at of each, for the memory store (one process) and for Redis (an API
  replica with --workers 0 and a worker process);
- re-run: a job held by one of two workers, that worker killed with SIGKILL: the time from
  the kill to the job running again on the other worker, and to its end, for two leases.
"""

import os
import sys
import time
from datetime import datetime

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "integration"))
from harness import (Checks, Client, RedisServer, Server, kill_tree, submit,  # noqa: E402
                     wait_for, wait_running, wait_terminal)

N = int(os.environ.get("DISPATCH_JOBS", "40"))
checks = Checks("fleet_bench")


def tiny(i):
    return {"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 2e7 + 1000 * i}],
            "mission": {"type": "transit", "start": [-200, 0], "end": [200, 0]},
            "params": {"slot_s": 1.0}}


def holding(i):
    return {"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 6e8 + 1000 * i}],
            "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]},
            "params": {"slot_s": 0.2}}


def seconds(ts):
    return datetime.fromisoformat(ts.replace("Z", "+00:00")).timestamp()


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100 * (len(values) - 1))))]


def dispatch(client, label):
    waits = []
    for i in range(N):
        job = submit(client, tiny(i)).json()
        end = wait_terminal(client, job["id"], 120)
        if end and end["started_at"]:
            waits.append(1000 * (seconds(end["started_at"]) - seconds(end["created_at"])))
    print("dispatch %-6s submit -> worker start: p50 %6.1f ms  p99 %6.1f ms  (%d jobs, "
          "timestamps in ms)" % (label, percentile(waits, 50), percentile(waits, 99), len(waits)),
          flush=True)


def rerun(redis, lease):
    common = ["--store", redis.url, "--lease", str(lease)]
    api = Server(*common, "--workers", "0")
    workers = [Server(*common, "--workers", "1", role="worker") for _ in range(2)]
    client = Client(api.port, checks, through_prism=False)
    try:
        job = submit(client, holding(lease)).json()
        wait_running(client, job["id"], 60, with_progress=False)
        holder = wait_for(lambda: [w for w in workers if w.children()], 10)[0]
        killed_at = time.time()
        kill_tree(holder)
        again = wait_for(lambda: client.get("/v1/jobs/" + job["id"]).json()["attempts"] == 2,
                         120, 0.02)
        running_at = time.time()
        end = wait_terminal(client, job["id"], 120)
        print("re-run   lease %4.1f s: kill -> running again %5.2f s, kill -> %s %5.2f s"
              % (lease, running_at - killed_at, end["state"],
                 seconds(end["finished_at"]) - killed_at) if again and end else
              "re-run   lease %s s: the job did not run again" % lease, flush=True)
    finally:
        for s in [api] + workers:
            if s.proc.poll() is None:
                s.stop()


memory = Server("--workers", "1")
try:
    dispatch(Client(memory.port, checks, through_prism=False), "memory")
finally:
    memory.stop()
redis = RedisServer()
try:
    api = Server("--store", redis.url, "--workers", "0")
    worker = Server("--store", redis.url, "--workers", "1", role="worker")
    try:
        dispatch(Client(api.port, checks, through_prism=False), "redis")
    finally:
        api.stop()
        worker.stop()
    for lease in (10, 3):
        rerun(redis, lease)
finally:
    redis.close()

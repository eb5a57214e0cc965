"""Two API replicas (--workers 0) and one worker on one Redis:
- an event stream opened on replica A, cut, and resumed on replica B with Last-Event-ID:
  no event missing, none repeated (the reference is a replay of the whole stream);
- a cancel sent to B reaches the worker that runs the job within a second, and the job
  keeps its best plan;
- a restart of replica A loses nothing: jobs, results and Idempotency-Keys are all there;
- a worker paused (SIGSTOP) past its lease loses its job to a second worker, which ends it;
  resumed, the first worker finds its lease lost and writes nothing: a result is written
  once (test_redis_fencing has the whole race)."""

import http.client
import os
import signal

from harness import (HOST, Checks, Client, RedisServer, Server, slow_scenario, small_scenario,
                     medium_scenario, submit, wait_for, wait_running, wait_terminal)
from datetime import datetime

checks = Checks("redis_replicas")
check = checks.check


def read_events(port, job_id, last_event_id=None, stop_after=None):
    """The events of a stream as (name, id) pairs, until `done`, or cut after stop_after
    events other than heartbeats."""
    conn = http.client.HTTPConnection(HOST, port, timeout=60)
    headers = {"Last-Event-ID": str(last_event_id)} if last_event_id is not None else {}
    conn.request("GET", "/v1/jobs/%s/events" % job_id, headers=headers)
    resp = conn.getresponse()
    events, buf = [], b""
    while True:
        chunk = resp.read1(65536)
        if not chunk:
            break
        buf += chunk
        while b"\n\n" in buf:
            block, buf = buf.split(b"\n\n", 1)
            fields = dict(line.split(": ", 1) for line in block.decode().splitlines()
                          if ": " in line)
            if fields.get("event") in (None, "heartbeat"):
                continue
            events.append((fields["event"], fields["id"]))  # done's is "VERSION-done"
            if fields["event"] == "done" or (stop_after and len(events) >= stop_after):
                conn.close()  # the cut: the client goes away mid-stream
                return events
    conn.close()
    return events


def log_time(server, event, job_id):
    for e in server.events():
        if e.get("event") == event and e.get("job_id") == job_id:
            return datetime.fromisoformat(e["ts"].replace("Z", "+00:00")).timestamp()
    return None


redis = RedisServer()
common = ["--store", redis.url, "--lease", "3"]
api_a = Server(*common, "--workers", "0")
api_b = Server(*common, "--workers", "0")
worker = Server(*common, "--workers", "1", role="worker")
a = Client(api_a.port, checks, through_prism=False)
b = Client(api_b.port, checks, through_prism=False)
try:
    # --- an event stream resumed on another replica -------------------------------------
    keyed = submit(a, small_scenario(7), headers={"Idempotency-Key": "replicas-1"}).json()
    check(wait_terminal(b, keyed["id"], 120)["state"] == "succeeded", "a keyed job succeeds")
    job = submit(a, slow_scenario(3)).json()
    check(wait_running(b, job["id"], 60) is not None, "a slow job runs, with progress")
    on_a = read_events(api_a.port, job["id"], stop_after=4)
    check(len(on_a) == 4 and on_a[0][0] == "state", "replica A streams state, then progress",
          on_a)
    wait_running(b, job["id"], 5)  # more progress meanwhile
    stream_b = {}

    # --- cancel through B, while B's stream resumes ---------------------------------------
    import threading
    reader = threading.Thread(target=lambda: stream_b.setdefault(
        "events", read_events(api_b.port, job["id"], last_event_id=on_a[-1][1])))
    reader.start()
    r = b.post("/v1/jobs/%s/cancel" % job["id"])
    check(r.status == 202, "cancel of a running job through B answers 202", r)
    end = wait_terminal(b, job["id"], 60)
    reader.join(60)
    check(end and end["state"] == "cancelled" and end["result_available"]
          and end["plan_status"] == "cancelled",
          "the job ends cancelled and keeps its best plan", end)
    asked = log_time(api_b, "job_cancel_requested", job["id"])
    stopped = log_time(worker, "worker_stopping", job["id"])
    delay = stopped - asked if asked and stopped else None
    print("cancel on B -> the worker stops its solve: %s s" % delay, flush=True)
    check(delay is not None and 0 <= delay <= 1.0,
          "the cancel reached the worker within 1 s (%s s)" % delay)

    on_b = stream_b.get("events", [])
    reference = read_events(api_b.port, job["id"], last_event_id=on_a[0][1])
    resumed = on_a[1:] + on_b
    check(on_b and on_b[-1][0] == "done", "the resumed stream on B runs to done", on_b[-3:])
    check(resumed == reference,
          "A's events then B's are the whole stream: none missing, none repeated (%d events)"
          % len(resumed), {"a": on_a, "b": on_b[:6], "reference": reference[:10]})
    ids = [int(i) for name, i in resumed if name != "done"]
    check(ids == sorted(set(ids)), "event ids only grow", ids[:20])

    # --- a restart of replica A loses nothing ------------------------------------------
    before = {i: a.get("/v1/jobs/" + i).json() for i in (keyed["id"], job["id"])}
    listed = a.get("/v1/jobs?limit=10").json()["jobs"]
    api_a.stop()
    api_a = Server(*common, "--workers", "0")
    a = Client(api_a.port, checks, through_prism=False)
    after = {i: a.get("/v1/jobs/" + i).json() for i in before}
    check(after == before, "after a restart, replica A answers the same jobs", after)
    check(a.get("/v1/jobs?limit=10").json()["jobs"] == listed, "and the same job list")
    r = a.get("/v1/jobs/%s/result" % keyed["id"])
    check(r.status == 200 and r.json()["energy_J"] == before[keyed["id"]]["energy_J"],
          "and the same plan", r)
    r = submit(a, small_scenario(7), headers={"Idempotency-Key": "replicas-1"})
    check(r.status == 202 and r.json()["id"] == keyed["id"]
          and r.header("Idempotent-Replayed") == "true",
          "and its Idempotency-Keys replay", r)
    fresh = submit(a, small_scenario(8)).json()
    check(wait_terminal(a, fresh["id"], 120)["state"] == "succeeded",
          "and a new job runs")

    # --- a paused worker's late end does not overwrite the re-run's --------------------
    paused = submit(a, medium_scenario(9)).json()
    check(wait_running(b, paused["id"], 60, with_progress=False) is not None,
          "a job runs on the only worker")
    os.kill(worker.pid, signal.SIGSTOP)  # its child solves on; the worker renews no lease
    second = Server(*common, "--workers", "1", role="worker")
    try:
        taken = wait_for(lambda: b.get("/v1/jobs/" + paused["id"]).json()["attempts"] == 2, 60)
        check(taken, "after the lease a second worker takes the job (attempts = 2)")
        end = wait_terminal(b, paused["id"], 120)
        plan = b.get("/v1/jobs/%s/result" % paused["id"]).body
        os.kill(worker.pid, signal.SIGCONT)
        lost = wait_for(lambda: [
            e for e in worker.events() if e.get("job_id") == paused["id"] and e.get("event")
            in ("lease_lost", "stale_attempt_write_refused")], 120, 0.2)
        check(lost, "the resumed worker finds its lease lost and writes nothing (logged)")
        now = b.get("/v1/jobs/" + paused["id"]).json()
        check(end and end["state"] == "succeeded" and now == end
              and b.get("/v1/jobs/%s/result" % paused["id"]).body == plan,
              "the job and its plan are the second worker's, unchanged", now)
    finally:
        os.kill(worker.pid, signal.SIGCONT)
        second.stop()
finally:
    for s in (api_a, api_b, worker):
        s.stop()
    redis.close()
checks.exit()

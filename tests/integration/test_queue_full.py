"""A full queue answers 503 with Retry-After, and readiness says so; room comes back.
Event streams of a queued job: heartbeats, the cap on open streams, the maximum duration."""

import threading
import time

from harness import (Checks, Service, slow_scenario, small_scenario, submit, wait_running,
                     wait_terminal)

checks = Checks("queue_full")
check = checks.check
svc = Service(checks, "--workers", "1", "--queue-depth", "2", "--retry-after", "3",
              "--sse-heartbeat", "0.5", "--max-sse-streams", "1", "--sse-max-duration", "2")
api = svc.api
try:
    running = submit(api, slow_scenario(1)).json()
    check(wait_running(api, running["id"], 20) is not None, "the first job runs on the one worker")
    queued = [submit(api, slow_scenario(2 + i)) for i in range(2)]
    check(all(r.status == 202 for r in queued), "two more fill the queue of 2", queued)
    check([r.json()["queue_position"] for r in queued] == [0, 1], "their queue positions", queued)
    r = submit(api, small_scenario(1))
    check(r.status == 503 and r.json()["code"] == "queue-full", "the next one is 503 queue-full", r)
    check(r.header("Retry-After") == "3", "with Retry-After: 3", r.headers)
    r = api.get("/readyz")
    check(r.status == 503 and "queue full" in r.json()["reasons"], "readyz is 503: queue full", r)
    r = api.get("/metrics")
    check('buoyplan_jobs_rejected_total{reason="queue_full"} 1' in r.body.decode()
          and "buoyplan_queue_depth 2" in r.body.decode()
          and "buoyplan_workers_busy 1" in r.body.decode(),
          "metrics count the rejection, the queue depth and the busy worker", r.body[:400])
    # A queued job's stream is quiet: heartbeats, then it ends at --sse-max-duration.
    waiting = queued[0].json()["id"]
    streams = {}

    def stream():
        t0 = time.time()
        streams["first"] = api.get("/v1/jobs/%s/events" % waiting)
        streams["took"] = time.time() - t0

    first = threading.Thread(target=stream)
    first.start()
    time.sleep(0.5)
    r = api.get("/v1/jobs/%s/events" % waiting)
    check(r.status == 503 and r.json()["code"] == "too-many-streams" and r.header("Retry-After"),
          "a second stream beyond --max-sse-streams 1 is 503", r)
    first.join(10)
    text = streams["first"].body.decode()
    check(streams["first"].status == 200 and text.startswith("retry:") and "event: state" in text
          and text.count("event: heartbeat") >= 2 and "event: done" not in text,
          "a quiet stream sends heartbeats", text[:500])
    check(1.5 < streams["took"] < 5,
          "and ends by itself after --sse-max-duration (%.1f s)" % streams["took"])
    r = api.get("/metrics")
    check("buoyplan_sse_streams 0" in r.body.decode(), "the closed stream frees its slot",
          r.body[:300])

    r = api.post("/v1/jobs/%s/cancel" % queued[1].json()["id"])
    check(r.status == 200 and r.json()["state"] == "cancelled",
          "a queued job cancels at once (200)", r)
    r = submit(api, small_scenario(2))
    check(r.status == 202, "a freed queue slot accepts a job again", r)
    for job in [running, queued[0].json()]:
        api.post("/v1/jobs/%s/cancel" % job["id"])
    done = wait_terminal(api, r.json()["id"], 60)
    check(done and done["state"] == "succeeded", "that job then runs and succeeds", done)
finally:
    svc.close()
checks.exit()

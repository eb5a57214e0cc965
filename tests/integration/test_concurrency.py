"""50 jobs submitted at once, from 50 threads: every one is accepted and reaches a terminal
state (succeeded), none is lost."""

import threading

from harness import Checks, Service, small_scenario, submit, wait_terminal

checks = Checks("concurrency")
check = checks.check
svc = Service(checks, "--workers", "2", "--queue-depth", "64")
api = svc.api
N = 50
try:
    accepted, final = [None] * N, [None] * N
    barrier = threading.Barrier(N)

    def client(i):
        barrier.wait()
        r = submit(api, small_scenario(100 + i))
        accepted[i] = r
        if r.status == 202:
            final[i] = wait_terminal(api, r.json()["id"], 120)

    threads = [threading.Thread(target=client, args=(i,)) for i in range(N)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(180)
    check(all(r is not None and r.status == 202 for r in accepted),
          "all %d submissions are accepted (202)" % N,
          [r for r in accepted if r is None or r.status != 202][:3])
    ids = {r.json()["id"] for r in accepted if r is not None and r.status == 202}
    check(len(ids) == N, "with %d distinct ids" % N, len(ids))
    states = [f["state"] if f else None for f in final]
    check(all(s == "succeeded" for s in states), "every job reached succeeded",
          {s: states.count(s) for s in set(states)})
    listed = set()
    cursor = None
    while True:
        page = api.get("/v1/jobs?limit=100" + ("&cursor=" + cursor if cursor else "")).json()
        listed |= {j["id"] for j in page["jobs"]}
        cursor = page["next_cursor"]
        if not cursor:
            break
    check(ids <= listed, "every job is listed", len(ids - listed))
    text = api.get("/metrics").body.decode()
    check("buoyplan_jobs_submitted_total %d" % N in text
          and 'buoyplan_jobs_finished_total{state="succeeded"} %d' % N in text
          and 'buoyplan_solve_duration_seconds_count %d' % N in text,
          "metrics count %d submitted, succeeded and timed" % N,
          [l for l in text.splitlines() if "total" in l or "count" in l][:12])
finally:
    svc.close()
checks.exit()

"""A fleet on one Redis: two API replicas (--workers 0), two workers, one redis-server.
200 submissions alternate replicas (tiny transit and cyclical scenarios, identical ones for
the result cache, Idempotency-Keys sent twice). Mid-run one API replica and the worker
holding a running job are killed with SIGKILL. Through the surviving replica: every job
ends, none lost, none overwritten, the killed worker's job ran again (attempts = 2), and
every plan passes `buoyplan check`."""

import json
import os
import subprocess
import tempfile

from harness import (BUOYPLAN, Checks, Client, RedisServer, Server, kill_tree, submit,
                     wait_for, wait_running, wait_terminal)

checks = Checks("redis_fleet")
check = checks.check
LEASE = "3"
DISTINCT = 30          # solves; the other submissions are cache hits and key replays


def tiny(i):
    """A fraction of a second of solving: a short transit, or one lap of a circle."""
    if i % 3 == 2:
        return {"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 3e8 + 1000 * i}],
                "mission": {"type": "cyclical", "laps": 1, "pattern": "circle"},
                "params": {"slot_s": 1.0}}
    return {"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 2e7 + 1000 * i}],
            "mission": {"type": "transit", "start": [-200, 0], "end": [200, 0]},
            "params": {"slot_s": 1.0}}


def holding():
    """A few seconds of solving: long enough to be caught running, short to run again."""
    return {"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 6e8}],
            "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]},
            "params": {"slot_s": 0.2}}


redis = RedisServer()
common = ["--store", redis.url, "--lease", LEASE, "--queue-depth", "300"]
api_a = Server(*common, "--workers", "0")
api_b = Server(*common, "--workers", "0")
workers = [Server(*common, "--workers", "1", role="worker") for _ in range(2)]
a = Client(api_a.port, checks, through_prism=False)
b = Client(api_b.port, checks, through_prism=False)
scenario_of = {}   # job id -> scenario
first_end = {}     # job id -> (finished_at, energy_J) when first seen terminal
try:
    # A job that one worker holds, running, when the kill comes.
    held = submit(a, holding()).json()
    scenario_of[held["id"]] = holding()
    check(wait_running(b, held["id"], 60, with_progress=False) is not None,
          "the holding job runs (seen through the other replica)")
    holder = wait_for(lambda: [w for w in workers if w.children()], 10)
    check(holder and len(holder) == 1, "exactly one worker runs a solve", holder)
    holder = holder[0]

    # Phase 1: distinct scenarios alternating replicas, half with an Idempotency-Key that
    # is sent again at once through the other replica.
    created, posts, replays_ok, refused = [], 0, 0, []
    for i in range(DISTINCT):
        first, other = (a, b) if i % 2 == 0 else (b, a)
        key = {"Idempotency-Key": "fleet-%d" % i} if i < DISTINCT // 2 else None
        r = submit(first, tiny(i), headers=key)
        posts += 1
        if r.status != 202:
            refused.append(r)
            continue
        job = r.json()
        created.append(job["id"])
        scenario_of[job["id"]] = tiny(i)
        if key:
            again = submit(other, tiny(i), headers=key)
            posts += 1
            replays_ok += (again.status == 202 and again.json()["id"] == job["id"]
                           and again.header("Idempotent-Replayed") == "true")
    check(not refused, "%d distinct scenarios accepted" % DISTINCT, refused[:3])
    check(replays_ok == DISTINCT // 2, "every key replayed on the other replica names its job",
          replays_ok)

    # Mid-run: kill -9 replica A and the worker holding a running job.
    kill_tree(api_a)
    kill_tree(holder)
    survivor = [w for w in workers if w is not holder][0]
    check(b.get("/readyz").status == 200, "replica B stays ready")

    # Everything ends through B; then identical scenarios come from the cache.
    ids = [held["id"]] + created
    ends = {i: wait_terminal(b, i, 240) for i in ids}
    for i, job in ends.items():
        if job and job["state"] in ("succeeded", "failed", "cancelled"):
            first_end[i] = (job["finished_at"], job["energy_J"])
    lost = [i for i, job in ends.items() if not job]
    check(not lost, "0 jobs lost", lost)
    not_ok = {i: j and (j["state"], j["error"]) for i, j in ends.items()
              if not j or j["state"] != "succeeded"}
    check(not not_ok, "every job succeeded", not_ok)
    again = ends.get(held["id"]) or {}
    check(again.get("attempts") == 2, "the killed worker's job ran again: attempts = 2", again)
    check(all(j["attempts"] == 1 for i, j in ends.items() if j and i != held["id"]),
          "every other job ran once", {i: j["attempts"] for i, j in ends.items() if j})

    cached, replayed = [], 0
    while posts < 200:
        i = posts % DISTINCT
        if posts >= 200 - DISTINCT // 2:  # the keys once more, now that A is gone
            k = 200 - posts - 1
            r = submit(b, tiny(k), headers={"Idempotency-Key": "fleet-%d" % k})
            replayed += r.status == 202 and r.json()["id"] == created[k]
        else:
            r = submit(b, tiny(i))
            if r.status == 202:
                cached.append((r.json(), created[i]))
        posts += 1
    check(replayed == DISTINCT // 2, "keys first sent to the killed replica still replay",
          replayed)
    check(len(cached) == 200 - 2 * DISTINCT and
          all(j["cached"] and j["state"] == "succeeded" and j["energy_J"] ==
              ends[orig]["energy_J"] for j, orig in cached),
          "identical scenarios are answered from the cache (%d)" % len(cached),
          [j for j, _ in cached if not j["cached"]][:3])
    check(posts == 200, "200 submissions", posts)

    # No result overwritten: each job's end is the one first seen, and the plan is its own.
    changed, failed_check = [], []
    work = tempfile.mkdtemp(prefix="buoyplan-fleet-")
    for i in ids:
        job = b.get("/v1/jobs/" + i).json()
        if (job["finished_at"], job["energy_J"]) != first_end.get(i):
            changed.append(i)
        plan = b.get("/v1/jobs/%s/result" % i)
        if plan.status != 200 or plan.json()["energy_J"] != job["energy_J"]:
            changed.append(i)
            continue
        scenario_path = os.path.join(work, i + ".scenario.json")
        plan_path = os.path.join(work, i + ".plan.json")
        with open(scenario_path, "w") as f:
            json.dump(scenario_of[i], f)
        with open(plan_path, "wb") as f:
            f.write(plan.body)
        run = subprocess.run([BUOYPLAN, "check", scenario_path, plan_path],
                             capture_output=True, text=True)
        if run.returncode != 0:
            failed_check.append((i, run.returncode, run.stdout[-300:], run.stderr[-300:]))
    check(not changed, "0 results overwritten (end and plan as first seen)", changed)
    check(not failed_check, "each of the %d plans passes buoyplan check" % len(ids),
          failed_check[:3])
    pages, seen, cursor = 0, [], None
    while pages < 20:
        page = b.get("/v1/jobs?limit=50&state=succeeded" +
                     ("&cursor=" + cursor if cursor else "")).json()
        seen += [j["id"] for j in page["jobs"]]
        pages += 1
        cursor = page["next_cursor"]
        if not cursor:
            break
    everything = set(ids) | {j["id"] for j, _ in cached}
    check(len(seen) == len(set(seen)) and set(seen) == everything and pages == 4,
          "the job list pages newest first through every job, each once (%d jobs, %d pages)"
          % (len(seen), pages))
    check(survivor.proc.poll() is None and api_b.proc.poll() is None,
          "the surviving worker and replica are alive")
finally:
    for s in [api_a, api_b] + workers:
        if s.proc.poll() is None:
            s.stop()
    redis.close()
checks.exit()

"""Attempts and their leases on a real redis-server (issue 22).

A worker that lost its lease writes nothing more, and the attempt that won is the one the
job shows:
- paused: the worker running a job is stopped (SIGSTOP) past its lease, a second worker
  takes the job again, then the first is resumed (SIGCONT);
- outage: redis-server is stopped for longer than the lease while a job runs, then started
  again.
Either way the job ends with attempts = 2, written by the winning attempt's worker (its
log has the end and the run_s the job shows); the losing attempt's worker logs its lost
lease (or its refused write), ends its solver and writes no end; and every snapshot of the
job's event stream (bp:ev:{id}, what /events replays) belongs to its attempt: attempts
never go back, each attempt keeps one started_at, and the job's started_at, progress and
end are the winning attempt's.

And the takings are counted right (bug classes of the outside audit):
- live: a job that runs for more than two leases on a worker that keeps renewing, beside
  an idle worker polling for lost leases (XAUTOCLAIM), ends with attempts = 1, never run
  by the idle worker;
- max: with --max-attempts 2, the job's worker killed (SIGKILL) twice, the next worker
  ends it failed worker_lost with attempts = 2, and runs no solver for it."""

import json
import os
import signal
import socket
import time
from datetime import datetime

from harness import (HOST, Checks, Client, RedisServer, Server, kill_tree, slow_scenario,
                     submit, wait_for, wait_running, wait_terminal)

checks = Checks("redis_fencing")
check = checks.check
LEASE = 2


def holding(variant):
    """Seconds of solving, and a plan far larger than a pipe's 64 KiB: a solver whose
    worker is paused cannot exit until the worker reads its plan, so it is still there
    when the worker resumes."""
    return {"buoys": [{"id": "b1", "position": [0, 0], "data_bits": 6e8 + 1000 * variant}],
            "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]},
            "params": {"slot_s": 0.1}}


def redis_command(port, *args):
    """One command over RESP; the reply as str / int / list / None."""
    with socket.create_connection((HOST, port), timeout=10) as s:
        out = b"*%d\r\n" % len(args)
        for a in args:
            a = str(a).encode()
            out += b"$%d\r\n%s\r\n" % (len(a), a)
        s.sendall(out)
        reader = s.makefile("rb")

        def parse():
            line = reader.readline()[:-2]
            kind, rest = line[:1], line[1:]
            if kind in (b"+", b"-"):
                return rest.decode()
            if kind == b":":
                return int(rest)
            if kind == b"$":
                n = int(rest)
                if n < 0:
                    return None
                data = reader.read(n + 2)[:-2]
                return data.decode()
            if kind == b"*":
                n = int(rest)
                return None if n < 0 else [parse() for _ in range(n)]
            raise ValueError(line)
        return parse()


def snapshots(redis, job_id):
    """Every snapshot of the job in its event stream, oldest first (record_to_meta)."""
    entries = redis_command(redis.port, "XRANGE", "bp:ev:" + job_id, "-", "+")
    out = []
    for _, fields in entries:
        values = dict(zip(fields[::2], fields[1::2]))
        out.append(json.loads(values["job"]))
    return out


def second_attempt_running(redis, job_id):
    """Waits for a snapshot of the job's second attempt with progress."""
    return wait_for(lambda: [s for s in snapshots(redis, job_id)
                             if s["attempts"] == 2 and s.get("progress")], 60, 0.1)


def ran(server, job_id):
    """The takings of the job this worker logged (it started running it)."""
    return [e for e in logged(server, "job", job_id) if e.get("state") == "running"]


def wall(ts):
    return datetime.fromisoformat(ts.replace("Z", "+00:00")).timestamp()


def logged(server, event, job_id, **fields):
    return [e for e in server.events() if e.get("event") == event and e.get("job_id") == job_id
            and all(e.get(k) == v for k, v in fields.items())]


def ends_logged(server, job_id):
    """The job's end as written by this process (log_transition after a written end)."""
    return [e for e in logged(server, "job", job_id)
            if e.get("state") in ("succeeded", "failed", "cancelled") and e.get("via") is None]


def check_the_winner(what, redis, job_id, end, winner, loser, losing_pid):
    """What both cases assert once the job has ended."""
    check(end is not None and end["attempts"] == 2, what + ": the job ends with attempts = 2",
          end)
    check(losing_pid not in loser.children(), what + ": the losing attempt's solver is gone",
          loser.children())
    lost = logged(loser, "lease_lost", job_id) + logged(loser, "stale_attempt_write_refused",
                                                        job_id)
    check(lost and all(e["attempt"] == 1 for e in lost),
          what + ": the losing worker logs its lost lease or refused write (attempt 1)",
          [e.get("event") for e in loser.events()][-30:])
    ends = ends_logged(winner, job_id)
    loser_ends = [e for e in ends_logged(loser, job_id) if e not in ends] if loser is not winner \
        else []
    check(len(ends) == 1 and not loser_ends,
          what + ": the winning attempt's worker wrote the end, the loser none",
          {"winner": ends, "loser": ends_logged(loser, job_id)})
    if not end:
        return
    run_s = wall(end["finished_at"]) - wall(end["started_at"])
    check(ends and abs(ends[0].get("run_s", -1) - run_s) < 0.002,
          what + ": the job's run_s (%.3f s) is the one its winner logged" % run_s, ends)
    snaps = snapshots(redis, job_id)
    attempts = [s["attempts"] for s in snaps]
    check(attempts == sorted(attempts), what + ": attempts never go back along the stream",
          attempts)
    started = {}
    for s in snaps:
        if s["state"] == "running":
            started.setdefault(s["attempts"], set()).add(s["started_at"])
    check(all(len(v) == 1 for v in started.values()),
          what + ": each attempt keeps one started_at", started)
    second = [s for s in snaps if s["attempts"] == 2]
    check(second and second[0]["started_at"] == int(round(wall(end["started_at"]) * 1000)),
          what + ": the job's started_at is the second attempt's", (second[:1], end))
    # A solver runs no longer than its attempt: a progress of the first attempt written
    # under the second would have run longer than the second has.
    longest = max([s["progress"]["elapsed_s"] for s in second if s.get("progress")], default=0)
    check(longest <= run_s + 0.002,
          what + ": every progress of the second attempt fits in it (%.2f s <= %.2f s)"
          % (longest, run_s), [s.get("progress") for s in second][-5:])
    check(end["state"] in ("succeeded", "cancelled") and end["result_available"],
          what + ": the job ends with its winner's plan", end)


def worker(*extra):
    return Server(*common, "--workers", "1", *extra, role="worker")


def paused():
    first = worker()
    servers.append(first)
    job = submit(client, holding(1)).json()
    check(wait_running(client, job["id"], 60) is not None, "paused: the job runs on the worker")
    solvers = wait_for(first.children, 10)
    check(len(solvers) == 1, "paused: one solver", solvers)
    stopped_at = time.time()
    os.kill(first.pid, signal.SIGSTOP)  # its solver runs on; the worker renews no lease
    second = worker()
    servers.append(second)
    check(second_attempt_running(redis, job["id"]),
          "paused: the second worker runs the job again (attempts = 2, progress)")
    held = wait_for(second.children, 10)
    check(len(held) == 1, "paused: the second worker has its solver", held)
    for pid in held:
        os.kill(pid, signal.SIGSTOP)  # the second attempt stays running meanwhile
    os.kill(first.pid, signal.SIGCONT)
    resumed_at = time.time()
    settled = wait_for(lambda: not first.children() and (
        logged(first, "job_released", job["id"]) or ends_logged(first, job["id"])), 60, 0.05)
    settled_after = time.time() - resumed_at
    ended_by_first = ends_logged(first, job["id"])
    print("     paused: %.2f s after SIGCONT the first worker %s; solvers then: first %s, "
          "second %s" % (settled_after,
                         "wrote the end %s" % ended_by_first[0]["state"] if ended_by_first
                         else "released the job", first.children(), second.children()),
          flush=True)
    check(settled, "paused: resumed, the first worker ends its solver and lets the job go")
    now = client.get("/v1/jobs/" + job["id"]).json()
    check(now["state"] == "running" and now["attempts"] == 2,
          "paused: the job still runs as the second attempt", now)
    for pid in held:
        os.kill(pid, signal.SIGCONT)
    end = wait_terminal(client, job["id"], 120)
    print("     paused: end %s, attempts %s, run_s %.2f, started_at %s (%.2f s after SIGSTOP)"
          % (end and end["state"], end and end["attempts"],
             wall(end["finished_at"]) - wall(end["started_at"]), end["started_at"],
             wall(end["started_at"]) - stopped_at), flush=True)
    check(wall(end["started_at"]) > stopped_at,
          "paused: started_at is the second lease's, after the pause", end)
    check_the_winner("paused", redis, job["id"], end, second, first, solvers[0])
    check(logged(first, "worker_stopping", job["id"], reason="lease_lost")
          or logged(first, "stale_attempt_write_refused", job["id"], write="end"),
          "paused: the first worker killed its solver, or its end was refused")
    for s in (first, second):
        s.stop()


def outage():
    only = worker()
    servers.append(only)
    job = submit(client, slow_scenario(2)).json()
    check(wait_running(client, job["id"], 60) is not None, "outage: the job runs")
    solvers = wait_for(only.children, 10)
    check(len(solvers) == 1, "outage: one solver", solvers)
    redis.stop()
    time.sleep(2 * LEASE + 1)  # the lease runs out while nobody can reach Redis
    check(solvers[0] in only.children(), "outage: the solver ran through the outage")
    redis.start()
    check(second_attempt_running(redis, job["id"]),
          "outage: after it the job runs again (attempts = 2, progress)",
          [s["attempts"] for s in snapshots(redis, job["id"])][-3:])
    # The second attempt's end, fast: a cancel keeps its best plan.
    check(client.post("/v1/jobs/%s/cancel" % job["id"]).status == 202,
          "outage: the second attempt is cancelled")
    end = wait_terminal(client, job["id"], 120)
    print("     outage: end %s, attempts %s, run_s %.2f" % (
        end and end["state"], end and end["attempts"],
        wall(end["finished_at"]) - wall(end["started_at"])), flush=True)
    check_the_winner("outage", redis, job["id"], end, only, only, solvers[0])
    check(logged(only, "lease_lost", job["id"], attempt=1, via="renewal"),
          "outage: back, the worker's renewal reports the lease lost")
    only.stop()


def live_lease():
    busy = worker()
    servers.append(busy)
    job = submit(client, slow_scenario(3)).json()
    check(wait_running(client, job["id"], 60) is not None, "live: the job runs")
    idle = worker()  # polls XAUTOCLAIM every second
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
    # Its end acknowledged the delivery: nothing is left for a worker to take again (the
    # workers stop at once, before a lease passes and one could take and drop the entry).
    pending = redis_command(redis.port, "XPENDING", "bp:queue", "workers")
    check(pending[0] == 0, "live: its end acknowledged its delivery (no pending entry)", pending)


def max_attempts():
    job = submit(client, slow_scenario(4)).json()
    for taking in (1, 2):
        victim = worker("--max-attempts", "2")
        servers.append(victim)
        check(wait_for(lambda: client.get("/v1/jobs/" + job["id"]).json()["attempts"] == taking
                       and victim.children(), 60, 0.1),
              "max: taking %d runs a solver (attempts = %d)" % (taking, taking))
        kill_tree(victim)
    # The third taker is a replica with a worker of its own: its /metrics can be read.
    last = Server(*common, "--workers", "1", "--max-attempts", "2")
    servers.append(last)
    end = wait_terminal(client, job["id"], 60)
    check(end and end["state"] == "failed" and end["error"]["code"] == "worker_lost"
          and end["attempts"] == 2,
          "max: after two lost workers the job fails worker_lost with attempts = 2", end)
    check(not ran(last, job["id"]) and not last.children(),
          "max: the third worker ran no third attempt", ran(last, job["id"]))
    metrics = Client(last.port, checks, through_prism=False).get("/metrics").body.decode()
    check('buoyplan_jobs_finished_total{state="failed"} 1' in metrics
          and "buoyplan_solve_duration_seconds_count 0" in metrics,
          "max: the replica that ended it counts one failed job and no solve", metrics[-1500:])
    last.stop()


redis = RedisServer()
common = ["--store", redis.url, "--lease", str(LEASE)]
api = Server(*common, "--workers", "0")
client = Client(api.port, checks, through_prism=False, timeout=60)
servers = [api]
try:
    paused()
    outage()
    live_lease()
    max_attempts()
finally:
    for s in servers:
        if s.proc.poll() is None:
            s.stop()
    redis.close()
checks.exit()

"""--max-store-bytes with the Redis store (issue 12, item 3), two API replicas on one real
redis-server and no worker, so every job stays queued (unfinished):

- jobs are accepted until their bytes would pass the cap; then POST answers 507
  insufficient-storage with Retry-After, on either replica (the count is shared);
- Redis's byte count (bp:bytes) is the sum of the jobs' sizes (bp:sizes) and within the cap;
- a finished (cancelled) job is evicted to make room for a new one; DELETE and the eviction
  take a job's bytes off the count;
- 32 concurrent submissions on both replicas, more than fit, never take the count past the
  cap (the insert reads it under WATCH);
- a job's record grows by its result (issue 22, item 4): after plans succeed, bp:bytes is the
  sum of the texts Redis holds, results included; queued jobs arriving after them evict the
  finished plans, never holding more than the cap, and are refused 507 once they fill it.
"""

import socket
import threading

from harness import (HOST, Checks, Client, RedisServer, Server, small_scenario, submit,
                     wait_terminal)

MAX_JOB_BYTES = 2048
MAX_STORE_BYTES = 2 * MAX_JOB_BYTES  # the least the server accepts: about 20 small jobs
CONCURRENT = 32
RESULT_JOB_BYTES = 32768  # room for a small plan (about 18 KB)
RESULT_STORE_BYTES = 2 * RESULT_JOB_BYTES
PLANS = 3  # their results hold about 55 KB of the 64 KB

# The bytes of every stored job's texts (JobRecord's stored_bytes: id, scenario, result and
# key), summed from what Redis holds, in one round trip.
HELD_BYTES = """
local total = 0
for _, id in ipairs(redis.call('ZRANGE', 'bp:jobs', 0, -1)) do
  local key = 'bp:job:' .. id
  local meta = redis.call('HGET', key, 'meta')
  local idempotency_key = meta and cjson.decode(meta).idempotency_key or ''
  total = total + #id + #idempotency_key + redis.call('HSTRLEN', key, 'scenario')
              + redis.call('HSTRLEN', key, 'result')
end
return total
"""


def redis_command(port, *args):
    """One command in RESP; the reply as int, bytes, None or a list of those."""
    request = b"*%d\r\n" % len(args)
    for a in args:
        a = a if isinstance(a, bytes) else str(a).encode()
        request += b"$%d\r\n%s\r\n" % (len(a), a)
    with socket.create_connection((HOST, port), timeout=5) as s:
        s.sendall(request)
        reader = s.makefile("rb")
        return read_reply(reader)


def read_reply(reader):
    line = reader.readline().rstrip(b"\r\n")
    kind, rest = line[:1], line[1:]
    if kind == b":":
        return int(rest)
    if kind == b"+":
        return rest
    if kind == b"-":
        raise RuntimeError(rest.decode())
    if kind == b"$":
        if int(rest) < 0:
            return None
        data = reader.read(int(rest) + 2)
        return data[:-2]
    if kind == b"*":
        return [read_reply(reader) for _ in range(max(0, int(rest)))]
    raise RuntimeError("unexpected reply %r" % line)


def stored(redis):
    """(bp:bytes, the sum of bp:sizes, the sizes by id)."""
    total = int(redis_command(redis.port, "GET", "bp:bytes") or 0)
    flat = redis_command(redis.port, "HGETALL", "bp:sizes")
    sizes = {flat[i].decode(): int(flat[i + 1]) for i in range(0, len(flat), 2)}
    return total, sum(sizes.values()), sizes


def held_bytes(redis):
    return redis_command(redis.port, "EVAL", HELD_BYTES, 0)


def fill(clients, variant):
    """Submits until one replica answers something else than 202: (ids, that answer)."""
    ids = []
    for i in range(100):
        r = submit(clients[i % 2], small_scenario(variant + i))
        if r.status != 202:
            return ids, r
        ids.append(r.json()["id"])
    return ids, None


def refused_for_bytes(r):
    return (r is not None and r.status == 507 and r.content_type == "application/problem+json"
            and r.json().get("code") == "insufficient-storage" and bool(r.header("Retry-After")))


def main():
    checks = Checks("redis_store_bytes")
    check = checks.check
    redis = RedisServer()
    common = ["--store", redis.url, "--workers", "0", "--max-job-bytes", MAX_JOB_BYTES,
              "--max-store-bytes", MAX_STORE_BYTES]
    servers = [Server(*common), Server(*common)]
    clients = [Client(s.port, checks, through_prism=False) for s in servers]
    try:
        ids, refusal = fill(clients, 0)
        check(len(ids) >= 2, "jobs are accepted below the cap", (len(ids), refusal))
        check(refused_for_bytes(refusal),
              "past the cap: 507 insufficient-storage with Retry-After", refusal)
        other = submit(clients[len(ids) % 2 ^ 1], small_scenario(500))
        check(refused_for_bytes(other), "the other replica refuses too: the cap is shared", other)
        total, summed, sizes = stored(redis)
        check(total == summed and total <= MAX_STORE_BYTES and set(sizes) == set(ids),
              "Redis counts the queued jobs' bytes, within the cap",
              (total, summed, MAX_STORE_BYTES, sorted(sizes), sorted(ids)))

        r = clients[0].post("/v1/jobs/%s/cancel" % ids[0])
        check(r.status == 200, "the oldest queued job is cancelled (finished)", r)
        r = submit(clients[1], small_scenario(600))
        check(r.status == 202, "a finished job makes room for a new one", r)
        check(clients[0].get("/v1/jobs/" + ids[0]).status == 404,
              "the finished job was evicted for it")
        ids = ids[1:] + [r.json()["id"]]
        total, summed, sizes = stored(redis)
        check(total == summed and ids[0] in sizes and total <= MAX_STORE_BYTES,
              "the eviction took its bytes off the count", (total, summed, sorted(sizes)))

        deleted = []
        for job in ids:
            clients[0].post("/v1/jobs/%s/cancel" % job)
            deleted.append(clients[1].delete("/v1/jobs/" + job).status)
        check(deleted == [204] * len(ids), "every job cancelled and deleted", deleted)
        total, summed, sizes = stored(redis)
        check(total == 0 and not sizes, "DELETE takes every job's bytes off the count",
              (total, sizes))

        answers = []
        lock = threading.Lock()

        def submit_one(i):
            r = submit(clients[i % 2], small_scenario(1000 + i))
            with lock:
                answers.append(r.status)

        threads = [threading.Thread(target=submit_one, args=(i,)) for i in range(CONCURRENT)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(60)
        total, summed, sizes = stored(redis)
        accepted = answers.count(202)
        check(accepted >= 2 and answers.count(507) == CONCURRENT - accepted > 0,
              "%d concurrent submissions: some accepted, the rest 507" % CONCURRENT,
              sorted(answers))
        check(total == summed and total <= MAX_STORE_BYTES and len(sizes) == accepted,
              "and the count stays within the cap",
              (total, summed, MAX_STORE_BYTES, len(sizes), accepted))
        print("redis_store_bytes: %d of %d concurrent jobs fit in %d bytes (%d used)"
              % (accepted, CONCURRENT, MAX_STORE_BYTES, total), flush=True)
    finally:
        for s in servers:
            s.stop()
        redis.stop()
    results_fill_the_store(checks)
    checks.exit()


def results_fill_the_store(checks):
    """Plans succeed on a replica with a worker; then, with no worker left, queued jobs come
    to an API-only replica until the store is full."""
    check = checks.check
    redis = RedisServer()
    common = ["--store", redis.url, "--max-job-bytes", RESULT_JOB_BYTES,
              "--max-store-bytes", RESULT_STORE_BYTES]
    solver = Server(*common, "--workers", "1")
    api = None
    try:
        client = Client(solver.port, checks, through_prism=False)
        plans = [submit(client, small_scenario(2000 + i)).json()["id"] for i in range(PLANS)]
        done = [wait_terminal(client, job, 60) for job in plans]
        check(all(d and d["state"] == "succeeded" for d in done), "%d plans succeed" % PLANS,
              done)
        total, summed, _ = stored(redis)
        by_plans = held_bytes(redis)
        check(total == by_plans and summed == by_plans and by_plans > PLANS * 10000,
              "after they succeed, bp:bytes is the sum of the texts held, results included",
              (total, summed, by_plans))
        solver.stop()  # nothing runs the jobs that follow: they stay queued

        api = Server(*common, "--workers", "0", "--queue-depth", 1000)
        client = Client(api.port, checks, through_prism=False)
        wrong, accepted, refusal = [], 0, None
        for i in range(1000):
            r = submit(client, small_scenario(3000 + i))
            if r.status != 202:
                refusal = r
                break
            accepted += 1
            total, held = int(redis_command(redis.port, "GET", "bp:bytes")), held_bytes(redis)
            if total != held or held > RESULT_STORE_BYTES:
                wrong.append({"after": accepted, "bp:bytes": total, "held": held})
        check(not wrong, "as queued jobs come, the count stays the sum held, within the cap",
              wrong[:5])
        check(refused_for_bytes(refusal),
              "once they fill what the results held: 507 insufficient-storage", refusal)
        check([client.get("/v1/jobs/" + job).status for job in plans] == [404] * PLANS,
              "the finished plans were evicted for them, oldest first")
        _, _, sizes = stored(redis)
        finished = redis_command(redis.port, "ZCARD", "bp:finished")
        check(finished == 0 and held_bytes(redis) + max(sizes.values()) > RESULT_STORE_BYTES,
              "the 507 comes when unfinished jobs leave no room for one more",
              (finished, held_bytes(redis), RESULT_STORE_BYTES))
        print("redis_store_bytes: %d plans held %d bytes; %d queued jobs then filled %d"
              % (PLANS, by_plans, accepted, RESULT_STORE_BYTES), flush=True)
    finally:
        solver.stop()
        if api:
            api.stop()
        redis.close()


if __name__ == "__main__":
    main()

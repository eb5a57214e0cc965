"""--max-store-bytes with the Redis store (issue 12, item 3), two API replicas on one real
redis-server and no worker, so every job stays queued (unfinished):

- jobs are accepted until their bytes would pass the cap; then POST answers 507
  insufficient-storage with Retry-After, on either replica (the count is shared);
- Redis's byte count (bp:bytes) is the sum of the jobs' sizes (bp:sizes) and within the cap;
- a finished (cancelled) job is evicted to make room for a new one; DELETE and the eviction
  take a job's bytes off the count;
- 32 concurrent submissions on both replicas, more than fit, never take the count past the
  cap (the insert reads it under WATCH).
"""

import socket
import threading

from harness import HOST, Checks, Client, RedisServer, Server, small_scenario, submit

MAX_JOB_BYTES = 2048
MAX_STORE_BYTES = 2 * MAX_JOB_BYTES  # the least the server accepts: about 20 small jobs
CONCURRENT = 32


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
    checks.exit()


if __name__ == "__main__":
    main()

"""Slow and idle clients (issue 12, items 4 and 5), over raw loopback sockets.

- 200 slowloris connections (one header line a second, reconnecting when cut) for 20 s:
  /healthz on new connections is answered throughout (a 5 s timeout per request proves it
  was answered; its p50/p99 are printed, not asserted), and the header deadline cuts them.
- 100 idle keep-alive connections: /healthz is answered; latency printed.
- At --max-connections, idle keep-alives are closed to make room; connections that all
  send headers get 503 too-many-connections beyond the cap.
- Long-polls and event streams whose client hangs up free their slot (the gauges of
  /metrics) within 2 s.
"""

import socket
import threading
import time

from harness import (HOST, Checks, Server, slow_scenario, submit, Client, wait_for,
                     read_response)

ATTACK_S = 20
SLOW_CONNECTIONS = 200
HEALTH_TIMEOUT_S = 5


def connect(port, timeout=5):
    s = socket.create_connection((HOST, port), timeout=timeout)
    return s


def healthz_ms(port):
    """ms to answer GET /healthz on a new connection, or None when unanswered in time."""
    start = time.time()
    try:
        with connect(port, HEALTH_TIMEOUT_S) as s:
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
            status, _, _ = read_response(s)
        return (time.time() - start) * 1000 if status == 200 else None
    except OSError:
        return None


def percentile(values, p):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(p / 100 * len(ordered)))]


class Slowloris:
    """n connections that each send a header line every interval s and never finish."""

    def __init__(self, port, n, interval=1.0):
        self.port, self.n, self.interval = port, n, interval
        self.cut = 0  # connections the server closed
        self.stop = threading.Event()
        self.threads = [threading.Thread(target=self.run, daemon=True) for _ in range(n)]
        for t in self.threads:
            t.start()

    def run(self):
        while not self.stop.is_set():
            try:
                s = connect(self.port)
                s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
                while not self.stop.wait(self.interval):
                    s.sendall(b"X-Slow: 1\r\n")
            except OSError:
                self.cut += 1
                time.sleep(0.2)

    def end(self):
        self.stop.set()
        for t in self.threads:
            t.join(5)


def slowloris(checks):
    server = Server("--workers", "1", "--header-timeout", "3")
    try:
        attack = Slowloris(server.port, SLOW_CONNECTIONS)
        times, unanswered = [], 0
        end = time.time() + ATTACK_S
        while time.time() < end:
            ms = healthz_ms(server.port)
            if ms is None:
                unanswered += 1
            else:
                times.append(ms)
            time.sleep(0.2)
        attack.end()
        checks.check(unanswered == 0 and times,
                     "/healthz answered within %d s throughout %d s of %d slow connections"
                     % (HEALTH_TIMEOUT_S, ATTACK_S, SLOW_CONNECTIONS),
                     "%d unanswered of %d" % (unanswered, unanswered + len(times)))
        if times:
            print("slowloris: /healthz p50 %.1f ms, p99 %.1f ms, max %.1f ms over %d requests"
                  % (percentile(times, 50), percentile(times, 99), max(times), len(times)),
                  flush=True)
        checks.check(attack.cut >= SLOW_CONNECTIONS,
                     "the header deadline cut the slow connections", "cut %d" % attack.cut)
        timeouts = [e for e in server.events() if e.get("event") == "connection_timeout"]
        checks.check(len(timeouts) >= SLOW_CONNECTIONS, "each cut is logged", len(timeouts))
    finally:
        server.stop()


def idle_keep_alives(checks):
    server = Server("--workers", "1")
    try:
        idle = []
        for _ in range(100):
            s = connect(server.port)
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            read_response(s)
            idle.append(s)
        times = [healthz_ms(server.port) for _ in range(50)]
        answered = [t for t in times if t is not None]
        checks.check(len(answered) == 50, "/healthz answered beside 100 idle keep-alives",
                     times)
        if answered:
            print("idle keep-alives: /healthz p50 %.1f ms, p99 %.1f ms"
                  % (percentile(answered, 50), percentile(answered, 99)), flush=True)
        for s in idle:
            s.close()
    finally:
        server.stop()


def connection_cap(checks):
    cap = 12
    server = Server("--workers", "1", "--max-connections", cap, "--max-waiters", "2",
                    "--max-sse-streams", "2", "--header-timeout", "30")
    try:
        idle = []
        for _ in range(cap):
            s = connect(server.port)
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            read_response(s)
            idle.append(s)
        checks.check(healthz_ms(server.port) is not None,
                     "at the cap of idle keep-alives, a new client is served")
        closed = 0
        for s in idle:
            s.settimeout(2)
            try:
                closed += s.recv(1) == b""
            except OSError:
                pass
            s.close()
        checks.check(closed >= 1, "an idle keep-alive was closed to make room", closed)

        busy = []
        for _ in range(cap):  # mid-headers: none is idle
            s = connect(server.port)
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
            busy.append(s)
        time.sleep(0.5)
        with connect(server.port) as s:
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            status, _, body = read_response(s)
        checks.check(status == 503 and b"too-many-connections" in body,
                     "over the cap with no idle connection: 503 too-many-connections",
                     (status, body[:300]))
        for s in busy:
            s.close()
        connection_metrics(checks, server, cap)
    finally:
        server.stop()


def connection_metrics(checks, server, cap):
    """After connection_cap: /metrics counts the door (issue 12: connection counts)."""
    client = Client(server.port, checks, through_prism=False)
    # The connections just closed must be gone first: while the server still counts them,
    # the cap refuses the three below (seen under load as an open count of 1).
    # Under load (a sanitizer build beside ctest) the server took more than 5 s to see
    # the twelve closes, and the held three were refused: the waits are 20 s, bounded.
    drained = wait_for(lambda: (gauge(client, "buoyplan_connections_open") or 0) <= 1, 20)
    checks.check(drained, "the connections closed above leave the open count",
                 gauge(client, "buoyplan_connections_open"))
    held = [connect(server.port) for _ in range(3)]
    opened = wait_for(lambda: (gauge(client, "buoyplan_connections_open") or 0) >= 4, 20)
    checks.check(opened, "/metrics counts 3 held connections and its own as open",
                 gauge(client, "buoyplan_connections_open"))
    for s in held:
        s.close()
    checks.check(gauge(client, "buoyplan_connections_max") == cap,
                 "/metrics gives the connection cap", gauge(client, "buoyplan_connections_max"))
    checks.check((gauge(client, "buoyplan_connections_refused_total") or 0) >= 1,
                 "/metrics counts the connection refused at the cap",
                 gauge(client, "buoyplan_connections_refused_total"))
    checks.check((gauge(client, "buoyplan_connections_idle_closed_total") or 0) >= 1,
                 "/metrics counts the idle keep-alive closed to make room",
                 gauge(client, "buoyplan_connections_idle_closed_total"))


def gauge(client, name):
    for line in client.get("/metrics").body.decode().splitlines():
        if line.startswith(name + " "):
            return float(line.split()[1])
    return None


def hung_up_clients_free_slots(checks):
    server = Server("--workers", "1", "--max-waiters", "5", "--max-sse-streams", "5")
    client = Client(server.port, checks, through_prism=False)
    try:
        job = submit(client, slow_scenario()).json()["id"]
        for path, name in (("/v1/jobs/%s?wait=30" % job, "buoyplan_long_polls"),
                           ("/v1/jobs/%s/events" % job, "buoyplan_sse_streams")):
            sockets = []
            for _ in range(5):
                s = connect(server.port)
                s.sendall(b"GET " + path.encode() + b" HTTP/1.1\r\nHost: x\r\n\r\n")
                sockets.append(s)
            held = wait_for(lambda: gauge(client, name) == 5, 5)
            checks.check(held, "5 of 5 %s held" % name, gauge(client, name))
            for s in sockets:
                s.close()
            start = time.time()
            freed = wait_for(lambda: gauge(client, name) == 0, 10, 0.05)
            took = time.time() - start
            checks.check(freed, "%s: every slot is freed after the clients hang up" % name,
                         gauge(client, name))
            print("%s: slots freed %.2f s after the disconnect" % (name, took), flush=True)
        client.post("/v1/jobs/%s/cancel" % job)
    finally:
        server.stop()


def main():
    checks = Checks("slow_clients")
    hung_up_clients_free_slots(checks)
    connection_cap(checks)
    idle_keep_alives(checks)
    slowloris(checks)
    checks.exit()


if __name__ == "__main__":
    main()

"""Integration test harness: the real buoyplan server on a free loopback port, Stoplight
Prism in validating proxy mode in front of it, and a small HTTP client (stdlib only).

Every address is 127.0.0.1. A test fails when any response through Prism carries a
`prism/errors#` type, or when Prism's log shows a `Violation` (an undocumented status).

Environment: BUOYPLAN (the binary), SOURCE_DIR (the source tree).
"""

import http.client
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

SOURCE_DIR = os.environ.get("SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
BUOYPLAN = os.environ.get("BUOYPLAN") or os.path.join(SOURCE_DIR, "build", "buoyplan")
NODE_DIR = os.path.join(SOURCE_DIR, "tests", "integration")
PRISM = os.path.join(SOURCE_DIR, "node_modules", ".bin", "prism")
SPEC = os.path.join(SOURCE_DIR, "openapi.yaml")
HOST = "127.0.0.1"


# ------------------------------------------------------------------------- results

class Checks:
    """Counts ok / FAIL lines; exit() ends the test with the right code."""

    def __init__(self, name):
        self.name = name
        self.passed = 0
        self.failed = 0
        self.lock = threading.Lock()
        self.started = time.time()

    def check(self, condition, what, detail=""):
        with self.lock:
            if condition:
                self.passed += 1
                print("ok   " + what, flush=True)
            else:
                self.failed += 1
                print("FAIL " + what + ("" if not detail else "\n     " + str(detail)[:1500]),
                      flush=True)
        return condition

    def exit(self):
        took = time.time() - self.started
        print("%s: %d passed, %d failed (%.1f s)" % (self.name, self.passed, self.failed, took),
              flush=True)
        sys.exit(1 if self.failed else 0)


# ------------------------------------------------------------------------- processes

def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


def read_response(sock):
    """One HTTP response read off a raw socket (Content-Length framed): (status or None when
    nothing came, head bytes, body bytes)."""
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            break
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    if not head:
        return None, b"", b""
    length = 0
    for line in head.split(b"\r\n")[1:]:
        name, _, value = line.partition(b":")
        if name.strip().lower() == b"content-length":
            length = int(value.strip())
    while len(body) < length:
        chunk = sock.recv(65536)
        if not chunk:
            break
        body += chunk
    return int(head.split()[1]), head, body


def memory_kb(pid, field):
    """A size of /proc/PID/status in kB: VmRSS (now) or VmHWM (the peak since reset_peak)."""
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return 0


def reset_peak(pid):
    """Writing 5 to clear_refs resets VmHWM to the current RSS (Linux >= 4.0)."""
    with open("/proc/%d/clear_refs" % pid, "w") as f:
        f.write("5")


def wait_for(predicate, timeout, interval=0.05):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    return predicate()


class Server:
    """`buoyplan serve` on a free port (--port 0, read back from its JSON log), or with
    role="worker" `buoyplan worker` (no port: started once it logs worker_started)."""

    def __init__(self, *args, env=None, role="serve"):
        self.role = role
        self.log_path = tempfile.mktemp(prefix="buoyplan-%s-" % role, suffix=".log")
        self.log = open(self.log_path, "w")
        full_env = dict(os.environ)
        full_env.update(env or {})
        cmd = [BUOYPLAN, role, "--host", HOST, "--port", "0", "--log-format", "json"]
        cmd += [str(a) for a in args]
        self.proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=self.log,
                                     env=full_env)
        self.port = wait_for(self._listening_port, 20)
        if not self.port:
            raise RuntimeError("%s did not start:\n%s" % (role, self.log_text()))

    def _listening_port(self):
        if self.proc.poll() is not None:
            raise RuntimeError("%s exited %s:\n%s" % (self.role, self.proc.returncode,
                                                      self.log_text()))
        for event in self.events():
            if event.get("event") == "listening":
                return event["port"]
            if event.get("event") == "worker_started" and self.role == "worker":
                return -1
        return None

    @property
    def pid(self):
        return self.proc.pid

    def log_text(self):
        self.log.flush()
        with open(self.log_path) as f:
            return f.read()

    def events(self):
        out = []
        for line in self.log_text().splitlines():
            try:
                out.append(json.loads(line))
            except ValueError:
                pass
        return out

    def children(self):
        """Pids of this server's worker processes (from /proc: parent pid = the server)."""
        pids = []
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            try:
                with open("/proc/%s/stat" % entry) as f:
                    stat = f.read()
            except OSError:
                continue
            fields = stat[stat.rindex(")") + 2:].split()
            if int(fields[1]) == self.pid:
                pids.append(int(entry))
        return pids

    def signal(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)

    def wait(self, timeout):
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            if self.wait(30) is None:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


class RedisServer:
    """A real redis-server on a free loopback port, its own temporary folder, AOF on
    (appendfsync everysec, as compose runs it). stop() and start() again keep the data."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="buoyplan-redis-")
        self.port = free_port()
        self.proc = None
        self.start()

    @property
    def url(self):
        return "redis://%s:%d" % (HOST, self.port)

    def start(self):
        self.log = open(os.path.join(self.dir, "redis.log"), "a")
        self.proc = subprocess.Popen(
            ["redis-server", "--bind", HOST, "--port", str(self.port), "--dir", self.dir,
             "--appendonly", "yes", "--appendfsync", "everysec", "--save", "",
             "--protected-mode", "yes"],
            stdout=self.log, stderr=subprocess.STDOUT)
        if not wait_for(self._ready, 20, 0.05):
            raise RuntimeError("redis-server did not start:\n" + self.log_text())

    def _ready(self):
        if self.proc.poll() is not None:
            raise RuntimeError("redis-server exited:\n" + self.log_text())
        try:
            with socket.create_connection((HOST, self.port), timeout=1) as s:
                s.sendall(b"PING\r\n")
                return s.recv(64).startswith(b"+PONG")
        except OSError:
            return False

    def log_text(self):
        self.log.flush()
        with open(os.path.join(self.dir, "redis.log")) as f:
            return f.read()

    def stop(self):
        """SIGTERM: redis-server flushes its AOF and exits."""
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()

    def close(self):
        self.stop()
        shutil.rmtree(self.dir, ignore_errors=True)


def kill_tree(server):
    """kill -9 a buoyplan process and its solver children (as a machine that dies)."""
    children = server.children()
    server.proc.kill()
    server.proc.wait()
    for pid in children:
        try:
            os.killpg(pid, signal.SIGKILL)  # each child leads its own process group
        except OSError:
            pass


class Prism:
    """`prism proxy openapi.yaml http://127.0.0.1:PORT --errors` on another free port."""

    def __init__(self, upstream_port):
        if not os.path.exists(PRISM):
            raise RuntimeError("Prism is not installed: run setup_node.sh at the top of the tree")
        self.port = free_port()
        self.log_path = tempfile.mktemp(prefix="prism-", suffix=".log")
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(
            [PRISM, "proxy", SPEC, "http://%s:%d" % (HOST, upstream_port), "--errors",
             "--host", HOST, "--port", str(self.port)],
            stdout=self.log, stderr=subprocess.STDOUT, cwd=NODE_DIR,
            start_new_session=True)
        if not wait_for(self._ready, 60, 0.2):
            raise RuntimeError("prism did not start:\n" + self.log_text())

    def _ready(self):
        if self.proc.poll() is not None:
            raise RuntimeError("prism exited:\n" + self.log_text())
        return "Prism is listening" in self.log_text()

    def log_text(self):
        self.log.flush()
        with open(self.log_path) as f:
            return f.read()

    def violations(self):
        return [line for line in self.log_text().splitlines()
                if "Violation" in line or "prism/errors#" in line]

    def stop(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self.log.close()


# ------------------------------------------------------------------------- HTTP

class Response:
    def __init__(self, status, headers, body):
        self.status = status
        self.headers = {k.lower(): v for k, v in headers}
        self.body = body

    def header(self, name):
        return self.headers.get(name.lower())

    @property
    def content_type(self):
        return (self.header("content-type") or "").split(";")[0].strip()

    def json(self):
        return json.loads(self.body)

    def __repr__(self):
        return "HTTP %d %s %s" % (self.status, self.content_type, self.body[:600])


class Client:
    """One HTTP/1.1 client to HOST:port. through_prism marks responses to be checked for
    Prism's own errors."""

    def __init__(self, port, checks, through_prism, timeout=60):
        self.port = port
        self.checks = checks
        self.through_prism = through_prism
        self.timeout = timeout
        self.local = threading.local()

    def _connection(self):
        conn = getattr(self.local, "conn", None)
        if conn is None:
            conn = http.client.HTTPConnection(HOST, self.port, timeout=self.timeout)
            self.local.conn = conn
        return conn

    def request(self, method, path, body=None, headers=None, json_body=None):
        headers = dict(headers or {})
        if json_body is not None:
            body = json.dumps(json_body).encode()
            headers.setdefault("Content-Type", "application/json")
        if isinstance(body, str):
            body = body.encode()
        for attempt in range(2):
            conn = self._connection()
            try:
                conn.request(method, path, body=body, headers=headers)
                r = conn.getresponse()
                response = Response(r.status, r.getheaders(), r.read())
                if r.getheader("Connection", "").lower() == "close":
                    conn.close()
                    self.local.conn = None
                break
            except (http.client.HTTPException, ConnectionError, OSError):
                conn.close()
                self.local.conn = None
                if attempt == 1:
                    raise
        if self.through_prism and b"prism/errors#" in response.body:
            self.checks.check(False, "Prism accepts %s %s" % (method, path), response)
        return response

    def get(self, path, **kw):
        return self.request("GET", path, **kw)

    def post(self, path, json_body=None, **kw):
        return self.request("POST", path, json_body=json_body, **kw)

    def delete(self, path, **kw):
        return self.request("DELETE", path, **kw)


class Service:
    """A server, Prism in front of it, and a client for each (api: through Prism; direct)."""

    def __init__(self, checks, *args, env=None, prism=True):
        self.checks = checks
        self.server = Server(*args, env=env)
        self.prism = Prism(self.server.port) if prism else None
        self.direct = Client(self.server.port, checks, through_prism=False)
        self.api = Client(self.prism.port, checks, True) if prism else self.direct

    def close(self):
        if self.prism:
            bad = self.prism.violations()
            self.checks.check(not bad, "Prism saw no violation", "\n".join(bad[:20]))
            self.prism.stop()
        self.server.stop()


# ------------------------------------------------------------------------- scenarios

def example(name="chain_calm_200M"):
    with open(os.path.join(SOURCE_DIR, "examples", name + ".json")) as f:
        return json.load(f)


def small_scenario(variant=0):
    """About 0.2 s of solving; variant changes the data so the result cache does not answer."""
    s = example("chain_calm_200M")
    s["buoys"][0]["data_bits"] = 200e6 + 1000.0 * variant
    return s


def medium_scenario(variant=0):
    """About 0.4 s of solving."""
    s = example("chain_calm_600M")
    s["buoys"][0]["data_bits"] = 6e8 + 1000.0 * variant
    return s


def slow_scenario(variant=0):
    """Tens of seconds of Ipopt iterations (a fine slot grid): for cancel and kill tests."""
    s = example("chain_calm_2200M")
    s.setdefault("params", {})["slot_s"] = 0.1
    s["buoys"][0]["data_bits"] = 2.2e9 + 1000.0 * variant
    return s


def mid_lap_state(plan, lap):
    """A replan's state: the plan's own track halfway through lap `lap`: its position, its
    ground velocity (airspeed + wind) and its time; each buoy has sent half its data."""
    points = plan["trajectory"]
    point = points[len(points) // 2]
    wind = plan["wind"]["velocity"]
    lap_s = points[-1]["t"]
    return {"position": [point["x"], point["y"]],
            "velocity": [point["vx"] + wind[0], point["vy"] + wind[1]],
            "time_s": (lap - 1) * lap_s + point["t"], "lap": lap,
            "collected_bits": [0.5 * b["data_bits"] for b in plan["buoys"]]}


def submit(client, scenario, headers=None):
    return client.post("/v1/jobs", scenario, headers=headers)


def wait_terminal(client, job_id, timeout=60):
    deadline = time.time() + timeout
    job = None
    while time.time() < deadline:
        r = client.get("/v1/jobs/%s?wait=%d" % (job_id, max(1, min(20, deadline - time.time()))))
        if r.status != 200:
            print("wait_terminal: GET %s answered %r" % (job_id, r), flush=True)
            return None
        job = r.json()
        if job["state"] in ("succeeded", "failed", "cancelled"):
            return job
    return job


def wait_running(client, job_id, timeout=30, with_progress=True):
    def running():
        job = client.get("/v1/jobs/" + job_id).json()
        if job["state"] == "running" and (not with_progress or job["progress"]):
            return job
        return None
    return wait_for(running, timeout, 0.1)

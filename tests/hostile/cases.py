"""The case table of the hostile-input suite (run.py): one request per case, each with the
answer issue 12 (or the existing contract) requires. A case is a name, a class, a sender
(one request: HTTP through http.client, raw bytes on a socket, or a slow or vanishing
client) and an expectation (status, problem code, pointers or parameter, extra checks).

Classes: admission (resources the scenario's geometry would take), evaluate-shapes,
caps (string lengths, stored bytes), slow-clients, disconnects, auth, ids, protocol,
malformed (general bad input beyond tests/integration/test_bad_inputs.py), limits (the
ranges of the parameters, every problem in one answer).
"""

import copy
import hashlib
import http.client
import json
import os
import re
import signal
import socket
import tempfile
import time

import harness

HOST = harness.HOST
CLIENT_TIMEOUT_S = 30


# ------------------------------------------------------------------------- answers

class Answer:
    """What the server did with one request. status 0: it closed without an answer."""

    def __init__(self, status=0, headers=None, body=b"", note=""):
        self.status = status
        self.headers = {k.lower(): v for k, v in (headers or {}).items()}
        self.body = body
        self.note = note  # what the sender saw beside the answer (timings, gauges)

    def header(self, name):
        return self.headers.get(name.lower())

    def json(self):
        try:
            return json.loads(self.body)
        except ValueError:
            return None

    def __repr__(self):
        return "HTTP %d %s %r %s" % (self.status, self.header("content-type"),
                                     self.body[:400], self.note)


def parse_response(data):
    """(status, headers) of the first response head in data, or (0, {})."""
    head, sep, _ = data.partition(b"\r\n\r\n")
    if not sep or not head.startswith(b"HTTP/"):
        return 0, {}, b""
    lines = head.decode("latin-1").split("\r\n")
    headers = {}
    for line in lines[1:]:
        name, _, value = line.partition(":")
        headers[name.strip().lower()] = value.strip()
    return int(lines[0].split(" ")[1]), headers, data[len(head) + 4:]


def read_response(sock, deadline, head_only=False):
    """(bytes of one response, Content-Length framed, read until the deadline; how the
    reading ended: "answered", "closed" by the server, or "timeout")."""
    data = b""
    while time.time() < deadline:
        sock.settimeout(max(0.05, deadline - time.time()))
        try:
            chunk = sock.recv(65536)
        except socket.timeout:
            break
        except ConnectionError:
            return data, "closed"
        if not chunk:
            return data, "closed"
        data += chunk
        status, headers, body = parse_response(data)
        if status and (head_only or len(body) >= int(headers.get("content-length", "0"))):
            return data, "answered"
    return data, "timeout"


def raw_answer(data, ended):
    status, headers, body = parse_response(data)
    if status:
        body = body[:int(headers.get("content-length", len(body)))]
    return Answer(status, headers, body, note=ended)


# ------------------------------------------------------------------------- context

API_KEYS = {"admin": ("admin", "k-admin-5f0c2e"), "alice": ("submit", "k-alice-91ab7d"),
            "bob": ("submit", "k-bob-3c8e44"), "reader": ("read", "k-reader-77d1a0")}


def write_api_keys():
    """The --api-keys file: one key a line, as `NAME ROLE SHA256-HEX-OF-KEY` (the format
    issue 12 asks for: a name, a role, the key stored as a hash)."""
    fd, path = tempfile.mkstemp(prefix="buoyplan-keys-", suffix=".txt")
    with os.fdopen(fd, "w") as f:
        for name, (role, key) in sorted(API_KEYS.items()):
            f.write("%s %s %s\n" % (name, role, hashlib.sha256(key.encode()).hexdigest()))
    return path


class Context:
    """The server under test and what the cases share: request ids, jobs to clean up."""

    def __init__(self, server, auth=False):
        self.server = server
        self.port = server.port
        self.auth = auth
        self.counter = 0
        self.seen_request_ids = set()
        self.jobs_to_clean = []
        self.blocker_id = None
        self.rss_before_kb = 0  # the server's RSS as a case starts (run.py)
        self.stopped_pids = []
        self.alice_job = None

    def bearer(self, name="admin"):
        return {"Authorization": "Bearer " + API_KEYS[name][1]} if self.auth else {}

    # --- plain requests, outside the cases (set-up, clean-up)
    def call(self, method, path, json_body=None, who="admin", timeout=CLIENT_TIMEOUT_S):
        conn = http.client.HTTPConnection(HOST, self.port, timeout=timeout)
        try:
            headers = dict(self.bearer(who))
            body = None
            if json_body is not None:
                body = json.dumps(json_body).encode()
                headers["Content-Type"] = "application/json"
            conn.request(method, path, body=body, headers=headers)
            r = conn.getresponse()
            answer = Answer(r.status, dict(r.getheaders()), r.read())
            self.remember(answer)
            return answer
        finally:
            conn.close()

    def next_request_id(self):
        self.counter += 1
        return "hostile-%d" % self.counter

    def remember(self, answer):
        """Ids of answered requests: a later problem document must carry none of them."""
        doc = answer.json()
        for rid in (answer.header("x-request-id"),
                    doc.get("request_id") if isinstance(doc, dict) else None):
            if rid:
                self.seen_request_ids.add(rid)

    # --- the blocker: the one worker busy with a stopped solve, so that no job runs
    def start_blocker(self):
        r = self.call("POST", "/v1/jobs", harness.slow_scenario(991))
        if r.status != 202:
            raise RuntimeError("the blocker job was refused: %r" % r)
        self.blocker_id = r.json()["id"]
        deadline = time.time() + 60
        while time.time() < deadline and not self.server.children():
            time.sleep(0.05)
        self.stopped_pids = self.server.children()
        if not self.stopped_pids:
            raise RuntimeError("the blocker job started no solver process")
        for pid in self.stopped_pids:
            os.kill(pid, signal.SIGSTOP)

    def release_blocker(self):
        for pid in self.stopped_pids:
            try:
                os.kill(pid, signal.SIGCONT)
            except OSError:
                pass
        self.stopped_pids = []

    def job_created(self, answer):
        body = answer.json()
        if answer.status in (200, 201, 202) and isinstance(body, dict) and "id" in body:
            self.jobs_to_clean.append(body["id"])

    def clean_up(self):
        """Cancels and deletes the jobs a case created: the queue stays empty."""
        for job_id in self.jobs_to_clean:
            try:
                self.call("POST", "/v1/jobs/%s/cancel" % job_id)
                self.call("DELETE", "/v1/jobs/" + job_id)
            except OSError:
                pass
        self.jobs_to_clean = []

    def gauge(self, name):
        for line in self.call("GET", "/metrics").body.decode().splitlines():
            if line.startswith(name + " "):
                return float(line.split()[1])
        return None

    def prepare_auth(self):
        """A job of alice's, for the ownership cases."""
        r = self.call("POST", "/v1/jobs", harness.small_scenario(4242), who="alice")
        if r.status != 202:
            raise RuntimeError("alice could not submit a job: %r" % r)
        self.alice_job = r.json()["id"]


# ------------------------------------------------------------------------- senders

class Http:
    """One request on a fresh connection, with an X-Request-Id of its own."""

    def __init__(self, method, path, body=None, json_body=None, headers=None, who="admin",
                 timeout=CLIENT_TIMEOUT_S):
        self.method, self.path, self.body, self.json_body = method, path, body, json_body
        self.headers, self.who, self.timeout = dict(headers or {}), who, timeout

    def __call__(self, ctx):
        headers = dict(ctx.bearer(self.who)) if self.who else {}
        headers.update(self.headers)
        headers.setdefault("X-Request-Id", ctx.next_request_id())
        body = self.body
        if self.json_body is not None:
            body = json.dumps(self.json_body).encode()
            headers.setdefault("Content-Type", "application/json")
        if isinstance(body, str):
            body = body.encode()
        path = self.path(ctx) if callable(self.path) else self.path
        conn = http.client.HTTPConnection(HOST, ctx.port, timeout=self.timeout)
        try:
            conn.request(self.method, path, body=body, headers=headers)
            r = conn.getresponse()
            answer = Answer(r.status, dict(r.getheaders()), r.read())
        except socket.timeout:
            answer = Answer(0, note="no answer within %d s" % self.timeout)
        finally:
            conn.close()
        if self.method == "POST" and path.startswith("/v1/jobs"):
            ctx.job_created(answer)
        return answer


class Raw:
    """Bytes on a fresh socket (then, with half_close, the write side shut)."""

    def __init__(self, data, half_close=False, timeout=10, head_only=False):
        self.data, self.half_close, self.timeout, self.head_only = (data, half_close, timeout,
                                                                    head_only)

    def __call__(self, ctx):
        data = self.data(ctx) if callable(self.data) else self.data
        with socket.create_connection((HOST, ctx.port), timeout=self.timeout) as s:
            try:
                s.sendall(data)
                if self.half_close:
                    s.shutdown(socket.SHUT_WR)
            except ConnectionError:
                pass  # the server may answer and close before reading everything
            return raw_answer(*read_response(s, time.time() + self.timeout, self.head_only))


class Dribble:
    """A slow client: `head`, then one `piece` every `interval` s for up to `duration` s. The
    server must end the request (answer or close) before the client is done."""

    def __init__(self, head, piece, interval=1.0, duration=20):
        self.head, self.piece, self.interval, self.duration = head, piece, interval, duration

    def __call__(self, ctx):
        start = time.time()
        with socket.create_connection((HOST, ctx.port), timeout=5) as s:
            s.sendall(self.head)
            while time.time() - start < self.duration:
                s.settimeout(self.interval)
                try:
                    data = s.recv(65536)
                    rest, _ = read_response(s, time.time() + 2) if data else (b"", "")
                    answer = raw_answer(data + rest, "")
                    answer.note = "the server ended it after %.1f s" % (time.time() - start)
                    return answer
                except socket.timeout:
                    pass
                except ConnectionError:
                    return Answer(0, note="reset after %.1f s" % (time.time() - start))
                try:
                    s.sendall(self.piece)
                except ConnectionError:
                    return Answer(0, note="reset after %.1f s" % (time.time() - start))
        return Answer(-1, note="the server waited the whole %d s" % self.duration)


def ended_early(answer, ctx):
    """A Dribble the server ended: by an answer (408, 400, 431) or by closing."""
    if answer.status == -1:
        return [answer.note]
    if answer.status not in (0, 400, 408, 413, 431):
        return ["expected the server to close or answer 408/400/431, got %d" % answer.status]
    return []


class WhileHeld:
    """`count` connections held open (idle, or mid-request) while one GET /healthz is sent:
    it must be answered before they are let go."""

    def __init__(self, count, send=b"", timeout=5):
        self.count, self.send, self.timeout = count, send, timeout

    def __call__(self, ctx):
        held = []
        try:
            for _ in range(self.count):
                s = socket.create_connection((HOST, ctx.port), timeout=5)
                if self.send:
                    s.sendall(self.send)
                held.append(s)
            time.sleep(0.3)  # let the server take them up
            return Http("GET", "/healthz", timeout=self.timeout)(ctx)
        finally:
            for s in held:
                s.close()


class Vanish:
    """A long-poll or event stream whose client goes away after `after` s: the gauge that
    counts it must be back to what it was within `bound` s (issue 12: a slot freed within
    2 s of the disconnect)."""

    def __init__(self, path_of, gauge, after=0.5, bound=5):
        self.path_of, self.gauge, self.after, self.bound = path_of, gauge, after, bound

    def __call__(self, ctx):
        before = ctx.gauge(self.gauge)
        s = socket.create_connection((HOST, ctx.port), timeout=5)
        s.sendall(("GET %s HTTP/1.1\r\nHost: x\r\n%s\r\n" % (
            self.path_of(ctx), "".join("%s: %s\r\n" % kv for kv in ctx.bearer().items())))
            .encode())
        time.sleep(self.after)
        during = ctx.gauge(self.gauge)
        s.close()
        gone = time.time()
        now = during
        while time.time() - gone < self.bound:
            now = ctx.gauge(self.gauge)
            if now == before:
                break
            time.sleep(0.1)
        took = time.time() - gone
        status = 200 if during == before + 1 and now == before else 0
        return Answer(status, note="%s: %s before, %s while open, %s %.1f s after the client left"
                      % (self.gauge, before, during, now, took))


class QueuedJob:
    """The path of a fresh job (queued behind the blocker, cleaned up after the case)."""

    def __init__(self, suffix=""):
        self.suffix = suffix

    def __call__(self, ctx):
        r = ctx.call("POST", "/v1/jobs", harness.small_scenario(7000 + ctx.counter))
        ctx.counter += 1
        job_id = r.json()["id"]
        ctx.jobs_to_clean.append(job_id)
        return "/v1/jobs/%s%s" % (job_id, self.suffix)


# ------------------------------------------------------------------------- expectations

class Expect:
    """status (an int, or a tuple of those allowed; 0 = closed without an answer), and for a
    4xx/5xx a problem+json document: its code, every pointer named (a trailing * matches a
    prefix; a tuple, any of its pointers), the parameter named, a request_id of its own."""

    def __init__(self, status, code=None, pointers=(), parameter=None, problem=None,
                 check=None):
        self.status = status if isinstance(status, tuple) else (status,)
        self.code, self.pointers, self.parameter = code, pointers, parameter
        self.problem = problem if problem is not None else all(s >= 400 for s in self.status)
        self.check = check

    def problems(self, answer, ctx):
        out = []
        if answer.status not in self.status:
            out.append("status %d, expected %s" % (answer.status,
                                                   " or ".join(map(str, self.status))))
        elif self.problem and answer.status >= 400:
            out += problem_document(answer, ctx, self)
        if self.check and not out:
            out += self.check(answer, ctx)
        ctx.remember(answer)
        return out


def named(pointers, wanted):
    options = wanted if isinstance(wanted, tuple) else (wanted,)
    for w in options:
        if w.endswith("*") and any(p.startswith(w[:-1]) for p in pointers):
            return True
        if w in pointers:
            return True
    return False


def problem_document(answer, ctx, expect):
    out = []
    if (answer.header("content-type") or "").split(";")[0] != "application/problem+json":
        return ["Content-Type %s, expected application/problem+json"
                % answer.header("content-type")]
    doc = answer.json()
    if not isinstance(doc, dict):
        return ["the problem document is no JSON object"]
    if doc.get("status") != answer.status:
        out.append("document status %s" % doc.get("status"))
    code = doc.get("code")
    if not (isinstance(code, str) and doc.get("type") == "urn:buoyplan:problem:" + code):
        out.append("type %r and code %r do not agree" % (doc.get("type"), code))
    if expect.code and code != expect.code:
        out.append("code %r, expected %r" % (code, expect.code))
    rid = doc.get("request_id")
    if not rid:
        out.append("no request_id")
    elif rid in ctx.seen_request_ids:
        out.append("request_id %s is another request's" % rid)
    elif rid != answer.header("x-request-id"):  # openapi.yaml: "Also in the header"
        out.append("request_id %s, X-Request-Id header %s" % (rid, answer.header("x-request-id")))
    errors = doc.get("errors") or []
    pointers = {e.get("pointer") for e in errors if isinstance(e, dict)}
    for wanted in expect.pointers:
        if not named(pointers, wanted):
            out.append("pointer %s not named (named: %s)" % (wanted, sorted(p for p in pointers
                                                                            if p is not None)))
    if expect.parameter and expect.parameter not in {e.get("parameter") for e in errors
                                                     if isinstance(e, dict)}:
        out.append("parameter %s not named" % expect.parameter)
    return out


def header_check(name, pattern):
    def check(answer, ctx):
        value = answer.header(name) or ""
        return [] if re.match(pattern, value) else ["header %s is %r" % (name, value)]
    return check


def growth_below(mb):
    """The server's peak RSS during the case (run.py resets VmHWM before it) exceeds its RSS
    before by at most mb: issue 12 item 2, the server grows by no more than a few MB."""
    def check(answer, ctx):
        grown = (harness.memory_kb(ctx.server.pid, "VmHWM") - ctx.rss_before_kb) / 1024
        return [] if grown <= mb else ["the server grew by %.1f MB (at most %d)" % (grown, mb)]
    return check


def all_of(*checks):
    def check(answer, ctx):
        return [problem for c in checks for problem in c(answer, ctx)]
    return check


def body_check(predicate, what):
    def check(answer, ctx):
        return [] if predicate(answer.json()) else [what]
    return check


class Case:
    def __init__(self, name, cls, send, expect):
        self.name, self.cls, self.send, self.expect = name, cls, send, expect


# ------------------------------------------------------------------------- documents

def scenario(variant, change=None):
    s = harness.small_scenario(variant)
    if change:
        change(s)
    return s


def buoy(i, x=0.0, y=0.0, bits=1e6, **extra):
    b = {"id": "b%d" % i, "position": [x, y], "data_bits": bits}
    b.update(extra)
    return b


FAR_CYCLICAL = {"buoys": [{"position": [0, 0], "data_bits": 1e9},
                          {"position": [1e6, 0], "data_bits": 1e9}],
                "mission": {"type": "cyclical"}}

# A plan of two slots for small_scenario (one buoy): 200 from /v1/evaluate.
PLAN = {"slot_s": 0.5, "trajectory": [
    {"t": 0, "x": -600, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
    {"t": 0.5, "x": -585, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
    {"t": 1.0, "x": -570, "y": 0, "vx": 30, "vy": 0}],
    "schedule": [[0.5], [0.5]]}


def plan_with(**fields):
    p = copy.deepcopy(PLAN)
    p.update(fields)
    return p


def evaluate_body(plan, scen=None):
    return {"scenario": scen or scenario(0), "plan": plan}


def long_plan(points, buoys):
    """A straight flight of `points` points past `buoys` buoys, each slot shared evenly."""
    slot = 0.5
    trajectory = [{"t": n * slot, "x": -600 + 15.0 * n, "y": 0, "vx": 30, "vy": 0, "ax": 0,
                   "ay": 0} for n in range(points)]
    schedule = [[slot / buoys] * buoys for _ in range(points - 1)]
    return {"slot_s": slot, "trajectory": trajectory, "schedule": schedule}


def many_buoys(count):
    s = scenario(0)
    s["buoys"] = [buoy(i, 10.0 * i, 0) for i in range(count)]
    return s


def raw_post(path, body, extra_headers=b"", content_length=None):
    length = b"%d" % len(body) if content_length is None else content_length
    return (b"POST " + path + b" HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            + extra_headers + b"Content-Length: " + length + b"\r\n\r\n" + body)


SMALL_BODY = json.dumps(harness.small_scenario(0)).encode()


def id_bits(job_id):
    """Bits an id can carry: characters after its first letter times the bits of its
    alphabet (hex 4, base32 5, else 6)."""
    body = job_id[1:] if job_id[:1].isalpha() and len(job_id) > 1 else job_id
    if re.fullmatch(r"[0-9a-f]+", body):
        return 4 * len(body)
    if re.fullmatch(r"[a-z2-7]+", body) or re.fullmatch(r"[A-Z2-7]+", body):
        return 5 * len(body)
    return 6 * len(body)


def unmix(x):
    """The inverse of service/jobs/job_manager.cpp's splitmix64 finaliser of today's ids."""
    mask = (1 << 64) - 1

    def unshift(value, shift):
        result = value
        for _ in range(64 // shift + 1):
            result = value ^ (result >> shift)
        return result & mask
    x = unshift(x, 31)
    x = unshift((x * pow(0x94d049bb133111eb, -1, 1 << 64)) & mask, 27)
    x = unshift((x * pow(0xbf58476d1ce4e5b9, -1, 1 << 64)) & mask, 30)
    return x


def mix(x):
    mask = (1 << 64) - 1
    x = ((x ^ (x >> 30)) * 0xbf58476d1ce4e5b9) & mask
    x = ((x ^ (x >> 27)) * 0x94d049bb133111eb) & mask
    return x ^ (x >> 31)


class AfterPredicted:
    """POST /v1/jobs right after another, whose id predicts this one's under today's
    counter-and-mix generator: the answer carries the id predicted, or not."""

    def __call__(self, ctx):
        first = ctx.call("POST", "/v1/jobs", harness.small_scenario(8100 + ctx.counter))
        ctx.job_created(first)
        answer = Http("POST", "/v1/jobs", json_body=harness.small_scenario(8200 + ctx.counter))(
            ctx)
        previous = first.json()["id"]
        answer.note = "previous id %s" % previous
        if re.fullmatch(r"j[0-9a-f]{16}", previous):
            answer.note += ", predicted %s" % ("j%016x" % mix(unmix(int(previous[1:], 16)) + 1))
        return answer


def not_predicted(answer, ctx):
    predicted = re.search(r"predicted (\S+)", answer.note)
    body = answer.json() or {}
    if predicted and body.get("id") == predicted.group(1):
        return ["the id %s follows from the previous job's id" % body.get("id")]
    return []


# ------------------------------------------------------------------------- the table

def admission_cases():
    c = "admission"
    v422 = "validation-failed"
    geometry = ("/buoys*", "/mission*")
    return [
        Case("admission/cyclical-far-apart", c, Http("POST", "/v1/jobs", json_body=FAR_CYCLICAL),
             Expect(422, v422, [geometry])),
        Case("admission/cyclical-far-apart-laps", c, Http("POST", "/v1/jobs", json_body=dict(
            FAR_CYCLICAL, mission={"type": "cyclical", "laps": 20})),
            Expect(422, v422, [geometry])),
        Case("admission/cyclical-three-far-buoys", c, Http("POST", "/v1/jobs", json_body={
            "buoys": [buoy(0, 0, 0, 5e8), buoy(1, 3e5, 0, 5e8), buoy(2, 0, 3e5, 5e8)],
            "mission": {"type": "cyclical"}}), Expect(422, v422, [geometry])),
        Case("admission/tour-far-apart", c, Http("POST", "/v1/jobs", json_body={
            "buoys": [buoy(0, 5e5, 0, 1e9), buoy(1, -5e5, 0, 1e9)],
            "mission": {"type": "tour", "start": [0, 0], "end": [10, 0]}}),
            Expect(422, v422, [geometry])),
        Case("admission/transit-a-million-metres", c, Http("POST", "/v1/jobs", json_body=scenario(
            1, lambda s: s["mission"].update(start=[-1e6, 0], end=[1e6, 0]))),
            Expect(422, v422, [geometry])),
        # Found by this suite: finite but absurd coordinates pass admission (a lap about the
        # buoy is short), and the solver then works with numbers near overflow.
        Case("admission/positions-near-double-max", c, Http("POST", "/v1/jobs", json_body={
            "buoys": [buoy(0, 1e308, 1e308, 1e6)], "mission": {"type": "cyclical"}}),
            Expect(422, v422, [("/buoys*", "/mission*")])),
        Case("admission/data-bits-1e15", c, Http("POST", "/v1/jobs", json_body=scenario(
            2, lambda s: s["buoys"][0].update(data_bits=1e15))), Expect(422, v422, ["/buoys*"])),
        Case("admission/data-bits-1e308", c, Http("POST", "/v1/jobs", json_body=scenario(
            3, lambda s: s["buoys"][0].update(data_bits=1e308))), Expect(422, v422, ["/buoys*"])),
        Case("admission/buoys-over-limit", c, Http("POST", "/v1/jobs", json_body=many_buoys(101)),
             Expect(422, v422, ["/buoys"])),
        Case("admission/slot-a-microsecond", c, Http("POST", "/v1/jobs", json_body=scenario(
            4, lambda s: s.update(params={"slot_s": 1e-6}))),
            Expect(422, v422, [("/params/slot_s", "/buoys", "/mission*")])),
        Case("admission/duration-1e9", c, Http("POST", "/v1/jobs", json_body=scenario(
            5, lambda s: s["mission"].update(duration_s=1e9))),
            Expect(422, v422, ["/mission/duration_s"])),
        Case("admission/laps-1e9", c, Http("POST", "/v1/jobs", json_body={
            "buoys": [buoy(0, 0, 0, 1e9)], "mission": {"type": "cyclical", "laps": 1000000000}}),
            Expect(422, v422, ["/mission/laps"])),
        Case("admission/max-iterations-int-overflow", c, Http("POST", "/v1/jobs",
             json_body=scenario(6, lambda s: s.update(solver={"max_iterations": 2147483648}))),
            Expect(422, v422, ["/solver/max_iterations"])),
        Case("admission/time-limit-1e308", c, Http("POST", "/v1/jobs", json_body=scenario(
            7, lambda s: s.update(solver={"time_limit_s": 1e308}))),
            Expect(422, v422, ["/solver/time_limit_s"])),
    ]


MIB = 1 << 20
GROWTH_MB = 8  # "a few MB": what one request may add to the server's RSS


def compact(document):
    return json.dumps(document, separators=(",", ":")).encode()


def evaluate_filled(plan, member, item, scen=None):
    """An evaluate body of as near 1 MiB (the default --max-body-bytes) as fits: `member`
    of the plan is an array of copies of `item` (bytes of JSON)."""
    return fill_member(compact(evaluate_body(dict(plan, **{member: []}), scen)), member, item)


def fill_member(head, member, item):
    """head (compact JSON whose `member` is []) with that array filled up to 1 MiB with
    copies of `item`."""
    room = MIB - len(head)
    array = b"[" + b",".join([item] * (room // (len(item) + 1))) + b"]"
    return head.replace(b'"%s":[]' % member.encode(), b'"%s":' % member.encode() + array, 1)


def evaluate_raw(body):
    return Http("POST", "/v1/evaluate", body=body, headers={"Content-Type": "application/json"})


def evaluate_memory_cases(c):
    """The bodies that cost the most parsed: each took the server 16 to 28 MB when it
    parsed evaluate bodies itself."""
    ok = Expect(200, check=growth_below(GROWTH_MB))
    v422 = "validation-failed"
    zeros_row = b"[" + b",".join([b"0"] * 100) + b"]"  # max buoys of run.py's server
    return [
        Case("evaluate/1-MiB-of-empty-objects", c,
             evaluate_raw(evaluate_filled(PLAN, "notes", b"{}")), ok),
        Case("evaluate/1-MiB-of-empty-arrays", c,
             evaluate_raw(evaluate_filled(PLAN, "notes", b"[]")), ok),
        Case("evaluate/1-MiB-of-empty-strings", c,
             evaluate_raw(evaluate_filled(PLAN, "notes", b'""')), ok),
        Case("evaluate/schedule-of-500000-zeros", c,
             evaluate_raw(evaluate_filled(PLAN, "schedule", zeros_row)),
             Expect(422, v422, ["/plan/schedule*"], check=growth_below(GROWTH_MB))),
        Case("evaluate/largest-plan-in-1-MiB", c,
             evaluate_raw(compact(evaluate_body(long_plan(5001, 25), many_buoys(25)))),
             Expect(200, check=all_of(body_check(lambda b: "energy_J" in b, "no energy_J"),
                                      growth_below(GROWTH_MB)))),
    ]


def jobs_filled(member, item):
    """A POST /v1/jobs body of as near 1 MiB as fits: small_scenario with `member` an array
    of copies of `item` (bytes of JSON); member "buoys" replaces its buoys."""
    return fill_member(compact(dict(scenario(0), **{member: []})), member, item)


def jobs_raw(body):
    return Http("POST", "/v1/jobs", body=body, headers={"Content-Type": "application/json"})


def many_keys_body():
    """small_scenario with an object "notes" of as many short keys as fit in 1 MiB."""
    head = compact(dict(scenario(0), notes={}))
    room, pairs, n = MIB - len(head), [], 0
    while room > 16:
        pair = b'"k%d":0' % n
        pairs.append(pair)
        room -= len(pair) + 1
        n += 1
    return head.replace(b'"notes":{}', b'"notes":{' + b",".join(pairs) + b"}", 1)


def jobs_memory_cases():
    """The 1 MiB POST /v1/jobs bodies that cost the most parsed: the server refuses each
    from a streaming pass (service/jobs/admission.cpp, scan_json) before it builds the document.
    Parsed first, 14 000 buoys grew it by 29 MB."""
    c = "admission"
    v422 = "validation-failed"
    small = growth_below(GROWTH_MB)
    buoy_text = compact(buoy(7, 10.0, 0.0))
    deep = b"[" + b",".join([b"[[],[]]"] * 8) + b"]"  # nested arrays of empties
    return [
        Case("admission/fourteen-thousand-buoys", c, Http("POST", "/v1/jobs",
             json_body=many_buoys(14000)), Expect(422, v422, ["/buoys"], check=small)),
        Case("admission/1-MiB-of-buoys", c, jobs_raw(jobs_filled("buoys", buoy_text)),
             Expect(422, v422, ["/buoys"], check=small)),
        Case("admission/1-MiB-of-empty-buoys", c, jobs_raw(jobs_filled("buoys", b"{}")),
             Expect(422, v422, ["/buoys"], check=small)),
        Case("admission/1-MiB-of-empty-objects", c, jobs_raw(jobs_filled("notes", b"{}")),
             Expect(422, v422, ["/notes"], check=small)),
        Case("admission/1-MiB-of-nested-empty-arrays", c, jobs_raw(jobs_filled("notes", deep)),
             Expect(422, v422, ["/notes*"], check=small)),
        Case("admission/1-MiB-of-keys", c, jobs_raw(many_keys_body()),
             Expect(422, v422, ["/notes"], check=small)),
        Case("admission/1-MiB-root-array-of-empty-objects", c,
             jobs_raw(b"[" + b",".join([b"{}"] * (MIB // 3)) + b"]"),
             Expect(422, v422, [""], check=small)),
        Case("admission/1-MiB-of-empty-objects-then-malformed", c,
             jobs_raw(jobs_filled("notes", b"{}")[:-1]),
             Expect(400, "malformed-json", [""], check=small)),
    ]


def evaluate_cases():
    c = "evaluate-shapes"
    v422 = "validation-failed"
    bomb = plan_with(schedule=[[0] * 4000] + [[]] * 3999)
    return evaluate_memory_cases(c) + [
        # 4000 x 4000 doubles (128 MB) if the matrix is allocated before the rows are checked.
        Case("evaluate/schedule-first-row-bomb", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(bomb)), Expect(422, v422, ["/plan/schedule*"])),
        Case("evaluate/schedule-first-row-long", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(schedule=[[0] * 100000, [0]]))),
             Expect(422, v422, ["/plan/schedule*"])),
        Case("evaluate/schedule-rows-without-trajectory", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(schedule=[[0.1]] * 50000))),
             Expect(422, v422, ["/plan/schedule"])),
        Case("evaluate/trajectory-over-max-slots", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(long_plan(5003, 1))), Expect(422, v422, ["/plan/trajectory"])),
        Case("evaluate/trajectory-of-empty-objects", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(trajectory=[{}] * 4000, schedule=[]))),
             Expect(422, v422, ["/plan/trajectory*"])),
        Case("evaluate/schedule-not-an-array", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(schedule={"0": [0.5]}))),
             Expect(422, v422, ["/plan/schedule"])),
        Case("evaluate/schedule-rows-of-strings", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(schedule=[["0.5"], ["0.5"]]))),
             Expect(422, v422, ["/plan/schedule/0/0"])),
        Case("evaluate/point-without-velocity", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(trajectory=[
                 PLAN["trajectory"][0], {"t": 0.5, "x": 0, "y": 0, "ax": 0, "ay": 0},
                 PLAN["trajectory"][2]]))), Expect(422, v422, ["/plan/trajectory/1/vx"])),
        Case("evaluate/slot-negative", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(slot_s=-0.5))), Expect(422, v422, ["/plan/slot_s"])),
        Case("evaluate/laps-zero", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(laps=0))), Expect(422, v422, ["/plan/laps"])),
        Case("evaluate/plan-null", c, Http("POST", "/v1/evaluate",
             json_body={"scenario": scenario(0), "plan": None}), Expect(422, v422, ["/plan"])),
        Case("evaluate/more-columns-than-buoys", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(schedule=[[0.1] * 30] * 2))),
             Expect(422, v422, ["/plan/schedule/0"])),
        Case("evaluate/numbers-near-double-max", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(plan_with(schedule=[[1e308], [1e308]]))), Expect(200)),
        Case("evaluate/largest-plan-allowed", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(long_plan(2001, 20), many_buoys(20))),
             Expect(200, check=body_check(lambda b: "energy_J" in b, "no energy_J"))),
        Case("evaluate/scenario-invalid-and-plan-bomb", c, Http("POST", "/v1/evaluate",
             json_body={"scenario": {"buoys": []}, "plan": bomb}),
             Expect(422, v422, ["/scenario/buoys", "/plan/schedule*"])),
    ]


def caps_cases():
    c = "caps"
    v422 = "validation-failed"

    def with_id(text, variant):
        return scenario(variant, lambda s: s["buoys"][0].update(id=text))
    return [
        Case("caps/buoy-id-64-characters", c, Http("POST", "/v1/jobs",
             json_body=with_id("b" * 64, 10)), Expect(202)),
        Case("caps/buoy-id-65-characters", c, Http("POST", "/v1/jobs",
             json_body=with_id("b" * 65, 11)), Expect(422, v422, ["/buoys/0/id"])),
        Case("caps/buoy-id-900-kB", c, Http("POST", "/v1/jobs",
             json_body=with_id("b" * 900000, 12)), Expect(422, v422, ["/buoys/0/id"])),
        Case("caps/buoy-id-of-escapes", c, Http("POST", "/v1/jobs",
             body=json.dumps(with_id("\u00e9" * 20000, 13), ensure_ascii=True),
             headers={"Content-Type": "application/json"}), Expect(422, v422, ["/buoys/0/id"])),
        Case("caps/ids-in-evaluate-scenario", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(PLAN, with_id("x" * 5000, 14))),
             Expect(422, v422, ["/scenario/buoys/0/id"])),
        Case("caps/mission-type-100-kB", c, Http("POST", "/v1/jobs", json_body=scenario(
            15, lambda s: s["mission"].update(type="t" * 100000))),
            Expect(422, v422, ["/mission/type"])),
        Case("caps/solver-method-100-kB", c, Http("POST", "/v1/jobs", json_body=scenario(
            16, lambda s: s.update(solver={"method": "m" * 100000}))),
            Expect(422, v422, ["/solver/method"])),
        Case("caps/unknown-key-100-kB", c, Http("POST", "/v1/jobs", json_body=scenario(
            17, lambda s: s.update({"k" * 100000: 1}))), Expect(422, v422, [""])),
        Case("caps/stored-scenario-over-max-job-bytes", c, Http("POST", "/v1/jobs",
             json_body=scenario(18, lambda s: s.update(buoys=[
                 buoy(i, 10.0 * i, 0, 1e6 + i, id="buoy-%058d" % i) for i in range(100)]))),
             Expect((413, 422, 507))),
        Case("caps/idempotency-key-10-kB", c, Http("POST", "/v1/jobs", json_body=scenario(19),
             headers={"Idempotency-Key": "k" * 10000}),
             Expect((400, 431), parameter=None)),
        Case("caps/request-id-header-10-kB", c, Http("GET", "/healthz",
             headers={"X-Request-Id": "r" * 10000}), Expect((200, 431), check=header_check(
                 "X-Request-Id", r"^.{1,64}$"))),
        Case("caps/request-id-header-5-kB", c, Http("GET", "/healthz",
             headers={"X-Request-Id": "r" * 5000}), Expect(200, check=header_check(
                 "X-Request-Id", r"^.{1,64}$"))),
    ]


def slow_client_cases():
    c = "slow-clients"
    return [
        Case("slow/header-line-every-second", c, Dribble(
            b"GET /healthz HTTP/1.1\r\nHost: x\r\n", b"X-Slow: 1\r\n", 1.0, 20),
            Expect((0, 400, 408, 431, -1), problem=False, check=ended_early)),
        Case("slow/request-line-a-byte-a-second", c, Dribble(b"G", b"E", 1.0, 20),
             Expect((0, 400, 408, -1), problem=False, check=ended_early)),
        Case("slow/body-a-byte-a-second", c, Dribble(raw_post(
            b"/v1/jobs", b"", content_length=b"%d" % len(SMALL_BODY)), b" ", 1.0, 20),
            Expect((0, 400, 408, -1), problem=False, check=ended_early)),
        Case("slow/idle-connection-closed", c, Raw(b"", timeout=25), Expect(
            0, problem=False, check=lambda a, ctx: [] if a.note == "closed"
            else ["the idle connection was still open after 25 s"])),
        Case("slow/healthz-beside-70-idle-connections", c, WhileHeld(70),
             Expect(200)),
        Case("slow/healthz-beside-70-half-requests", c, WhileHeld(
            70, b"GET /healthz HTTP/1.1\r\nHost: x\r\n"), Expect(200)),
        Case("slow/healthz-beside-20-half-bodies", c, WhileHeld(
            20, raw_post(b"/v1/jobs", b"{", content_length=b"5000")), Expect(200)),
    ]


def disconnect_cases():
    c = "disconnects"
    return [
        Case("disconnect/long-poll-slot-freed", c, Vanish(
            QueuedJob("?wait=30"), "buoyplan_long_polls"), Expect(200, problem=False)),
        Case("disconnect/event-stream-slot-freed", c, Vanish(
            QueuedJob("/events"), "buoyplan_sse_streams"), Expect(200, problem=False)),
        Case("disconnect/half-a-body-then-gone", c, Raw(
            raw_post(b"/v1/jobs", SMALL_BODY[:40], content_length=b"%d" % len(SMALL_BODY)),
            timeout=3), Expect((0, 400), problem=False)),
        Case("disconnect/gone-before-the-answer", c, Raw(
            raw_post(b"/v1/evaluate", json.dumps(evaluate_body(long_plan(2001, 1))).encode()),
            timeout=0.01), Expect((0, 200), problem=False)),
    ]


def id_cases():
    c = "ids"
    return [
        Case("ids/128-random-bits", c, Http("POST", "/v1/jobs", json_body=scenario(30)),
             Expect(202, check=body_check(lambda b: id_bits(b["id"]) >= 128,
                                          "the job id carries fewer than 128 bits"))),
        Case("ids/next-id-not-predictable", c, AfterPredicted(),
             Expect(202, check=not_predicted)),
        Case("ids/unknown-id-of-the-new-length", c, Http("GET", "/v1/jobs/j" + "0" * 32),
             Expect(404, "not-found")),
    ]


def protocol_cases():
    c = "protocol"
    # New answers of issue 12 with no code given there: their codes are not asserted.
    return [
        Case("protocol/content-length-minus-one", c, Raw(raw_post(
            b"/v1/jobs", b"", content_length=b"-1")), Expect(400)),
        Case("protocol/content-length-not-a-number", c, Raw(raw_post(
            b"/v1/jobs", b"", content_length=b"abc")), Expect((400, 411))),
        Case("protocol/content-length-ten-gigabytes", c, Raw(raw_post(
            b"/v1/jobs", b"", content_length=b"10000000000")), Expect(413, "payload-too-large")),
        Case("protocol/two-content-lengths", c, Raw(raw_post(
            b"/v1/evaluate", b"{} ", extra_headers=b"Content-Length: 2\r\n")), Expect(400)),
        Case("protocol/header-of-100-kB", c, Raw(
            b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 100000 + b"\r\n\r\n"),
            Expect(431)),
        Case("protocol/trace", c, Raw(b"TRACE / HTTP/1.1\r\nHost: x\r\n\r\n"),
             Expect((405, 501))),
        Case("protocol/trace-on-a-route", c, Raw(b"TRACE /v1/jobs HTTP/1.1\r\nHost: x\r\n\r\n"),
             Expect((405, 501))),
        Case("protocol/connect", c, Raw(b"CONNECT 127.0.0.1:22 HTTP/1.1\r\nHost: x\r\n\r\n"),
             Expect((400, 405, 501))),
        Case("protocol/truncated-body-half-close", c, Raw(raw_post(
            b"/v1/evaluate", b'{"scen', content_length=b"100"), half_close=True), Expect(400)),
        Case("protocol/url-of-100-kB", c, Raw(
            b"GET /v1/jobs?" + b"a" * 100000 + b" HTTP/1.1\r\nHost: x\r\n\r\n"), Expect(414)),
        Case("protocol/binary-garbage", c, Raw(b"\x00\x01\x02\xff\r\n\r\n"), Expect(400)),
        Case("protocol/http-2-request-line", c, Raw(b"GET /healthz HTTP/2.0\r\nHost: x\r\n\r\n"),
             Expect(400, code="bad-request")),
        Case("protocol/lower-case-method", c, Raw(b"get /healthz HTTP/1.1\r\nHost: x\r\n\r\n"),
             Expect(400, code="bad-request")),
        # httplib refuses these request lines after reading method and version: not 431.
        Case("protocol/four-word-request-line", c, Raw(
            b"GET /healthz HTTP/1.1 extra\r\nHost: x\r\n\r\n"), Expect(400, code="bad-request")),
        Case("protocol/target-with-two-queries", c, Raw(
            b"GET /healthz?a=1?b=2 HTTP/1.1\r\nHost: x\r\n\r\n"), Expect(400, code="bad-request")),
        Case("protocol/http-1.0-without-host", c, Raw(b"GET /healthz HTTP/1.0\r\n\r\n"),
             Expect(200)),
        Case("protocol/header-without-colon", c, Raw(
            b"GET /healthz HTTP/1.1\r\nHost: x\r\nNoColon\r\n\r\n"), Expect((200, 400))),
        Case("protocol/nul-in-a-header", c, Raw(
            b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-A: a\x00b\r\n\r\n"), Expect((200, 400))),
        Case("protocol/a-thousand-headers", c, Raw(
            b"GET /healthz HTTP/1.1\r\nHost: x\r\n"
            + b"".join(b"X-H%d: v\r\n" % i for i in range(1000)) + b"\r\n"),
            Expect((200, 400, 431))),
        Case("protocol/chunked-and-content-length", c, Raw(raw_post(
            b"/v1/jobs", b"0\r\n\r\n", extra_headers=b"Transfer-Encoding: chunked\r\n")),
            Expect((400, 411))),
        Case("protocol/head-on-jobs", c, Raw(b"HEAD /v1/jobs HTTP/1.1\r\nHost: x\r\n\r\n",
                                              head_only=True), Expect(200)),
        Case("protocol/path-traversal", c, Http("GET", "/v1/jobs/../../etc/passwd"),
             Expect(404, "not-found")),
        Case("protocol/percent-encoded-nul", c, Http("GET", "/v1/jobs/%00"),
             Expect(404, "not-found")),
        Case("protocol/expect-100-continue", c, Raw(raw_post(
            b"/v1/evaluate", json.dumps(evaluate_body(PLAN)).encode(),
            extra_headers=b"Expect: 100-continue\r\n")), Expect((100, 200), problem=False)),
        Case("protocol/body-on-a-get", c, Http("GET", "/healthz", body=b"x" * 5000),
             Expect((200, 400))),
    ]


def malformed_cases():
    c = "malformed"
    mj = "malformed-json"
    v422 = "validation-failed"

    def post(body, content_type="application/json", path="/v1/jobs"):
        return Http("POST", path, body=body, headers={"Content-Type": content_type})
    return [
        Case("malformed/empty-body", c, post(b""), Expect(400, mj, [""])),
        Case("malformed/invalid-utf8", c, post(b'{"buoys": [{"id": "\xff\xfe"}]}'),
             Expect(400, mj, [""])),
        Case("malformed/lone-surrogate", c, post(b'{"buoys": [{"id": "\\ud800"}]}'),
             Expect(400, mj, [""])),
        Case("malformed/trailing-garbage", c, post(SMALL_BODY + b" x"), Expect(400, mj, [""])),
        Case("malformed/two-documents", c, post(SMALL_BODY + SMALL_BODY), Expect(400, mj, [""])),
        Case("malformed/nested-65-deep", c, post(b"[" * 65 + b"]" * 65), Expect(400, mj, [""])),
        Case("malformed/brackets-in-strings-not-depth", c, post(
            json.dumps(scenario(40, lambda s: s.update(x="[" * 200))).encode()),
            Expect(422, v422, ["/x"])),
        Case("malformed/top-level-number", c, post(b"42"), Expect(422, v422, [""])),
        Case("malformed/top-level-null", c, post(b"null"), Expect(422, v422, [""])),
        # Last-wins would take a valid scenario from each: the key given again is refused.
        Case("malformed/duplicate-keys", c, post(
            b'{"buoys": [], "buoys": [{"id":"a","position":[0,0],"data_bits":1e8}],'
            b' "mission": {"type": "cyclical"}}'), Expect(422, v422, ["/buoys"])),
        Case("malformed/duplicate-key-nested", c, post(
            b'{"buoys": [{"id":"a","position":[0,0],"data_bits":-1,"data_bits":1e8}],'
            b' "mission": {"type": "cyclical"}}'), Expect(422, v422, ["/buoys/0/data_bits"])),
        Case("malformed/position-three-numbers", c, Http("POST", "/v1/jobs", json_body=scenario(
            41, lambda s: s["buoys"][0].update(position=[0, 0, 0]))),
            Expect(422, v422, ["/buoys/0/position"])),
        Case("malformed/position-of-strings", c, Http("POST", "/v1/jobs", json_body=scenario(
            42, lambda s: s["buoys"][0].update(position=["0", "0"]))),
            Expect(422, v422, ["/buoys/0/position*"])),
        Case("malformed/integer-beyond-64-bits", c, post(json.dumps(scenario(
            43, lambda s: s.pop("solver", None))).encode()[:-1]
            + b', "solver": {"max_iterations": 184467440737095516160}}'),
            Expect((400, 422), pointers=[("", "/solver/max_iterations")])),
        Case("malformed/laps-negative-huge", c, Http("POST", "/v1/jobs", json_body={
            "buoys": [buoy(0, 0, 0, 1e9)], "mission": {"type": "cyclical", "laps": -2147483649}}),
            Expect(422, v422, ["/mission/laps"])),
        Case("malformed/evaluate-body-an-array", c, post(b"[]", path="/v1/evaluate"),
             Expect(422, v422, [""])),
        Case("malformed/charset-utf-16", c, post(SMALL_BODY, "application/json; charset=utf-16"),
             Expect((202, 415))),
        Case("malformed/limit-1e9", c, Http("GET", "/v1/jobs?limit=1000000000"),
             Expect(400, "invalid-parameter", parameter="limit")),
        Case("malformed/cursor-of-4-kB", c, Http("GET", "/v1/jobs?cursor=" + "9" * 4000),
             Expect(400, "invalid-parameter", parameter="cursor")),
        Case("malformed/cursor-negative", c, Http("GET", "/v1/jobs?cursor=-1"),
             Expect(400, "invalid-parameter", parameter="cursor")),
        Case("malformed/wait-1e308-on-unknown-job", c, Http("GET", "/v1/jobs/j0?wait=1e308"),
             Expect((400, 404))),
        Case("malformed/format-of-4-kB", c, Http("GET", QueuedJob("/result?format=" + "f" * 4000)),
             Expect(400, "invalid-parameter", parameter="format")),
        Case("malformed/idempotency-key-non-ascii", c, Http(
            "POST", "/v1/jobs", json_body=scenario(43),
            headers={"Idempotency-Key": "kl\u00e9".encode("utf-8").decode("latin-1")}),
            Expect(400, "invalid-parameter", parameter="Idempotency-Key")),
        Case("malformed/state-filter-of-4-kB", c, Http("GET", "/v1/jobs?state=" + "q" * 4000),
             Expect(400, "invalid-parameter", parameter="state")),
    ]


def message_at(pointer, pattern):
    """The problem's error at pointer says what matches pattern (the range, the relation)."""
    def check(answer, ctx):
        messages = [e.get("message", "") for e in (answer.json() or {}).get("errors", [])
                    if e.get("pointer") == pointer]
        if any(re.search(pattern, m) for m in messages):
            return []
        return ["%s says %r, not /%s/" % (pointer, messages, pattern)]
    return check


def every_problem_listed(answer, ctx):
    """The detail's count of problems is the number of errors listed."""
    doc = answer.json() or {}
    said = re.match(r"(\d+) problems? in the scenario", doc.get("detail", ""))
    if said and int(said.group(1)) == len(doc.get("errors", [])):
        return []
    return ["detail %r, %d errors listed" % (doc.get("detail"), len(doc.get("errors", [])))]


def limits_cases():
    """Issue 21 item 5: absurd parameters are refused with their range, every problem of a
    scenario in one answer; and a malformed body's detail starts with its reason."""
    c = "limits"
    v422 = "validation-failed"

    def with_params(variant, **params):
        return Http("POST", "/v1/jobs", json_body=scenario(
            variant, lambda s: s.update(params=params)))

    def refused(pointer, pattern):
        return Expect(422, v422, [pointer], check=message_at(pointer, pattern))
    a_range = r"in \[0\.5, 100\] m/s\^2"
    return [
        # 1e-300 and 5e-324 killed the solver child (SIGSEGV in MUMPS); 1e-6 failed
        # memory_limit after 12.6 s.
        Case("limits/a-max-1e-300", c, with_params(60, a_max=1e-300),
             refused("/params/a_max", a_range)),
        Case("limits/a-max-5e-324", c, with_params(61, a_max=5e-324),
             refused("/params/a_max", a_range)),
        Case("limits/a-max-1e-6", c, with_params(62, a_max=1e-6),
             refused("/params/a_max", a_range)),
        # An internal error about slot_s, a field not sent.
        Case("limits/v-max-1e308", c, with_params(63, v_max=1e308),
             refused("/params/v_max", r"in \[5, 350\] m/s")),
        # "Succeeded" with 1.96e302 J.
        Case("limits/mass-1e308", c, with_params(64, mass_kg=1e308),
             refused("/params/mass_kg", r"in \[0\.1, 1e\+06\] kg")),
        # Failed no_plan_found.
        Case("limits/altitude-1e308", c, with_params(65, altitude_m=1e308),
             refused("/params/altitude_m", r"in \[1, 20000\] m")),
        Case("limits/wind-from-400-degrees", c, Http("POST", "/v1/jobs", json_body=scenario(
            66, lambda s: s.update(wind={"speed": 5, "from_deg": 400}))),
            refused("/wind/from_deg", r"in \[0, 360\] degrees")),
        Case("limits/wind-from-minus-90-degrees", c, Http("POST", "/v1/jobs", json_body=scenario(
            67, lambda s: s.update(wind={"speed": 5, "from_deg": -90}))),
            refused("/wind/from_deg", r"in \[0, 360\] degrees")),
        # The relation showed only once the ten other problems were fixed.
        Case("limits/relation-beside-ten-ranges", c, with_params(
            68, v_stall=90, v_max=80, altitude_m=0, bandwidth_hz=0, snr_ref_db=1e3, a_max=0,
            A=0, C=0, g=0, mass_kg=0, slot_s=0),
            Expect(422, v422, ["/params/v_stall", "/params/a_max", "/params/slot_s"],
                   check=all_of(message_at("/params/v_stall", r"below v_max \(80 m/s\)"),
                                every_problem_listed))),
        Case("limits/mission-beside-bad-params", c, Http("POST", "/v1/jobs", json_body=scenario(
            69, lambda s: (s.update(params={"a_max": 0}),
                           s["mission"].update(duration_s=-5)))),
            Expect(422, v422, ["/params/a_max", "/mission/duration_s"],
                   check=every_problem_listed)),
        Case("limits/malformed-detail-starts-with-its-reason", c, Http(
            "POST", "/v1/jobs", body=b'{"buoys": [', headers={"Content-Type": "application/json"}),
            Expect(400, "malformed-json", [""], check=lambda a, ctx: [] if (
                a.json() or {}).get("detail", "").startswith("malformed JSON") else [
                "detail %r" % (a.json() or {}).get("detail")])),
    ]


def auth_cases():
    c = "auth"

    def job(suffix=""):
        return lambda ctx: "/v1/jobs/%s%s" % (ctx.alice_job, suffix)
    www = header_check("WWW-Authenticate", r"^Bearer")
    return [
        Case("auth/list-without-key", c, Http("GET", "/v1/jobs", who=None),
             Expect(401, check=www)),
        Case("auth/submit-without-key", c, Http("POST", "/v1/jobs", json_body=scenario(50),
                                                who=None), Expect(401, check=www)),
        Case("auth/evaluate-without-key", c, Http("POST", "/v1/evaluate",
             json_body=evaluate_body(PLAN), who=None), Expect(401, check=www)),
        Case("auth/wrong-key", c, Http("GET", "/v1/jobs", who=None,
             headers={"Authorization": "Bearer k-alice-91ab7e"}), Expect(401, check=www)),
        Case("auth/empty-bearer", c, Http("GET", "/v1/jobs", who=None,
             headers={"Authorization": "Bearer "}), Expect(401, check=www)),
        Case("auth/basic-scheme", c, Http("GET", "/v1/jobs", who=None,
             headers={"Authorization": "Basic YWxpY2U6c2VjcmV0"}), Expect(401, check=www)),
        Case("auth/key-of-10-kB", c, Http("GET", "/v1/jobs", who=None,
             headers={"Authorization": "Bearer " + "k" * 10000}), Expect((401, 431))),
        Case("auth/read-role-submits", c, Http("POST", "/v1/jobs", json_body=scenario(51),
                                               who="reader"), Expect(403)),
        Case("auth/read-role-cancels", c, Http("POST", job("/cancel"), who="reader"),
             Expect(403)),
        Case("auth/read-role-reads-any-job", c, Http("GET", job(), who="reader"), Expect(200)),
        Case("auth/owner-reads-own-job", c, Http("GET", job(), who="alice"), Expect(200)),
        Case("auth/admin-reads-any-job", c, Http("GET", job(), who="admin"), Expect(200)),
        Case("auth/other-client-reads", c, Http("GET", job(), who="bob"),
             Expect(404, "not-found")),
        Case("auth/other-client-result", c, Http("GET", job("/result"), who="bob"),
             Expect(404, "not-found")),
        Case("auth/other-client-cancels", c, Http("POST", job("/cancel"), who="bob"),
             Expect(404, "not-found")),
        Case("auth/other-client-deletes", c, Http("DELETE", job(), who="bob"),
             Expect(404, "not-found")),
        Case("auth/other-client-lists", c, Http("GET", "/v1/jobs", who="bob"), Expect(
            200, check=lambda a, ctx: [] if ctx.alice_job not in a.body.decode()
            else ["bob's list shows alice's job"])),
        Case("auth/healthz-open", c, Http("GET", "/healthz", who=None), Expect(200)),
        Case("auth/readyz-open", c, Http("GET", "/readyz", who=None), Expect(200)),
        Case("auth/metrics-open", c, Http("GET", "/metrics", who=None), Expect(200)),
        Case("auth/openapi-open", c, Http("GET", "/openapi.yaml", who=None), Expect(
            200, check=lambda a, ctx: [] if b"bearer" in a.body.lower()
            else ["the spec declares no bearer scheme"])),
    ]


def all_cases():
    return (admission_cases() + jobs_memory_cases() + evaluate_cases() + caps_cases() + slow_client_cases()
            + disconnect_cases() + id_cases() + protocol_cases() + malformed_cases()
            + limits_cases() + auth_cases())

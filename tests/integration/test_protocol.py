"""HTTP framing the library gets wrong by itself (issue 12, item 8), over raw loopback
sockets: each case sends bytes no HTTP client library would, and checks the status, the
problem code, and that the problem's request_id is this request's own.

Then issue 22's protocol defects: Range answered where it helps (one range, RFC 9110's 206
and 416) and ignored elsewhere, with the server's peak RSS under 100 MB under thousands of
ranges; header values compared byte for byte; HEAD wherever GET is; a query name with CR/LF
in a 303's Location; event ids of their own and 204 for a resume after `done`; SIGHUP."""

import json
import os
import signal
import socket
import time

import harness
from harness import HOST, SOURCE_DIR, Checks, Server

JSON_POST = (b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n")


def exchange(port, data, half_close=False, timeout=10):
    """Sends data, optionally half-closes, returns (status, headers, problem or None)."""
    with socket.create_connection((HOST, port), timeout=timeout) as s:
        s.sendall(data)
        if half_close:
            s.shutdown(socket.SHUT_WR)
        raw = b""
        try:
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                raw += chunk
                head, _, body = raw.partition(b"\r\n\r\n")
                length = [int(l.split(b":")[1]) for l in head.split(b"\r\n")
                          if l.lower().startswith(b"content-length:")]
                if length and len(body) >= length[0]:
                    break
        except (socket.timeout, ConnectionResetError):
            pass
    head, _, body = raw.partition(b"\r\n\r\n")
    if not head:
        return None, {}, None
    lines = head.decode("latin-1").split("\r\n")
    headers = {k.strip().lower(): v.strip() for k, _, v in
               (l.partition(":") for l in lines[1:])}
    try:
        problem = json.loads(body)
    except ValueError:
        problem = None
    return int(lines[0].split()[1]), headers, problem


CASES = [
    ("Content-Length: -1", JSON_POST + b"Content-Length: -1\r\n\r\n{}", False,
     400, "bad-request"),
    ("Content-Length: 1e3", JSON_POST + b"Content-Length: 1e3\r\n\r\n{}", False,
     400, "bad-request"),
    ("two different Content-Length headers",
     JSON_POST + b"Content-Length: 2\r\nContent-Length: 7\r\n\r\n{}", False, 400, "bad-request"),
    ("a 100 KB header", b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 100000 +
     b"\r\n\r\n", False, 431, "headers-too-large"),
    ("TRACE /nowhere", b"TRACE /nowhere HTTP/1.1\r\nHost: x\r\n\r\n", False, 501,
     "not-implemented"),
    ("TRACE /v1/jobs", b"TRACE /v1/jobs HTTP/1.1\r\nHost: x\r\n\r\n", False,
     405, "method-not-allowed"),
    ("PUT /nowhere", b"PUT /nowhere HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n", False,
     501, "not-implemented"),
    ("a truncated body, then a half-close",
     JSON_POST + b"Content-Length: 100\r\n\r\n{\"buoys\"", True, 400, "bad-request"),
    ("a request line that is not HTTP", b"GARBAGE\r\n\r\n", False, 400, "bad-request"),
    ("a 20 KB request line", b"GET /" + b"a" * 20000 + b" HTTP/1.1\r\nHost: x\r\n\r\n", False,
     414, "uri-too-long"),
]


RSS_LIMIT_KB = 100 * 1024


def fetch(port, method, path, headers=None):
    """One request on its own connection (Connection: close), read to the end: (status,
    headers with lower-case names, body)."""
    lines = ["%s %s HTTP/1.1" % (method, path), "Host: x", "Connection: close"]
    lines += ["%s: %s" % kv for kv in (headers or {}).items()]
    with socket.create_connection((HOST, port), timeout=30) as s:
        s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode("latin-1"))
        raw = b""
        while True:
            chunk = s.recv(1 << 20)
            if not chunk:
                break
            raw += chunk
    head, _, body = raw.partition(b"\r\n\r\n")
    status_line, *header_lines = head.decode("latin-1").split("\r\n")
    got = {}
    for line in header_lines:
        name, _, value = line.partition(":")
        got[name.strip().lower()] = value.strip()
    return int(status_line.split()[1]), got, body


def source_file(*parts):
    with open(os.path.join(SOURCE_DIR, *parts), "rb") as f:
        return f.read()


def check_many_ranges(checks, server):
    """Issue 22 item 2: 2 600 ranges on /openapi.yaml made a 216 MB answer and 343-381 MB of
    RSS, 100 on the reference's script 110 MB. Now: the whole file, once, and a peak RSS
    under 100 MB."""
    for path, count, whole in (("/openapi.yaml", 2600, source_file("openapi.yaml")),
                               ("/ui/redoc.standalone.js", 100,
                                source_file("web", "redoc.standalone.js"))):
        harness.reset_peak(server.pid)
        status, headers, body = fetch(server.port, "GET", path,
                                      {"Range": "bytes=" + ",".join(["0-"] * count)})
        peak = harness.memory_kb(server.pid, "VmHWM")
        checks.check(status == 200 and body == whole and "content-range" not in headers
                     and headers.get("accept-ranges") == "bytes",
                     "%d ranges on %s: 200 with the whole %d bytes, once" % (count, path, len(whole)),
                     (status, headers, len(body)))
        checks.check(peak < RSS_LIMIT_KB, "%d ranges on %s: the server's peak RSS %.1f MB < 100 MB"
                     % (count, path, peak / 1024))


def check_one_range(checks, server, path, whole, extra=None):
    """206 for a range inside, a suffix range, and 416 for one past the end."""
    length = len(whole)
    for spec, first, last in (("bytes=10-19", 10, 19), ("bytes=-500", length - 500, length - 1),
                              ("bytes=%d-" % (length - 3), length - 3, length - 1),
                              ("bytes=0-%d" % (length * 2), 0, length - 1)):
        status, headers, body = fetch(server.port, "GET", path, dict(extra or {}, Range=spec))
        checks.check(status == 206 and body == whole[first:last + 1]
                     and headers.get("content-range") == "bytes %d-%d/%d" % (first, last, length)
                     and headers.get("content-length") == str(last + 1 - first)
                     and headers.get("accept-ranges") == "bytes"
                     and "content-encoding" not in headers,
                     "%s Range: %s -> 206, bytes %d-%d/%d" % (path, spec, first, last, length),
                     (status, headers, body[:80]))
    status, headers, body = fetch(server.port, "GET", path, {"Range": "bytes=%d-" % length})
    problem = json.loads(body or b"null")
    checks.check(status == 416 and headers.get("content-range") == "bytes */%d" % length
                 and headers.get("content-type") == "application/problem+json"
                 and problem and problem.get("code") == "range-not-satisfiable",
                 "%s Range past the end -> 416, Content-Range: bytes */%d, a problem" % (path, length),
                 (status, headers, body[:300]))
    for spec in ("bytes=5-2", "items=0-5", "bytes=abc", "bytes=0-1,4-5"):
        status, headers, body = fetch(server.port, "GET", path, {"Range": spec})
        checks.check(status == 200 and body == whole and "content-range" not in headers,
                     "%s Range: %s is ignored: 200, the whole body" % (path, spec),
                     (status, headers, body[:80]))


def check_ranges(checks, server, job_id):
    check_many_ranges(checks, server)
    check_one_range(checks, server, "/openapi.yaml", source_file("openapi.yaml"))
    check_one_range(checks, server, "/ui/redoc.standalone.js",
                    source_file("web", "redoc.standalone.js"), {"Accept-Encoding": "gzip"})
    result = "/v1/jobs/%s/result" % job_id
    _, headers, plan = fetch(server.port, "GET", result)
    check_one_range(checks, server, result, plan)
    _, _, csv = fetch(server.port, "GET", result + ".csv")
    check_one_range(checks, server, result + ".csv", csv, {"Accept-Encoding": "gzip"})
    etag = headers.get("etag")
    status, _, body = fetch(server.port, "GET", result, {"Range": "bytes=0-9", "If-Range": etag})
    checks.check(status == 206 and body == plan[:10], "If-Range with the ETag: 206", status)
    status, _, body = fetch(server.port, "GET", result, {"Range": "bytes=0-9",
                                                         "If-Range": '"0000000000000000"'})
    checks.check(status == 200 and body == plan, "If-Range with another ETag: 200, whole", status)
    # Every JSON route ignores Range: httplib cut them to the range, status 200.
    for path in ("/healthz", "/v1/jobs/" + job_id, "/v1/jobs?limit=5", "/metrics"):
        _, _, whole = fetch(server.port, "GET", path)
        status, headers, body = fetch(server.port, "GET", path, {"Range": "bytes=0-3"})
        checks.check(status == 200 and len(body) > 4 and "content-range" not in headers
                     and (path == "/metrics" or json.loads(body)),
                     "GET %s ignores Range: 200, the whole body" % path, (status, headers, body[:80]))
        status, headers, body = fetch(server.port, "GET", path, {"Range": "bytes=999999-"})
        checks.check(status == 200 and "content-range" not in headers,
                     "GET %s with a Range past any end: 200, not 416" % path, (status, headers))


def check_opaque_headers(checks, server):
    """httplib 0.11.4 percent-decoded header values."""
    status, headers, _ = fetch(server.port, "GET", "/healthz", {"X-Request-Id": "my%2Did"})
    checks.check(status == 200 and headers.get("x-request-id") == "my%2Did",
                 "X-Request-Id: my%2Did comes back byte for byte", headers.get("x-request-id"))
    body = json.dumps(harness.small_scenario(22)).encode()
    ids = []
    for key in ("k%41", "kA"):
        with socket.create_connection((HOST, server.port), timeout=30) as s:
            s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                      b"Content-Type: application/json\r\nIdempotency-Key: " + key.encode() +
                      b"\r\nContent-Length: %d\r\n\r\n" % len(body) + body)
            status, head, answer = harness.read_response(s)
        ids.append(json.loads(answer).get("id") if status == 202 else (status, answer))
    checks.check(ids[0] != ids[1], "Idempotency-Keys k%41 and kA are two keys: two jobs", ids)
    return ids


def check_head(checks, server, job_id):
    """RFC 9110 9.3.2: HEAD wherever GET is (it answered 405), with GET's headers."""
    for path in ("/healthz", "/readyz", "/metrics", "/openapi.yaml", "/v1/jobs",
                 "/v1/jobs/" + job_id, "/v1/jobs/%s/result" % job_id,
                 "/v1/jobs/%s/result.csv" % job_id, "/v1/jobs/%s/events" % job_id, "/",
                 "/docs", "/ui/app.js"):
        got, got_headers, _ = fetch(server.port, "GET", path)
        status, headers, body = fetch(server.port, "HEAD", path)
        same_length = (path.endswith("/events") or path in ("/metrics", "/readyz")
                       or headers.get("content-length") == got_headers.get("content-length"))
        checks.check(status == got and body == b"" and same_length
                     and headers.get("content-type") == got_headers.get("content-type"),
                     "HEAD %s answers as GET (%d), with no body" % (path, got), (status, headers))
    _, headers, _ = fetch(server.port, "HEAD", "/v1/jobs/" + job_id)
    checks.check(headers.get("accept-ranges") == "none",
                 "HEAD of a JSON route says Accept-Ranges: none", headers)
    _, headers, _ = fetch(server.port, "HEAD", "/openapi.yaml")
    checks.check(headers.get("accept-ranges") == "bytes", "HEAD /openapi.yaml: Accept-Ranges: bytes",
                 headers)
    status, headers, _ = fetch(server.port, "HEAD", "/v1/evaluate")
    checks.check(status == 405 and headers.get("allow") == "POST, OPTIONS",
                 "HEAD /v1/evaluate (no GET) is 405, Allow: POST, OPTIONS", (status, headers))
    status, headers, _ = fetch(server.port, "OPTIONS", "/v1/jobs/" + job_id)
    checks.check(headers.get("allow") == "GET, HEAD, DELETE, OPTIONS",
                 "OPTIONS lists HEAD beside GET", headers)


def check_location_of_odd_names(checks, server, job_id):
    """A query name holding CR/LF made a Location httplib refuses to send: a 303 with none."""
    status, headers, _ = fetch(server.port, "GET", "/v1/jobs/%s/result?format=csv&a%%0D%%0Ab=1"
                               % job_id)
    checks.check(status == 303 and headers.get("location") ==
                 "/v1/jobs/%s/result.csv?a%%0D%%0Ab=1" % job_id,
                 "a query name with CR/LF: 303 with the name encoded in Location", headers)


def events(port, job_id, last_event_id=None):
    """(status, [(event, id)]) of a stream, read to its end."""
    status, _, body = fetch(port, "GET", "/v1/jobs/%s/events" % job_id,
                            {"Last-Event-ID": last_event_id} if last_event_id else {})
    out = []
    for line in body.decode().splitlines():  # chunked: the size lines hold no colon-space
        if line.startswith("event: "):
            out.append([line[7:], None])
        elif line.startswith("id: ") and out:
            out[-1][1] = line[4:]
    return status, [tuple(e) for e in out if e[0] != "heartbeat"]


def check_event_ids(checks, server, job_id):
    """The final `state` and `done` shared an id: a resume from it never got `done`, and an
    EventSource reconnected every 2 s forever."""
    status, seen = events(server.port, job_id)
    ids = [i for _, i in seen]
    checks.check(status == 200 and [e for e, _ in seen] == ["state", "done"]
                 and len(set(ids)) == len(ids),
                 "a finished job's stream: state, then done, each with an id of its own", seen)
    final_state, done = ids[0], ids[-1]
    status, resumed = events(server.port, job_id, final_state)
    checks.check(status == 200 and [e for e, _ in resumed] == ["done"] and resumed[0][1] == done,
                 "a resume after the final state delivers done", (status, resumed))
    status, resumed = events(server.port, job_id, done)
    checks.check(status == 204 and resumed == [],
                 "a resume after done is 204: an EventSource stops", (status, resumed))


def check_sighup_without_keys(checks, server):
    """SIGHUP killed serve (its default action)."""
    server.signal(signal.SIGHUP)
    time.sleep(0.5)
    try:
        status = fetch(server.port, "GET", "/healthz")[0]
    except OSError:
        status = None
    checks.check(server.proc.poll() is None and status == 200,
                 "serve without --api-keys survives SIGHUP", server.proc.poll())


def check_issue_22(checks, server):
    r = harness.Client(server.port, checks, through_prism=False)
    job = r.post("/v1/jobs", harness.example("chain_calm_600M")).json()
    finished = harness.wait_terminal(r, job["id"])
    checks.check(finished and finished["state"] == "succeeded", "a job with an origin succeeds")
    check_ranges(checks, server, job["id"])
    check_opaque_headers(checks, server)
    check_head(checks, server, job["id"])
    check_location_of_odd_names(checks, server, job["id"])
    check_event_ids(checks, server, job["id"])
    check_sighup_without_keys(checks, server)


def main():
    checks = Checks("protocol")
    server = Server("--workers", "1")
    try:
        seen_ids = set()
        for what, data, half_close, status, code in CASES:
            got, headers, problem = exchange(server.port, data, half_close)
            checks.check(got == status and problem and problem.get("code") == code,
                         "%s -> %d %s" % (what, status, code), (got, headers, problem))
            request_id = (problem or {}).get("request_id")
            checks.check(request_id and request_id == headers.get("x-request-id") and
                         request_id not in seen_ids,
                         "%s: the problem carries this request's own id" % what,
                         (request_id, headers.get("x-request-id")))
            seen_ids.add(request_id)
        # A good request on the same thread pool before and after: ids never repeat.
        got, headers, _ = exchange(server.port, b"GET /healthz HTTP/1.1\r\nHost: x\r\n"
                                   b"Connection: close\r\n\r\n")
        checks.check(got == 200 and headers.get("x-request-id") not in seen_ids,
                     "a good request after them has an id of its own")
        check_issue_22(checks, server)
    finally:
        server.stop()
    checks.exit()


if __name__ == "__main__":
    main()

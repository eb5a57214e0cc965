"""HTTP framing the library gets wrong by itself (issue 12, item 8), over raw loopback
sockets: each case sends bytes no HTTP client library would, and checks the status, the
problem code, and that the problem's request_id is this request's own."""

import json
import socket

from harness import HOST, Checks, Server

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
    finally:
        server.stop()
    checks.exit()


if __name__ == "__main__":
    main()

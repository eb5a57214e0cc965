"""API keys and job ownership (issue 12, item 6): `buoyplan hash-key` makes the lines of
an --api-keys file; every /v1 request then needs `Authorization: Bearer KEY`. Run against
the memory store and against a real redis-server (ownership is stored with the job), on
127.0.0.1, through Prism (every 401/403/404 must be documented)."""

import json
import os
import signal
import subprocess
import tempfile

from harness import (BUOYPLAN, Checks, RedisServer, Service, small_scenario, wait_for,
                     wait_terminal)

KEYS = {"alice": ("submit", "alice-key-0123456789"), "bob": ("submit", "bob-key-0123456789ab"),
        "reader": ("read", "reader-key-0123456789"), "root": ("admin", "root-key-0123456789ab")}


def hash_key_lines(checks):
    lines = []
    for name, (role, key) in KEYS.items():
        out = subprocess.run([BUOYPLAN, "hash-key", name, role], input=key + "\n",
                             capture_output=True, text=True)
        checks.check(out.returncode == 0 and out.stdout.split()[:2] == [name, role]
                     and key not in out.stdout, "hash-key %s %s prints NAME ROLE HASH" % (name, role),
                     out)
        lines.append(out.stdout.strip())
    generated = subprocess.run([BUOYPLAN, "hash-key", "gen", "read", "--generate"],
                               capture_output=True, text=True)
    checks.check(generated.returncode == 0 and generated.stderr.startswith("key: ")
                 and len(generated.stdout.split()[2]) == 64,
                 "hash-key --generate prints a new key to stderr and its line", generated)
    bad = subprocess.run([BUOYPLAN, "hash-key", "x", "root"], input="short\n",
                         capture_output=True, text=True)
    checks.check(bad.returncode == 2, "hash-key refuses an unknown role (exit 2)", bad)
    return lines


def auth(name):
    return {"Authorization": "Bearer " + KEYS[name][1]}


def run(checks, label, *args):
    keys_file = tempfile.mktemp(prefix="buoyplan-keys-")
    with open(keys_file, "w") as f:
        f.write("# test keys\n" + "\n".join(hash_key_lines(checks)) + "\n")
    service = Service(checks, "--workers", "1", "--api-keys", keys_file, *args)
    api = service.api
    try:
        r = api.get("/v1/jobs")
        checks.check(r.status == 401 and r.json()["code"] == "unauthorized"
                     and r.header("www-authenticate", ).startswith("Bearer"),
                     label + ": no key is 401 with WWW-Authenticate", r)
        r = api.get("/v1/jobs", headers={"Authorization": "Bearer not-a-known-key-123"})
        checks.check(r.status == 401 and "invalid_token" in r.header("www-authenticate"),
                     label + ": an unknown key is 401 invalid_token", r)
        for path in ("/healthz", "/readyz", "/metrics", "/openapi.yaml"):
            checks.check(api.get(path).status == 200, label + ": %s stays open" % path)

        r = api.post("/v1/jobs", small_scenario(7), headers=auth("reader"))
        checks.check(r.status == 403 and r.json()["code"] == "forbidden",
                     label + ": a read key may not submit (403)", r)
        r = api.post("/v1/jobs", small_scenario(7), headers=dict(auth("alice"),
                                                                  **{"Idempotency-Key": "k1"}))
        checks.check(r.status == 202, label + ": alice submits", r)
        job = r.json()["id"]
        checks.check(wait_terminal(api_as(api, "alice"), job)["state"] == "succeeded",
                     label + ": alice's job succeeds")
        for name, status in (("alice", 200), ("reader", 200), ("root", 200), ("bob", 404)):
            for path in ("/v1/jobs/" + job, "/v1/jobs/%s/result" % job,
                         "/v1/jobs/%s/scenario" % job, "/v1/jobs/%s/replans" % job):
                r = api.get(path, headers=auth(name))
                checks.check(r.status == status, label + ": %s GET %s -> %d" % (name, path, status),
                             r)
        r = api.get("/v1/jobs/%s/events" % job, headers=auth("bob"))
        checks.check(r.status == 404, label + ": bob cannot stream alice's job", r)
        r = api.post("/v1/jobs/%s/cancel" % job, headers=auth("bob"))
        checks.check(r.status == 404, label + ": bob cannot cancel alice's job", r)
        r = api.delete("/v1/jobs/" + job, headers=auth("reader"))
        checks.check(r.status == 403, label + ": a read key may not delete (403)", r)

        r = api.post("/v1/jobs", small_scenario(7), headers=dict(auth("bob"),
                                                                  **{"Idempotency-Key": "k1"}))
        checks.check(r.status == 202 and r.json()["id"] != job and
                     r.header("idempotent-replayed") is None,
                     label + ": bob's Idempotency-Key k1 is his own", r)
        bobs = r.json()["id"]
        replay = api.post("/v1/jobs", small_scenario(7),
                          headers=dict(auth("alice"), **{"Idempotency-Key": "k1"}))
        checks.check(replay.json().get("id") == job, label + ": alice's k1 replays her job",
                     replay)

        def listed(name):
            return {j["id"] for j in api.get("/v1/jobs?limit=100", headers=auth(name)).json()["jobs"]}
        checks.check(listed("alice") == {job}, label + ": alice lists only her job")
        checks.check(listed("bob") == {bobs}, label + ": bob lists only his job")
        checks.check({job, bobs} <= listed("reader"), label + ": a read key lists every job")
        r = api.delete("/v1/jobs/" + job, headers=auth("bob"))
        checks.check(r.status == 404, label + ": bob cannot delete alice's job", r)
        wait_terminal(api_as(api, "bob"), bobs)
        r = api.delete("/v1/jobs/" + bobs, headers=auth("root"))
        checks.check(r.status == 204, label + ": an admin deletes any job", r)
        r = api.delete("/v1/jobs/" + job, headers=auth("alice"))
        checks.check(r.status == 204, label + ": alice deletes her own job", r)

        check_revocation(checks, label, service, keys_file)

        log = service.server.log_text()
        requests = [json.loads(l) for l in log.splitlines() if '"request"' in l]
        checks.check(any(e.get("client") == "alice" for e in requests),
                     label + ": request log lines name the key")
        checks.check(not any(k in log for _, k in KEYS.values()), label + ": no key in the log")
    finally:
        service.close()
        os.unlink(keys_file)


def check_revocation(checks, label, service, keys_file):
    """SIGHUP reads --api-keys again: a key taken out of the file is refused at once, and a
    file that does not load keeps the keys in force (SIGHUP used to kill serve)."""
    with open(keys_file) as f:
        lines = f.read().splitlines()

    def reload(text, outcome):
        with open(keys_file, "w") as f:
            f.write(text)
        before = sum(e.get("event") == outcome for e in service.server.events())
        service.server.signal(signal.SIGHUP)
        return wait_for(lambda: sum(e.get("event") == outcome
                                    for e in service.server.events()) > before, 10)

    api = service.direct
    checks.check(api.get("/v1/jobs", headers=auth("bob")).status == 200,
                 label + ": bob's key works before it is revoked")
    reloaded = reload("\n".join(l for l in lines if not l.startswith("bob ")) + "\n",
                      "api_keys_reloaded")
    r = api.get("/v1/jobs", headers=auth("bob"))
    checks.check(reloaded and r.status == 401 and service.server.proc.poll() is None,
                 label + ": after SIGHUP a key removed from the file is refused (401)", r)
    checks.check(api.get("/v1/jobs", headers=auth("alice")).status == 200,
                 label + ": the keys left in the file still work")
    failed = reload("alice admin not-a-hash\n", "api_keys_reload_failed")
    r = api.get("/v1/jobs", headers=auth("alice"))
    checks.check(failed and r.status == 200 and api.get("/v1/jobs", headers=auth("bob")).status
                 == 401, label + ": a file that does not load keeps the keys in force", r)
    reload("\n".join(lines) + "\n", "api_keys_reloaded")
    checks.check(api.get("/v1/jobs", headers=auth("bob")).status == 200,
                 label + ": a key put back works again")


class api_as:
    """The client with one key's Authorization on every request (for harness helpers)."""

    def __init__(self, client, name):
        self.client, self.name = client, name

    def get(self, path, **kw):
        return self.client.get(path, headers=auth(self.name), **kw)


def main():
    checks = Checks("api_keys")
    run(checks, "memory")
    redis = RedisServer()
    try:
        run(checks, "redis", "--store", redis.url)
    finally:
        redis.close()
    checks.exit()


if __name__ == "__main__":
    main()

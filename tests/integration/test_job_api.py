"""What the dispatcher page reads of a job beyond its state (issue 27): its name
(POST /v1/jobs?name=), the scenario it ran (GET /v1/jobs/{id}/scenario) and its replans, kept
in the store (GET /v1/jobs/{id}/replans). On the memory store through Prism (every answer
checked against the spec), then on a real redis-server with two API replicas: each written on
one replica and read on the other, and --max-replans-kept 2 dropping the oldest."""

import json
from datetime import datetime
from urllib.parse import quote

from harness import (Checks, Client, RedisServer, Server, Service, example, mid_lap_state,
                     small_scenario, submit, wait_terminal)

checks = Checks("job_api")
check = checks.check
NAME = "North buoys \u00e9 \U0001f6e9"  # 2- and 4-byte UTF-8


def named(path, name):
    return path + "?name=" + quote(name.encode())


def check_names(label, a, b, direct):
    r = a.post(named("/v1/jobs", NAME), small_scenario(70))
    check(r.status == 202 and r.json()["name"] == NAME, label + ": the 202 names the job", r)
    job = r.json()["id"]
    wait_terminal(b, job)
    check(b.get("/v1/jobs/" + job).json()["name"] == NAME, label + ": GET names it (replica B)")
    listed = [j for j in b.get("/v1/jobs?limit=100").json()["jobs"] if j["id"] == job]
    check(listed and listed[0]["name"] == NAME, label + ": the list names it", listed)
    unnamed = submit(a, small_scenario(71)).json()
    check(unnamed["name"] is None, label + ": a job submitted without a name has none", unnamed)

    # The name is no part of the scenario: the cache answers it under another name.
    r = a.post(named("/v1/jobs", "again"), small_scenario(70))
    check(r.status == 202 and r.json()["cached"] and r.json()["name"] == "again",
          label + ": the same scenario named otherwise is a cache hit with its own name", r)

    key = {"Idempotency-Key": "named-%s" % label}
    first = a.post(named("/v1/jobs", "keyed"), small_scenario(72), headers=key).json()
    replay = b.post(named("/v1/jobs", "keyed"), small_scenario(72), headers=key)
    check(replay.status == 202 and replay.json()["id"] == first["id"]
          and replay.json()["name"] == "keyed",
          label + ": an Idempotency-Key replay returns the original job, name included", replay)
    other = b.post(named("/v1/jobs", "renamed"), small_scenario(72), headers=key)
    check(other.status == 422 and other.json()["code"] == "idempotency-key-reused",
          label + ": the same key with another name is 422", other)

    # Around Prism: the spec refuses an empty name itself.
    for bad in ("", "x" * 101, "tab\there", "\x7f"):
        r = direct.post(named("/v1/jobs", bad), small_scenario(73))
        check(r.status == 400 and r.json()["code"] == "invalid-parameter"
              and r.json()["errors"][0].get("parameter") == "name",
              label + ": the name %r is 400 naming the parameter name" % bad[:12], r)
    r = direct.post("/v1/jobs?name=%FF", small_scenario(73))
    check(r.status == 400 and r.json()["errors"][0].get("parameter") == "name",
          label + ": a name that is not UTF-8 is 400 naming name", r)


def check_scenario(label, a, b):
    sent = small_scenario(74)
    job = submit(a, sent).json()["id"]
    wait_terminal(a, job)
    r = b.get("/v1/jobs/%s/scenario" % job)
    check(r.status == 200 and r.content_type.startswith("application/json"),
          label + ": GET /scenario answers JSON (replica B)", r)
    ran = r.json() if r.status == 200 else {}
    check(ran.get("buoys") == sent["buoys"] and ran.get("mission") == sent["mission"]
          and "solver" in ran, label + ": it is the sent scenario, canonical", ran)
    again = a.post("/v1/jobs", ran).json()
    check(again["cached"], label + ": resubmitted, it is the scenario the cache knows", again)
    r = b.get("/v1/jobs/j-no-such-job/scenario")
    check(r.status == 404 and r.json()["code"] == "not-found", label + ": no such job: 404", r)


def replan_request(plan, lap):
    return {"state": mid_lap_state(plan, lap), "wind": {"velocity": [0.5, 0.5]}}


def check_replans(label, a, b, kept):
    job = submit(a, example("cyclical_6G_calm_M6_eight")).json()["id"]
    check(wait_terminal(a, job, 120)["state"] == "succeeded", label + ": the cyclical job succeeds")
    plan = a.get("/v1/jobs/%s/result" % job).json()
    r = b.get("/v1/jobs/%s/replans" % job)
    check(r.status == 200 and r.json() == {"replans": []}, label + ": no replan yet: none", r)

    requests = [replan_request(plan, lap) for lap in (2, 3, 4)]
    answers = []
    for i, (client, suffix) in enumerate(((a, ""), (b, ".qgc-plan"), (a, ""))):
        r = client.post("/v1/jobs/%s/replan%s" % (job, suffix), requests[i])
        check(r.status == 200, label + ": replan %d%s answers 200" % (i, suffix), r)
        answers.append(r.json() if suffix == "" and r.status == 200 else None)
    bad = dict(requests[0], state=dict(requests[0]["state"], collected_bits=[1.0, 2.0]))
    check(a.post("/v1/jobs/%s/replan" % job, bad).status == 422, label + ": a bad replan: 422")

    r = b.get("/v1/jobs/%s/replans" % job)
    got = r.json().get("replans", []) if r.status == 200 else []
    expected = list(range(3))[-kept:]
    check([x["index"] for x in got] == expected,
          label + ": the kept replans are %s, oldest first (the 422 is none)" % expected, got)
    for x in got:
        i = x["index"]
        check(x["request"] == requests[i], label + ": replan %d keeps its request" % i, x)
        check(x["plan"].get("replan", {}).get("lap") == requests[i]["state"]["lap"]
              and (answers[i] is None or x["plan"] == answers[i]),
              label + ": replan %d keeps its answer's plan (JSON, whatever the format)" % i)
    stamps = [datetime.fromisoformat(x["received_at"].replace("Z", "+00:00")) for x in got]
    check(stamps == sorted(stamps), label + ": received_at in order", stamps)

    check(b.delete("/v1/jobs/" + job).status == 204, label + ": the job is deleted")
    for path in ("/replans", "/scenario"):
        r = a.get("/v1/jobs/%s%s" % (job, path))
        check(r.status == 404, label + ": a deleted job's %s: 404" % path, r)


svc = Service(checks, "--workers", "1")
try:
    check_names("memory", svc.api, svc.api, svc.direct)
    check_scenario("memory", svc.api, svc.api)
    check_replans("memory", svc.api, svc.api, kept=3)
finally:
    svc.close()

redis = RedisServer()
common = ["--store", redis.url, "--max-replans-kept", "2"]
replica_a = Server(*common, "--workers", "1")
replica_b = Server(*common, "--workers", "0")
try:
    a = Client(replica_a.port, checks, through_prism=False)
    b = Client(replica_b.port, checks, through_prism=False)
    check_names("redis", a, b, a)
    check_scenario("redis", a, b)
    check_replans("redis", a, b, kept=2)
finally:
    replica_a.stop()
    replica_b.stop()
    redis.close()
checks.exit()

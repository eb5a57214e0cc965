"""A job's whole life through Prism: submit, poll, long-poll, SSE, result in every format,
list, cache, Idempotency-Key, cancel, delete, evaluate; and the operations endpoints. Then,
on servers of their own: the cache under non-default limits, and a result's TTL counted
from the job's end, on the memory store and on a real redis-server."""

import json
import os
import threading
import time
import xml.dom.minidom
from datetime import datetime

import harness
from harness import (Checks, Client, RedisServer, Server, Service, small_scenario, slow_scenario,
                     submit, wait_running, wait_terminal)

checks = Checks("lifecycle")
check = checks.check
svc = Service(checks, "--workers", "2", "--cors-origins", "http://dashboard.test")
api, direct = svc.api, svc.direct


def renderer_exists(name):
    return os.path.exists(os.path.join(harness.SOURCE_DIR, "api", name + ".h"))


def seconds_of(stamp):
    return datetime.fromisoformat(stamp.replace("Z", "+00:00")).timestamp()


def cache_under_server_limits():
    """The cache is keyed by the canonical scenario, which makes the server's time and grid
    limits explicit: the body's own hash names the same scenario only under default limits.
    Both repeats below are cache hits; a cache keyed by the body's hash misses one of them
    (the first when only the lookup uses it, the second when the key is stored by it too)."""
    time_limit, max_slots = 30.0, 5000
    server = Server("--workers", "1", "--job-time-limit", time_limit, "--max-slots", max_slots)
    client = Client(server.port, checks, through_prism=False)
    try:
        first = wait_terminal(client, submit(client, small_scenario(40)).json()["id"], 60)
        check(first and first["state"] == "succeeded" and not first["cached"],
              "under --job-time-limit 30 --max-slots 5000 a job is solved", first)
        # No wait: the cache knows the plan before the job is seen to succeed.
        plan = client.get("/v1/jobs/%s/result" % first["id"]).body
        as_sent = small_scenario(40)
        limits_spelled_out = small_scenario(40)
        limits_spelled_out["solver"].update({"max_slots": max_slots, "time_limit_s": time_limit})
        for name, repeat in (("the same body in another layout", as_sent),
                             ("the body with the server's limits spelled out",
                              limits_spelled_out)):
            body = json.dumps(dict(reversed(list(repeat.items()))), indent=3)
            r = client.post("/v1/jobs", body=body, headers={"Content-Type": "application/json"})
            check(r.status == 202 and r.json()["cached"] and r.json()["state"] == "succeeded"
                  and client.get("/v1/jobs/%s/result" % r.json()["id"]).body == plan,
                  "%s is answered from the cache, with the first job's plan" % name, r)
    finally:
        server.stop()


def expiry_from_finished_at(store_name, *store_args):
    """A job that waited behind another for longer than --result-ttl is kept for the TTL after
    it ended: readable until finished_at + TTL, gone after."""
    ttl = 3
    server = Server("--workers", "1", "--result-ttl", ttl, *store_args)
    client = Client(server.port, checks, through_prism=False)
    try:
        blocker = submit(client, slow_scenario(41)).json()["id"]
        wait_running(client, blocker)
        waiting = submit(client, small_scenario(41)).json()["id"]
        time.sleep(ttl + 2)  # it stays queued for longer than the TTL
        client.post("/v1/jobs/%s/cancel" % blocker)
        job = wait_terminal(client, waiting, 60)
        check(job and job["state"] == "succeeded"
              and seconds_of(job["finished_at"]) - seconds_of(job["created_at"]) > ttl,
              "%s: a job created more than the TTL before it ended succeeds" % store_name, job)
        if not job or not job["finished_at"]:
            return
        ends = seconds_of(job["finished_at"]) + ttl
        answers, gone_at = [], None
        while time.time() < ends + 20:
            r = client.get("/v1/jobs/%s/result" % waiting)
            answers.append(r.status)
            if r.status == 404:
                gone_at = time.time()
                break
            time.sleep(0.1)
        check(answers and answers[0] == 200 and gone_at is not None and gone_at >= ends,
              "%s: its result is readable until the TTL after finished_at, then gone"
              % store_name, (answers[:3], answers[-3:], gone_at and gone_at - ends))
    finally:
        server.stop()


try:
    # --- operations ------------------------------------------------------------------
    r = api.get("/healthz")
    check(r.status == 200 and r.json() == {"status": "ok"}, "healthz answers ok", r)
    r = api.get("/readyz")
    check(r.status == 200 and r.json()["status"] == "ready" and r.json()["workers"] == 2,
          "readyz is ready with 2 workers", r)
    r = api.get("/openapi.yaml")
    with open(harness.SPEC, "rb") as f:
        check(r.status == 200 and r.body == f.read(), "openapi.yaml served is the one built", r)
    r = direct.get("/healthz", headers={"X-Request-Id": "trace-42"})
    check(r.header("X-Request-Id") == "trace-42", "a client's X-Request-Id is echoed", r.headers)

    # --- submit, poll, wait, result ---------------------------------------------------
    r = submit(api, small_scenario(1))
    check(r.status == 202, "POST /v1/jobs answers 202", r)
    job = r.json()
    job_id = job["id"]
    check(r.header("Location") == "/v1/jobs/" + job_id, "Location names the job", r.headers)
    check(job["state"] in ("queued", "running"), "a new job is queued or running", job)
    r = api.get("/v1/jobs/" + job_id)
    check(r.status == 200 and r.json()["id"] == job_id, "GET /v1/jobs/{id} finds it", r)
    t0 = time.time()
    done = wait_terminal(api, job_id, 30)
    check(done and done["state"] == "succeeded", "the job succeeds (long-poll ?wait=)", done)
    check(time.time() - t0 < 10, "the long-poll returns as the job ends, not at its timeout")
    check(done["plan_status"] == "optimal" and done["energy_J"] > 0 and done["result_available"],
          "the job names its plan's status and energy", done)
    check(done["progress"] and done["progress"]["phase"] and done["progress"]["iteration"] >= 0,
          "the job carries the solver's progress", done)
    check(done["progress"]["phase"] == "done"
          and done["progress"]["best_energy_J"] == done["energy_J"],
          "its last progress is the plan's: phase done, the plan's energy", done["progress"])
    r = api.get("/v1/jobs/%s/result" % job_id)
    check(r.status == 200 and r.content_type == "application/json", "result is JSON", r)
    plan = r.json()
    check(plan["status"] == "optimal" and abs(plan["energy_J"] - done["energy_J"]) < 1e-6,
          "the plan is the job's plan", plan.get("status"))
    check(len(plan["trajectory"]) >= 2 and len(plan["schedule"]) == len(plan["trajectory"]) - 1,
          "the plan has a trajectory and one schedule row per slot")
    r = api.get("/v1/jobs/%s/result?format=json" % job_id)
    check(r.status == 200 and r.json()["status"] == "optimal", "?format=json", r)

    # Other formats: the renderers of api/ when this build has them, else 406.
    for fmt, media, header in (("csv", "text/csv", "csv"), ("svg", "image/svg+xml", "svg")):
        r = api.get("/v1/jobs/%s/result.%s" % (job_id, fmt))
        if renderer_exists(header):
            ok = r.status == 200 and r.content_type == media and len(r.body) > 100
            if fmt == "csv":
                lines = r.body.decode().strip().splitlines()
                ok = ok and lines[0].startswith("t,") and len(lines) == len(plan["schedule"]) + 1
            if fmt == "svg":
                ok = ok and xml.dom.minidom.parseString(r.body).documentElement.tagName == "svg"
            check(ok, "?format=%s renders %s" % (fmt, media), r)
        else:
            check(r.status == 406 and r.json()["code"] == "not-acceptable",
                  "?format=%s answers 406 until its renderer exists" % fmt, r)
        # /result is the Plan's operation: another format is a 303 to its own, with the query.
        # Directly: Prism's proxy follows redirects itself.
        r = direct.get("/v1/jobs/%s/result" % job_id, headers={"Accept": media})
        check(r.status == 303 and r.header("Location")
              == "/v1/jobs/%s/result.%s" % (job_id, fmt),
              "Accept: %s is a 303 to /result.%s" % (media, fmt), r)
        r = direct.get("/v1/jobs/%s/result?format=%s&tolerance_m=3" % (job_id, fmt))
        check(r.status == 303 and r.header("Location")
              == "/v1/jobs/%s/result.%s?tolerance_m=3" % (job_id, fmt),
              "?format=%s is a 303 to /result.%s, keeping the query" % (fmt, fmt), r)
    r = api.get("/v1/jobs/%s/result" % job_id)
    tag = r.header("ETag")
    check(tag and r.header("Cache-Control") == "max-age=31536000, immutable",
          "a finished result has an ETag and is immutable", r.headers)
    r = api.get("/v1/jobs/%s/result" % job_id, headers={"If-None-Match": tag})
    check(r.status == 304 and not r.body and r.header("ETag") == tag,
          "If-None-Match with the ETag answers 304", r)
    r = api.get("/v1/jobs/%s/result.geojson" % job_id)
    if renderer_exists("geojson"):
        check(r.status == 422 and r.json()["code"] == "format-needs-input"
              and any(e.get("pointer") == "/origin" for e in r.json().get("errors", [])),
              "GeoJSON of a metres-only scenario is 422 naming /origin", r)
    else:
        check(r.status == 406, "?format=geojson answers 406 until its renderer exists", r)
    geo = small_scenario(2)
    geo["origin"] = {"lat": 54.3, "lon": 10.1}
    r = submit(api, geo)
    check(r.status == 202, "a scenario with an origin is accepted", r)
    g = wait_terminal(api, r.json()["id"], 30)
    geo_plan = api.get("/v1/jobs/%s/result" % g["id"]).json()
    # Directly, not through Prism: Prism 5.16 drops "+suffixes" when it matches media types
    # (prism-http validator/utils/wildcardMediaTypeMatch.js), so it would check GeoJSON
    # (application/geo+json) against the Plan schema of application/json. The test checks
    # the FeatureCollection itself.
    r = direct.get("/v1/jobs/%s/result.geojson" % g["id"])
    if renderer_exists("geojson") and "origin" in geo_plan:
        fc = r.json() if r.status == 200 else {}
        kinds = sorted({f["geometry"]["type"] for f in fc.get("features", [])})
        lon_lat = [f["geometry"]["coordinates"] for f in fc.get("features", [])
                   if f["geometry"]["type"] == "Point"]
        check(r.status == 200 and r.content_type == "application/geo+json"
              and fc["type"] == "FeatureCollection" and kinds == ["LineString", "Point"]
              and lon_lat and abs(lon_lat[0][0] - 10.1) < 0.1 and abs(lon_lat[0][1] - 54.3) < 0.1,
              "GeoJSON of a scenario with an origin: a LineString, buoy Points at lon/lat", r)
        check("properties" not in fc, "an RFC 7946 FeatureCollection has no properties", fc)
    elif renderer_exists("geojson"):
        # The worker's plan lacks the origin (the CLI does not pass it to plan_to_json yet).
        check(r.status == 422 and r.json()["code"] == "format-needs-input",
              "GeoJSON of a plan without origin is 422 (the worker's plan has no origin yet)", r)
    else:
        check(r.status == 406, "?format=geojson answers 406 until its renderer exists", r)
    r = direct.get("/v1/jobs/%s/result" % job_id, headers={"Accept": "application/xml"})
    check(r.status == 406 and r.json()["code"] == "not-acceptable",
          "Accept with nothing we offer answers 406", r)

    # --- SSE ------------------------------------------------------------------------
    r = api.get("/v1/jobs/%s/events" % job_id)
    text = r.body.decode()
    check(r.status == 200 and r.content_type == "text/event-stream"
          and "event: state" in text and "event: done" in text,
          "SSE of a finished job: state, then done, then the stream ends", text[:300])
    slow = submit(api, slow_scenario(1)).json()
    seen = {}

    def read_stream():
        import http.client
        conn = http.client.HTTPConnection(harness.HOST, svc.server.port, timeout=30)
        conn.request("GET", "/v1/jobs/%s/events" % slow["id"])
        resp = conn.getresponse()
        seen["status"] = resp.status
        buf = b""
        while b"event: done" not in buf:
            chunk = resp.read1(65536)
            if not chunk:
                break
            buf += chunk
            if b"event: progress" in buf and "progress_at" not in seen:
                seen["progress_at"] = time.time()
        seen["text"] = buf.decode()
        conn.close()

    reader = threading.Thread(target=read_stream)
    reader.start()
    ok = harness.wait_for(lambda: "progress_at" in seen, 20, 0.1)
    check(ok, "SSE streams progress events live while the job runs", seen.get("text", "")[:300])

    # --- cancel -----------------------------------------------------------------------
    r = api.get("/v1/jobs/%s/result" % slow["id"])
    check(r.status == 409 and r.json()["code"] == "job-not-finished",
          "result of a running job is 409", r)
    r = api.delete("/v1/jobs/" + slow["id"])
    check(r.status == 409 and r.json()["code"] == "job-active", "DELETE of a running job is 409", r)
    t0 = time.time()
    r = api.post("/v1/jobs/%s/cancel" % slow["id"])
    check(r.status == 202 and r.json()["cancel_requested"], "cancel of a running job is 202", r)
    cancelled = wait_terminal(api, slow["id"], 15)
    took = time.time() - t0
    check(cancelled and cancelled["state"] == "cancelled" and took < 5,
          "the cancelled job ends cancelled within 5 s (took %.2f s)" % took, cancelled)
    check(cancelled["error"]["code"] == "cancelled", "its error says cancelled", cancelled)
    reader.join(20)
    text = seen.get("text", "")
    check("event: done" in text and '"state":"cancelled"' in text.split("event: done")[-1],
          "SSE ends with done: cancelled", text[-400:])
    r = api.get("/v1/jobs/%s/result" % slow["id"])
    check(r.status == 200 and r.json()["status"] == "cancelled"
          or r.status == 409 and r.json()["code"] == "no-result",
          "a cancelled job's result is its partial plan (status cancelled) or 409", r)
    r = api.post("/v1/jobs/%s/cancel" % slow["id"])
    check(r.status == 200 and r.json()["state"] == "cancelled", "cancel again is 200", r)
    r = api.post("/v1/jobs/%s/cancel" % job_id)
    check(r.status == 409 and r.json()["code"] == "job-finished",
          "cancel of a succeeded job is 409", r)

    # --- cache and Idempotency-Key ----------------------------------------------------------
    r = submit(api, small_scenario(1))
    check(r.status == 202 and r.json()["cached"] and r.json()["state"] == "succeeded"
          and r.json()["id"] != job_id,
          "an identical scenario is answered from the cache at once", r)
    key = {"Idempotency-Key": "retry-me-7"}
    a = submit(api, small_scenario(3), headers=key)
    b = submit(api, small_scenario(3), headers=key)
    check(a.status == 202 and b.status == 202 and a.json()["id"] == b.json()["id"]
          and b.header("Idempotent-Replayed") == "true",
          "a retry with the same Idempotency-Key gets the same job", (a, b))
    c = submit(api, small_scenario(4), headers=key)
    check(c.status == 422 and c.json()["code"] == "idempotency-key-reused",
          "the same Idempotency-Key with another body is 422", c)
    wait_terminal(api, a.json()["id"], 30)

    # --- list, paging, delete -------------------------------------------------------------
    ids = [submit(api, small_scenario(10 + i)).json()["id"] for i in range(3)]
    for i in ids:
        wait_terminal(api, i, 30)
    r = api.get("/v1/jobs?limit=2")
    page = r.json()
    check(r.status == 200 and [j["id"] for j in page["jobs"]] == ids[::-1][:2]
          and page["next_cursor"], "GET /v1/jobs lists newest first, 2 per page", page)
    r = api.get("/v1/jobs?limit=2&cursor=" + page["next_cursor"])
    check(r.status == 200 and r.json()["jobs"][0]["id"] == ids[0], "the next page goes on", r)
    r = api.get("/v1/jobs?state=cancelled")
    check(r.status == 200 and [j["id"] for j in r.json()["jobs"]] == [slow["id"]],
          "?state=cancelled lists the cancelled job", r)
    r = api.delete("/v1/jobs/" + ids[0])
    check(r.status == 204, "DELETE of a finished job is 204", r)
    r = api.get("/v1/jobs/" + ids[0])
    check(r.status == 404 and r.json()["code"] == "not-found", "a deleted job is gone", r)
    r = api.delete("/v1/jobs/" + ids[0])
    check(r.status == 404, "DELETE again is 404", r)

    # --- evaluate ---------------------------------------------------------------------------
    r = api.post("/v1/evaluate", {"scenario": small_scenario(1), "plan": plan})
    ev = r.json()
    check(r.status == 200 and ev["feasible"]
          and abs(ev["energy_J"] - plan["energy_J"]) < 1e-6 * plan["energy_J"],
          "evaluate of the solver's own plan agrees with it", r)
    edited = {"slot_s": plan["slot_s"], "trajectory": plan["trajectory"],
              "schedule": [[0.5 * x for x in row] for row in plan["schedule"]]}
    r = api.post("/v1/evaluate", {"scenario": small_scenario(1), "plan": edited})
    ev = r.json()
    check(r.status == 200 and not ev["feasible"] and ev["violations"]["throughput_bits"] > 0,
          "evaluate of a hand-edited plan (half the air time) finds the data short", r)

    # --- CORS -------------------------------------------------------------------------------
    r = direct.request("OPTIONS", "/v1/jobs", headers={
        "Origin": "http://dashboard.test", "Access-Control-Request-Method": "POST",
        "Access-Control-Request-Headers": "Content-Type, Idempotency-Key"})
    check(r.status == 204 and r.header("Access-Control-Allow-Origin") == "http://dashboard.test"
          and "POST" in (r.header("Access-Control-Allow-Methods") or "")
          and "Idempotency-Key" in (r.header("Access-Control-Allow-Headers") or ""),
          "CORS preflight from an allowed origin", r.headers)
    r = direct.get("/v1/jobs", headers={"Origin": "http://dashboard.test"})
    check(r.header("Access-Control-Allow-Origin") == "http://dashboard.test"
          and "Location" in (r.header("Access-Control-Expose-Headers") or ""),
          "CORS headers on a request from an allowed origin", r.headers)
    r = direct.get("/v1/jobs", headers={"Origin": "http://evil.test"})
    check(r.header("Access-Control-Allow-Origin") is None, "no CORS for other origins", r.headers)

    # --- metrics ----------------------------------------------------------------------------
    r = api.get("/metrics")
    text = r.body.decode()
    check(r.status == 200 and r.content_type == "text/plain", "metrics are text", r)
    for needle in ('buoyplan_jobs{state="succeeded"}', 'buoyplan_jobs{state="cancelled"} 1',
                   "buoyplan_queue_depth 0", "buoyplan_workers_busy",
                   'buoyplan_solve_duration_seconds_bucket{le="+Inf"}',
                   'buoyplan_http_requests_total{route="/v1/jobs",code="202"}',
                   'buoyplan_http_requests_total{route="/v1/jobs/{id}",code="404"}',
                   "buoyplan_jobs_cache_hits_total 1"):
        check(needle in text, "metrics have " + needle, text[:2000])

    # --- logs -------------------------------------------------------------------------------
    events = svc.server.events()
    requests = [e for e in events if e.get("event") == "request"]
    check(requests and all({"request_id", "method", "path", "status", "ms"} <= set(e)
                           for e in requests),
          "one JSON log line per request with request id, method, path, status, ms",
          requests[:2])
    transitions = [e for e in events if e.get("event") == "job" and e.get("job_id") == job_id]
    check([e["state"] for e in transitions] == ["queued", "running", "succeeded"],
          "one log line per job transition", transitions)
finally:
    svc.close()

cache_under_server_limits()
expiry_from_finished_at("memory store")
redis = RedisServer()
try:
    expiry_from_finished_at("redis store", "--store", redis.url)
finally:
    redis.close()
checks.exit()

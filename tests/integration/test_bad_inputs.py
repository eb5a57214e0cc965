"""Bad input at the door: each answered 4xx as application/problem+json, with the right JSON
pointer (or parameter). Inputs the spec's schemas admit (the server's own rules and
limits) go through Prism, so that their answers are checked against openapi.yaml; inputs
the schemas already refuse would be refused by Prism itself, so they go to the server
directly, as do requests Prism cannot relay (chunked bodies, missing Content-Length,
malformed JSON)."""

import copy
import json
import socket
import time

import harness
from harness import Checks, Service, small_scenario

checks = Checks("bad_inputs")
check = checks.check
svc = Service(checks, "--workers", "1", "--max-buoys", "5", "--max-slots", "2000",
              "--max-laps", "20", "--job-time-limit", "120", "--max-body-bytes", "65536",
              "--max-risk-samples", "500")
api, direct = svc.api, svc.direct
cases = 0


def with_(change):
    s = small_scenario()
    change(s)
    return s


def set_path(s, path, value):
    node = s
    for key in path[:-1]:
        node = node.setdefault(key, {}) if isinstance(key, str) else node[key]
    node[path[-1]] = value
    return s


def expect(name, response, status, pointers=(), parameter=None, code=None):
    """A problem+json answer of `status` whose errors name every pointer given."""
    global cases
    cases += 1
    ok = response.status == status and response.content_type == "application/problem+json"
    body = {}
    if ok:
        body = response.json()
        ok = (body.get("status") == status
              and body.get("type", "").startswith("urn:buoyplan:problem:")
              and body["type"].endswith(":" + body.get("code", "?"))
              and isinstance(body.get("title"), str) and isinstance(body.get("detail"), str)
              and body.get("request_id"))
        if code:
            ok = ok and body.get("code") == code
        named = {e.get("pointer") for e in body.get("errors", [])}
        ok = ok and all(p in named for p in pointers)
        if parameter:
            ok = ok and parameter in {e.get("parameter") for e in body.get("errors", [])}
    want = "%d %s" % (status, " ".join(pointers) or parameter or code or "")
    check(ok, "%s -> %s" % (name, want), response)


def post_scenario(name, scenario, pointers, status=422, client=None, code="validation-failed"):
    r = (client or api).post("/v1/jobs", scenario)
    expect(name, r, status, pointers, code=code)


def raw(request_bytes, timeout=5):
    """Sends bytes on a fresh socket; returns (status, headers text, body bytes, seconds)."""
    t0 = time.time()
    with socket.create_connection((harness.HOST, svc.server.port), timeout=timeout) as s:
        s.sendall(request_bytes)
        status, head, body = harness.read_response(s)
    return status or 0, head.decode(), body, time.time() - t0


try:
    # ---- the server's own rules and limits: through Prism ----------------------------------
    two = small_scenario()
    two["buoys"].append({"id": "b1", "position": [100, 0], "data_bits": 1e6})
    post_scenario("duplicate buoy id", two, ["/buoys/1/id"])
    post_scenario("v_stall above v_max",
                  with_(lambda s: s.update(params={"v_stall": 50, "v_max": 40})),
                  ["/params/v_stall"])
    post_scenario("wind faster than v_max", with_(lambda s: s.update(wind={"velocity": [150, 0]})),
                  ["/wind"])
    post_scenario("mission end beyond the frame",
                  with_(lambda s: set_path(s, ["mission", "end"], [3e7, 0])), ["/mission/end"])
    many = small_scenario()
    many["buoys"] = [{"id": "b%d" % i, "position": [10 * i, 0], "data_bits": 1e6} for i in range(6)]
    post_scenario("more buoys than the server allows", many, ["/buoys"])
    post_scenario("time limit above the server's",
                  with_(lambda s: set_path(s, ["solver", "time_limit_s"], 500)),
                  ["/solver/time_limit_s"])
    post_scenario("duration needing too many slots",
                  with_(lambda s: set_path(s, ["mission", "duration_s"], 5000)),
                  ["/mission/duration_s"])
    post_scenario("data needing too many slots",
                  with_(lambda s: set_path(s, ["buoys", 0, "data_bits"], 1e11)), ["/buoys"])
    post_scenario("laps above the server's limit",
                  with_(lambda s: s.update(mission={"type": "cyclical", "laps": 50})),
                  ["/mission/laps"])
    post_scenario("risk draws above the server's --max-risk-samples (issue 24)",
                  with_(lambda s: (s.update(wind={"velocity": [3, 0],
                                                  "uncertainty": {"std_mps": 2}}),
                                   s.update(solver={"risk": {"samples": 600}}))),
                  ["/solver/risk/samples"])
    post_scenario("a risk bound without an uncertain wind (issue 24)",
                  with_(lambda s: s.update(solver={"risk": {"max_probability": 0.01}})),
                  ["/solver/risk/max_probability"])
    post_scenario("start velocity above v_max",
                  with_(lambda s: set_path(s, ["mission", "start_velocity"], [200, 0])),
                  ["/mission/start_velocity"])
    post_scenario("lat/lon position without origin",
                  with_(lambda s: set_path(s, ["buoys", 0, "position"],
                                           {"lat": 54.3, "lon": 10.1})),
                  ["/buoys/0/position"])
    post_scenario("sca_tolerance not below 1",
                  with_(lambda s: set_path(s, ["solver", "sca_tolerance"], 2)),
                  ["/solver/sca_tolerance"])
    post_scenario("max_iterations too many",
                  with_(lambda s: set_path(s, ["solver", "max_iterations"], 1000000)),
                  ["/solver/max_iterations"])
    post_scenario("cyclical mission without data",
                  with_(lambda s: (s.update(mission={"type": "cyclical"}),
                                   set_path(s, ["buoys", 0, "data_bits"], 0))), ["/buoys"])
    both = copy.deepcopy(two)
    both["params"] = {"v_stall": 50, "v_max": 40}
    both["solver"] = {"time_limit_s": 500}
    post_scenario("three problems at once are all named", both,
                  ["/buoys/1/id", "/params/v_stall", "/solver/time_limit_s"])

    def fleet(*uavs, **mission):
        return with_(lambda s: s.update(mission=dict(type="fleet", uavs=list(uavs), **mission)))

    alpha = {"id": "alpha", "start": [-600, 0], "battery_J": 40000}
    post_scenario("a fleet's aircraft id given twice (issue 26)",
                  fleet(alpha, dict(alpha, start=[600, 0])), ["/mission/uavs/1/id"])
    post_scenario("a fleet aircraft's own v_stall above its own v_max (issue 26)",
                  fleet(alpha, dict(alpha, id="bravo", params={"v_stall": 60, "v_max": 50})),
                  ["/mission/uavs/1/params/v_stall"])
    r = api.post("/v1/jobs", small_scenario(), headers={"Idempotency-Key": "has space"})
    expect("Idempotency-Key with a space", r, 400, parameter="Idempotency-Key",
           code="invalid-parameter")
    api.post("/v1/jobs", small_scenario(1), headers={"Idempotency-Key": "k1"})
    r = api.post("/v1/jobs", small_scenario(2), headers={"Idempotency-Key": "k1"})
    expect("Idempotency-Key reused with another body", r, 422, code="idempotency-key-reused")
    r = api.get("/v1/jobs?cursor=abc")
    expect("list with a cursor that is no cursor", r, 400, parameter="cursor")
    r = api.get("/v1/jobs/j0000000000000000")
    expect("an unknown job", r, 404, code="not-found")
    r = api.get("/v1/jobs/j0000000000000000/result")
    expect("the result of an unknown job", r, 404, code="not-found")
    r = api.post("/v1/jobs/j0000000000000000/cancel")
    expect("cancel of an unknown job", r, 404, code="not-found")

    plan = {"slot_s": 0.5, "trajectory": [
        {"t": 0, "x": -600, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
        {"t": 0.5, "x": -585, "y": 0, "vx": 30, "vy": 0, "ax": 0, "ay": 0},
        {"t": 1.0, "x": -570, "y": 0, "vx": 30, "vy": 0}],
        "schedule": [[0.5], [0.5]]}
    r = api.post("/v1/evaluate", {"scenario": small_scenario(), "plan": plan})
    check(r.status == 200 and r.json()["feasible"] is False,
          "evaluate of a valid short plan is 200", r)
    bad = copy.deepcopy(plan)
    bad["schedule"] = [[0.5]]
    r = api.post("/v1/evaluate", {"scenario": small_scenario(), "plan": bad})
    expect("evaluate: one schedule row too few", r, 422, ["/plan/schedule"])
    bad = copy.deepcopy(plan)
    bad["trajectory"][1]["t"] = 0.7
    r = api.post("/v1/evaluate", {"scenario": small_scenario(), "plan": bad})
    expect("evaluate: a point at the wrong time", r, 422, ["/plan/trajectory/1/t"])
    bad = copy.deepcopy(plan)
    bad["schedule"] = [[0.5, 0.1], [0.5, 0.1]]
    r = api.post("/v1/evaluate", {"scenario": small_scenario(), "plan": bad})
    expect("evaluate: two entries per row for one buoy", r, 422, ["/plan/schedule/0"])
    r = api.post("/v1/evaluate",
                 {"scenario": with_(lambda s: set_path(s, ["mission", "end"], [3e7, 0])),
                  "plan": plan})
    expect("evaluate: a bad scenario is named under /scenario", r, 422, ["/scenario/mission/end"])

    # ---- refused by the schemas already: straight to the server ---------------------------
    def direct_scenario(name, scenario, pointers, status=422, code="validation-failed"):
        post_scenario(name, scenario, pointers, status, client=direct, code=code)

    r = direct.request("POST", "/v1/jobs", body=b'{"buoys": [',
                       headers={"Content-Type": "application/json"})
    expect("malformed JSON", r, 400, [""], code="malformed-json")
    r = direct.request("POST", "/v1/jobs", body=b'{"x": 1e400}',
                       headers={"Content-Type": "application/json"})
    expect("a number too large for a double", r, 400, [""], code="malformed-json")
    deep = b"[" * 32000 + b"]" * 32000
    r = direct.request("POST", "/v1/jobs", body=deep, headers={"Content-Type": "application/json"})
    expect("32000 nested arrays are refused before parsing", r, 400, [""], code="malformed-json")
    r = direct.request("POST", "/v1/evaluate", body=b'{"a":' * 100 + b'1' + b'}' * 100,
                       headers={"Content-Type": "application/json"})
    expect("100 nested objects are refused", r, 400, [""], code="malformed-json")
    direct_scenario("the document is an array", [small_scenario()], [""])
    direct_scenario("buoys missing", with_(lambda s: s.pop("buoys")), ["/buoys"])
    direct_scenario("buoys empty", with_(lambda s: s.update(buoys=[])), ["/buoys"])
    direct_scenario("position with one number",
                    with_(lambda s: set_path(s, ["buoys", 0, "position"], [1])),
                    ["/buoys/0/position"])
    direct_scenario("negative data_bits",
                    with_(lambda s: set_path(s, ["buoys", 0, "data_bits"], -5)),
                    ["/buoys/0/data_bits"])
    direct_scenario("data_bits a string",
                    with_(lambda s: set_path(s, ["buoys", 0, "data_bits"], "lots")),
                    ["/buoys/0/data_bits"])
    direct_scenario("empty buoy id", with_(lambda s: set_path(s, ["buoys", 0, "id"], "")),
                    ["/buoys/0/id"])
    direct_scenario("misspelt top-level key", with_(lambda s: s.update(bouys=[])), ["/bouys"])
    direct_scenario("a fleet of no aircraft (issue 26)", fleet(), ["/mission/uavs"])
    direct_scenario("a fleet's uavs not an array", with_(lambda s: s.update(
        mission={"type": "fleet", "uavs": alpha})), ["/mission/uavs"])
    direct_scenario("a fleet with every field bad: all named in one answer", fleet(
        alpha,
        {"id": "alpha", "start": "here", "end": [1], "battery_J": 0, "params": {"v_max": -3}},
        {"start": [0, 0]},
        {"id": "d", "battery_J": -1},
        objective="fastest", loiter_bits=0),
        ["/mission/objective", "/mission/loiter_bits", "/mission/uavs/1/id",
         "/mission/uavs/1/start", "/mission/uavs/1/end", "/mission/uavs/1/battery_J",
         "/mission/uavs/1/params/v_max", "/mission/uavs/2/id", "/mission/uavs/2/battery_J",
         "/mission/uavs/3/start", "/mission/uavs/3/battery_J"])
    direct_scenario("misspelt parameter", with_(lambda s: s.update(params={"vmax": 30})),
                    ["/params/vmax"])
    direct_scenario("mission missing", with_(lambda s: s.pop("mission")), ["/mission"])
    direct_scenario("unknown mission type",
                    with_(lambda s: set_path(s, ["mission", "type"], "hover")), ["/mission/type"])
    direct_scenario("transit without end", with_(lambda s: s["mission"].pop("end")),
                    ["/mission/end"])
    direct_scenario("negative duration",
                    with_(lambda s: set_path(s, ["mission", "duration_s"], -5)),
                    ["/mission/duration_s"])
    direct_scenario("wind given two ways",
                    with_(lambda s: s.update(wind={"velocity": [1, 0], "speed": 1, "from_deg": 0})),
                    ["/wind"])
    direct_scenario("wind speed without direction",
                    with_(lambda s: s.update(wind={"speed": 5})), ["/wind/from_deg"])
    direct_scenario("zero altitude", with_(lambda s: s.update(params={"altitude_m": 0})),
                    ["/params/altitude_m"])
    direct_scenario("snr_ref_db out of range",
                    with_(lambda s: s.update(params={"snr_ref_db": 500})), ["/params/snr_ref_db"])
    direct_scenario("slot_s above 10 s", with_(lambda s: s.update(params={"slot_s": 20})),
                    ["/params/slot_s"])
    direct_scenario("a_max below a real aircraft's (issue 21)",
                    with_(lambda s: s.update(params={"a_max": 1e-6})), ["/params/a_max"])
    direct_scenario("wind from 400 degrees (issue 21)",
                    with_(lambda s: s.update(wind={"speed": 5, "from_deg": 400})),
                    ["/wind/from_deg"])
    direct_scenario("wind uncertainty given as std_mps and samples both (issue 24)",
                    with_(lambda s: s.update(wind={"velocity": [3, 0], "uncertainty": {
                        "std_mps": 2, "samples": [[3, 0], [4, 1]]}})),
                    ["/wind/uncertainty/samples"])
    direct_scenario("unknown solver method",
                    with_(lambda s: set_path(s, ["solver", "method"], "magic")), ["/solver/method"])
    direct_scenario("fractional max_iterations",
                    with_(lambda s: set_path(s, ["solver", "max_iterations"], 2.5)),
                    ["/solver/max_iterations"])
    direct_scenario("unknown cyclical pattern",
                    with_(lambda s: s.update(mission={"type": "cyclical", "pattern": "square"})),
                    ["/mission/pattern"])
    direct_scenario("origin latitude out of range",
                    with_(lambda s: s.update(origin={"lat": 95, "lon": 0})), ["/origin/lat"])
    several = with_(lambda s: (set_path(s, ["buoys", 0, "data_bits"], -1),
                               s.update(params={"g": -9.8}),
                               set_path(s, ["mission", "start"], "west")))
    direct_scenario("every bad field of a document is named", several,
                    ["/buoys/0/data_bits", "/params/g", "/mission/start"])
    r = direct.post("/v1/evaluate", {"scenario": small_scenario()})
    expect("evaluate without a plan", r, 422, ["/plan"])
    r = direct.post("/v1/evaluate", {"scenario": small_scenario(),
                                     "plan": dict(plan, trajectory=plan["trajectory"][:1])})
    expect("evaluate with a one-point trajectory", r, 422, ["/plan/trajectory"])
    r = direct.post("/v1/evaluate", {"scenario": small_scenario(), "plan": plan, "extra": 1})
    expect("evaluate with an unknown member", r, 422, ["/extra"])
    r = direct.request("POST", "/v1/evaluate", body=b"nope",
                       headers={"Content-Type": "application/json"})
    expect("evaluate with malformed JSON", r, 400, [""], code="malformed-json")
    r = direct.get("/v1/jobs/j0000000000000000?wait=-1")
    expect("a negative wait", r, 400, parameter="wait", code="invalid-parameter")
    r = direct.get("/v1/jobs/j0000000000000000?wait=soon")
    expect("a wait that is no number", r, 400, parameter="wait")
    r = direct.get("/v1/jobs?limit=0")
    expect("a page of zero jobs", r, 400, parameter="limit")
    r = direct.get("/v1/jobs?state=done")
    expect("an unknown state filter", r, 400, parameter="state")
    job = api.post("/v1/jobs", small_scenario(7)).json()
    harness.wait_terminal(api, job["id"], 30)
    r = direct.get("/v1/jobs/%s/result?format=pdf" % job["id"])
    expect("an unknown result format", r, 400, parameter="format")
    r = direct.post("/v1/jobs", small_scenario(), headers={"Idempotency-Key": "k" * 300})
    expect("an Idempotency-Key of 300 characters", r, 400, parameter="Idempotency-Key")

    # ---- framing: only raw sockets can send these -------------------------------------------
    body = json.dumps(small_scenario()).encode()
    status, head, text, took = raw(
        b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: chunked\r\n\r\n" + b"%x\r\n%s\r\n0\r\n\r\n" % (len(body), body))
    check(status == 411 and b"length-required" in text, "a chunked body is 411", head)
    status, head, text, took = raw(
        b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\r\n")
    check(status == 411 and took < 2, "POST /v1/jobs without Content-Length is 411 at once", head)
    status, head, text, took = raw(
        b"POST /v1/jobs/j0000000000000000/cancel HTTP/1.1\r\nHost: x\r\n\r\n")
    check(status == 404 and took < 2,
          "POST cancel without Content-Length (curl -X POST) is answered at once", (head, took))
    cases += 3
    r = direct.request("POST", "/v1/jobs", body=b"x" * 70000,
                       headers={"Content-Type": "application/json"})
    expect("a body over --max-body-bytes", r, 413, code="payload-too-large")
    r = direct.request("POST", "/v1/jobs", body=body, headers={"Content-Type": "text/plain"})
    expect("a body that is not JSON by type", r, 415, code="unsupported-media-type")
    r = direct.request("POST", "/v1/jobs", body=body,
                       headers={"Content-Type": "application/json", "Content-Encoding": "gzip"})
    expect("a compressed body", r, 415, code="unsupported-media-type")
    r = direct.request("PUT", "/v1/jobs", body=b"{}", headers={"Content-Type": "application/json"})
    expect("PUT on /v1/jobs", r, 405, code="method-not-allowed")
    check(r.header("Allow") == "GET, HEAD, POST, OPTIONS", "405 names the allowed methods", r.headers)
    r = direct.get("/v2/nothing")
    expect("an unknown route", r, 404, code="not-found")

    r = api.get("/healthz")
    check(r.status == 200, "the server is still healthy after all of that", r)
    check(cases >= 30, "at least 30 distinct bad inputs (%d)" % cases)
finally:
    svc.close()
checks.exit()

"""POST /v1/jobs/{id}/replan (issue 25): the rest of a finished cyclical job's mission from an
aircraft state on the plan's own track, through Prism (every answer checked against the
spec); the answer's figures consistent with the state; the .qgc-plan variant; bad bodies,
unknown jobs and a transit job named; --max-replans 0 refuses at once with 503 replan-busy.
Roles (a read key's 403) are test_roles.py's rows."""

import json

from harness import (Checks, Service, example, mid_lap_state, small_scenario, submit,
                     wait_terminal)

checks = Checks("replan")
check = checks.check
RELATIVE = 1e-4


def check_rest(body, request, plan):
    replan = body["replan"]
    state = request["state"]
    check(replan["from_time_s"] == state["time_s"] and replan["lap"] == state["lap"]
          and replan["deadline_ms"] == 100 and isinstance(replan["deadline_reached"], bool)
          and replan["laps_left"] >= 0 and replan["wind"] == request["wind"]["velocity"],
          "the answer's replan says what it did", replan)
    entry = body.get("entry")
    check(entry is not None and entry["trajectory"][0]["x"] == state["position"][0]
          and entry["trajectory"][0]["y"] == state["position"][1],
          "the rest begins at the aircraft: its entry is the rest of the current lap",
          entry and entry["trajectory"][0])
    if body["status"] not in ("optimal", "feasible"):
        check(False, "the rest of a mid-lap state on the track is flown", body["message"])
        return
    laps = body["laps"]
    total = entry["energy_J"] + laps * body["lap"]["energy_J"]
    check(abs(body["energy_J"] - total) <= RELATIVE * total,
          "energy_J is the entry's and the laps' (%d)" % laps, (body["energy_J"], total))
    for k, buoy in enumerate(plan["buoys"]):
        rest = body["collected_bits"][k]
        check(abs(rest - (entry["collected_bits"][k] + laps * body["lap"]["collected_bits"][k]))
              <= RELATIVE * rest, "buoy %d: the rest's bits are the entry's and the laps'" % k)
        check(state["collected_bits"][k] + rest >= (1 - RELATIVE) * buoy["data_bits"],
              "buoy %d: collected so far + the rest's >= its data" % k,
              (state["collected_bits"][k], rest, buoy["data_bits"]))


svc = Service(checks, "--workers", "1")
api = svc.api
try:
    scenario = example("cyclical_6G_wind10_M15_eight")
    job = submit(api, scenario).json()["id"]
    check(wait_terminal(api, job, 120)["state"] == "succeeded", "the 8-shape job succeeds")
    plan = api.get("/v1/jobs/%s/result" % job).json()
    request = {"state": mid_lap_state(plan, 8), "wind": {"velocity": [0.5, 10.5]}}

    r = api.post("/v1/jobs/%s/replan" % job, request)
    check(r.status == 200 and r.content_type.startswith("application/json"), "replan answers 200", r)
    if r.status == 200:
        check_rest(r.json(), request, plan)

    r = api.post("/v1/jobs/%s/replan.qgc-plan" % job, request)
    qgc = json.loads(r.body) if r.status == 200 else {}
    check(r.status == 200 and qgc.get("fileType") == "Plan"
          and len(qgc.get("mission", {}).get("items", [])) > 2,
          "/replan.qgc-plan is a QGroundControl plan of the rest", r)

    bad = dict(request, state=dict(request["state"], collected_bits=[1.0, 2.0]))
    # Bodies the spec itself refuses go around Prism, which would answer them itself.
    r = svc.direct.post("/v1/jobs/%s/replan" % job, bad)
    check(r.status == 422 and r.json()["code"] == "validation-failed"
          and any(e["pointer"] == "/state/collected_bits" for e in r.json()["errors"]),
          "collected_bits for two buoys of one: 422 naming /state/collected_bits", r)
    r = svc.direct.post("/v1/jobs/%s/replan" % job, {"state": request["state"],
                                                    "wind": {"mavlink": "WIND_RAW"}})
    check(r.status == 422 and any(e["pointer"] == "/wind/mavlink" for e in r.json()["errors"]),
          "an unknown MAVLink message: 422 naming /wind/mavlink", r)

    # A format no route offers: the spec has none, so around Prism.
    for path in ("/v1/jobs/%s/replan.nope" % job, "/v1/jobs/%s/result.nope" % job):
        r = (svc.direct.post(path, request) if "replan" in path else svc.direct.get(path))
        check(r.status == 404 and r.json()["code"] == "not-found"
              and "formats: json" in r.json().get("detail", ""),
              "%s: 404 listing the formats" % path, r)

    r = api.post("/v1/jobs/j-no-such-job/replan", request)
    check(r.status == 404 and r.json()["code"] == "not-found", "an unknown job: 404", r)

    transit = submit(api, small_scenario(1)).json()["id"]
    wait_terminal(api, transit)
    transit_request = dict(request, state=dict(request["state"], collected_bits=[0.0]))
    r = api.post("/v1/jobs/%s/replan" % transit, transit_request)
    check(r.status == 422 and any(e["pointer"] == "/mission/type" for e in r.json()["errors"]),
          "a transit job: 422 naming /mission/type", r)

    metrics = api.get("/metrics").body.decode()
    check("buoyplan_replan_duration_seconds_count 2" in metrics,
          "the latency histogram counts the two answered replans", metrics[-1500:])
finally:
    svc.close()

# No replan slot at all: refused at once, before the job is looked up.
svc = Service(checks, "--workers", "1", "--max-replans", "0")
try:
    r = svc.api.post("/v1/jobs/j-any/replan", request)
    check(r.status == 503 and r.json()["code"] == "replan-busy" and r.header("Retry-After") == "1",
          "--max-replans 0: 503 replan-busy with Retry-After: 1", r)
    metrics = svc.api.get("/metrics").body.decode()
    check("buoyplan_replans_refused_total 1" in metrics, "the refusal is counted", metrics[-1500:])
finally:
    svc.close()
checks.exit()

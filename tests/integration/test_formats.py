"""The flyable formats over HTTP: qgc-plan, mavlink-wpl and kml of a job whose scenario has
an origin, the X-Waypoint-* headers, ?tolerance_m=, and the 422 and 400 answers; every
format of a failed plan with nothing to fly; a fleet plan (issue 26) per aircraft (?uav=) in
every format, and whole where a format holds a fleet. WPL goes
through Prism; the +json and +xml media types are fetched directly (Prism 5.16 drops a +suffix
when it matches media types, see test_lifecycle.py)."""

import xml.dom.minidom

from harness import Checks, Service, example, small_scenario, submit, wait_terminal

# Two aircraft, a buoy on either side: about 10 s of tour solves.
FLEET = {"origin": {"lat": 54.32, "lon": 10.14}, "wind": {"velocity": [-3, 2]},
         "buoys": [{"id": "w1", "position": [-1500, 300], "data_bits": 5e7},
                   {"id": "e1", "position": [1600, 200], "data_bits": 6e7}],
         "mission": {"type": "fleet", "uavs": [
             {"id": "alpha", "start": [-300, 0], "battery_J": 40000},
             {"id": "bravo", "start": [300, 0], "battery_J": 40000}]}}
FLEET_FORMATS = ("geojson", "csv", "svg", "qgc-plan", "mavlink-wpl", "kml")


def check_fleet(job):
    """Every format of each aircraft's flight, the whole fleet where a format holds one, and
    a 4xx naming uav for what a fleet plan cannot answer."""
    done = wait_terminal(api, job, 150)
    check(done and done["state"] == "succeeded", "the fleet job succeeds", done)
    r = api.get("/v1/jobs/%s/result" % job)  # Prism checks it against the Plan schema
    plan = r.json() if r.status == 200 else {"fleet": []}
    check(r.status == 200 and plan["mission"]["type"] == "fleet", "the fleet plan document", r)
    flying = [a["uav"] for a in plan["fleet"] if a["plan"]]
    idle = [a["uav"] for a in plan["fleet"] if not a["plan"]]
    check(flying, "some aircraft flies", plan["fleet"])
    for uav in flying:
        r = api.get("/v1/jobs/%s/result?uav=%s" % (job, uav))
        tour = r.json() if r.status == 200 else {}
        check(r.status == 200 and tour.get("mission", {}).get("type") == "tour"
              and tour.get("origin") == FLEET["origin"] and tour.get("trajectory"),
              "?uav=%s: its tour plan document, at the fleet's origin" % uav, r)
        for fmt in FLEET_FORMATS:
            client = api if fmt in ("csv", "svg", "mavlink-wpl") else direct
            r = client.get("/v1/jobs/%s/result.%s?uav=%s" % (job, fmt, uav))
            check(r.status == 200 and r.header("Content-Disposition").endswith(
                '.%s.%s"' % (uav, fmt.replace("qgc-plan", "plan")
                             .replace("mavlink-wpl", "waypoints"))),
                  "%s of aircraft %s, its file named by it" % (fmt, uav), r)
    r = direct.get("/v1/jobs/%s/result.geojson" % job)
    features = r.json()["features"] if r.status == 200 else []
    check(sorted(f["properties"]["uav"] for f in features if f["properties"]["kind"] != "buoy")
          == ["alpha", "bravo"] and all(f["properties"]["uav"] in flying for f in features
                                        if f["properties"]["kind"] == "buoy"),
          "the fleet's GeoJSON: a feature per aircraft, each buoy with its aircraft", r)
    r = direct.get("/v1/jobs/%s/result.kml" % job)
    check(r.status == 200 and r.body.count(b"<Folder><name>") == 2,
          "the fleet's KML: a Folder per aircraft", r)
    r = api.get("/v1/jobs/%s/result.svg" % job)
    check(r.status == 200 and xml.dom.minidom.parseString(r.body).documentElement.tagName
          == "svg" and r.body.count(b'class="legend-aircraft"') == 2,
          "the fleet's SVG, one legend row per aircraft", r)
    for fmt in ("qgc-plan", "mavlink-wpl", "csv"):
        client = api if fmt != "qgc-plan" else direct
        r = client.get("/v1/jobs/%s/result.%s" % (job, fmt))
        check(r.status == 400 and r.json()["errors"][0]["parameter"] == "uav"
              and "add ?uav=ID (one of alpha, bravo)" in r.json()["detail"],
              "%s of a whole fleet is 400 naming uav and the aircraft" % fmt, r)
    r = api.get("/v1/jobs/%s/result.svg?uav=zulu" % job)
    check(r.status == 400 and r.json()["errors"][0]["parameter"] == "uav"
          and "alpha, bravo" in r.json()["detail"], "an unknown uav is 400 listing the ids", r)
    for uav in idle:
        r = api.get("/v1/jobs/%s/result.svg?uav=%s" % (job, uav))
        check(r.status == 422 and r.json()["code"] == "nothing-to-fly"
              and uav in r.json()["detail"], "aircraft %s with nothing to do: 422" % uav, r)


checks = Checks("formats")
check = checks.check
svc = Service(checks, "--workers", "1")
api, direct = svc.api, svc.direct

try:
    metres = submit(api, small_scenario(7)).json()["id"]
    scenario = small_scenario(8)
    scenario["origin"] = {"lat": 54.32, "lon": 10.14}
    geo = submit(api, scenario).json()["id"]
    # Issue 21: in 10 m/s wind the small fixed wing finds no lap; its plan has no trajectory.
    stormy = example("small_fixed_wing_6G_wind5_M15")
    stormy["wind"]["speed"] = 10
    nothing = submit(api, stormy).json()["id"]
    fleet = submit(api, FLEET).json()["id"]
    for job in (metres, geo):
        done = wait_terminal(api, job, 60)
        check(done and done["state"] == "succeeded", "the job succeeds", done)

    done = wait_terminal(api, nothing, 60) or {}
    check(done.get("state") == "failed" and (done.get("error") or {}).get("code")
          == "no_plan_found" and done.get("energy_J") is None,
          "a plan with nothing to fly: failed, no_plan_found, energy_J null (not 0.0)", done)
    r = api.get("/v1/jobs/%s/result" % nothing)
    plan = r.json() if r.status == 200 else {}
    check(plan.get("trajectory") == [] and plan.get("energy_J", 0) is None
          and plan.get("duration_s", 0) is None and plan.get("lower_bound_J", 0) is None
          and plan.get("lap", {}).get("energy_J", 0) is None,
          "its plan document is 200, its energy, duration and bound null", r)
    for fmt in ("geojson", "csv", "svg", "qgc-plan", "mavlink-wpl", "kml"):
        r = direct.get("/v1/jobs/%s/result.%s" % (nothing, fmt))
        problem = r.json() if r.content_type.startswith("application/problem+json") else {}
        check(r.status == 422 and problem.get("code") == "nothing-to-fly"
              and [e.get("pointer") for e in problem.get("errors", [])] == ["/trajectory"]
              and "no pattern lap" in problem.get("detail", ""),
              "%s of a plan with nothing to fly is 422 nothing-to-fly saying why" % fmt, r)
    r = api.get("/v1/jobs/%s/result.csv" % nothing)
    check(r.status == 422, "the 422 passes Prism's check of the spec", r)

    for fmt in ("qgc-plan", "mavlink-wpl", "kml"):
        r = direct.get("/v1/jobs/%s/result.%s" % (metres, fmt))
        check(r.status == 422 and r.json()["code"] == "format-needs-input"
              and r.json()["errors"][0]["pointer"] == "/origin",
              "%s of a metres-only scenario is 422 naming /origin" % fmt, r)

    r = api.get("/v1/jobs/%s/result.mavlink-wpl?tolerance_m=2" % geo)
    check(r.status == 200 and r.body.startswith(b"QGC WPL 110\n"), "WPL through Prism", r)
    check(r.header("X-Waypoint-Tolerance-M") == "2"
          and float(r.header("X-Waypoint-Max-Deviation-M")) <= 2
          and int(r.header("X-Waypoint-Count")) == r.body.count(b"\t16\t") - 1,
          "X-Waypoint-* report the tolerance, the deviation and the waypoints (not home)",
          r.headers)
    check(r.header("Content-Disposition") == 'inline; filename="%s.waypoints"' % geo,
          "the file is named by the registry's extension", r.headers)

    r = direct.get("/v1/jobs/%s/result.qgc-plan" % geo)
    plan = r.json() if r.status == 200 else {}
    check(r.content_type.startswith("application/vnd.qgroundcontrol.plan+json")
          and plan.get("fileType") == "Plan"
          and plan["buoyplan"]["waypoints"] == int(r.header("X-Waypoint-Count"))
          and plan["buoyplan"]["tolerance_m"] == 5, "qgc-plan, default tolerance 5 m", r)
    r = direct.get("/v1/jobs/%s/result.kml" % geo)
    check(r.status == 200 and xml.dom.minidom.parseString(r.body).documentElement.tagName
          == "kml", "KML, well-formed XML", r)
    r = api.get("/v1/jobs/%s/result.svg" % geo)  # its graticule's labels, over a halo
    check(r.status == 200 and xml.dom.minidom.parseString(r.body).documentElement.tagName
          == "svg" and "\u00b0N</text>" in r.body.decode(), "SVG with a graticule, well-formed XML", r)
    r = api.get("/v1/jobs/%s/result.csv" % geo)
    check(r.status == 200 and r.body.split(b"\r\n")[0].endswith(b",lat,lon"),
          "csv of a scenario with an origin has lat, lon", r)

    r = api.get("/v1/jobs/%s/result.svg?uav=alpha" % geo)
    check(r.status == 400 and r.json()["errors"][0]["parameter"] == "uav",
          "?uav= of a plan that is no fleet's is 400 naming uav", r)
    check_fleet(fleet)

    for bad in ("tolerance_m=0", "tolerance_m=abc", "speed_step_mps=-1"):
        r = direct.get("/v1/jobs/%s/result.qgc-plan?%s" % (geo, bad))
        check(r.status == 400 and r.json()["errors"][0]["parameter"] == bad.split("=")[0],
              "?%s is 400 naming the parameter" % bad, r)
finally:
    svc.close()
checks.exit()

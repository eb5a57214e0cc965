#!/usr/bin/env bash
# Every example of examples/, solved, exported as qgc-plan, mavlink-wpl, kml and svg: the
# .plan passes QGroundControl's structural checks (required keys, item ids in sequence,
# doJumpIds that exist, MAVLink common commands only, DO_JUMP counts = laps - 1), the WPL file
# holds the same items, the KML and the SVG are well-formed XML (parsed by expat), the
# waypoints keep the track within the tolerance, the GeoJSON is valid RFC 7946 (@placemarkio/check-geojson, from
# node_modules/) with each leg's own energy, and `buoyplan check` of the plan
# gives back its energy (a cyclical plan's: the mission's, all laps). A fleet example's plan is
# checked so aircraft by aircraft (--uav), and as a whole in GeoJSON, SVG and KML. An example without an
# origin is given one, and every example runs with no wall clock limit, so that a loaded
# machine cannot stop a solve early with a partial iterate.
# Solves two at a time: about two minutes on two cores.
#   BUOYPLAN=path/to/buoyplan bash tests/examples_formats_test.sh SOURCE_DIR
set -u
src=${1:?usage: BUOYPLAN=path/to/buoyplan bash tests/examples_formats_test.sh SOURCE_DIR}
bin=${BUOYPLAN:?set BUOYPLAN to the buoyplan binary}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

solve_one() {  # scenario -> $work/NAME.plan.json, with an origin when it had none
  local name
  name=$(basename "$1" .json)
  python3 -c "import json, sys
s = json.load(open(sys.argv[1])); s.setdefault('origin', {'lat': 54.32, 'lon': 10.14})
s.setdefault('solver', {})['time_limit_s'] = 3600
json.dump(s, open(sys.argv[2], 'w'))" "$1" "$work/$name.json"
  "$bin" solve "$work/$name.json" -o "$work/$name.plan.json" 2>/dev/null
  echo "$name $?" >>"$work/solved"
}
export -f solve_one
export bin work
ls "$src"/examples/*.json | xargs -P 2 -I{} bash -c 'solve_one {}'

# One flight's plan ($2, of scenario $3) as NAME ($1): every format rendered, the plan's energy
# given back by `buoyplan check`, the GeoJSON's legs summing to it, the mission formats'
# structure. Sets ok=0 on any failure.
check_flight() {
  local name=$1 plan=$2 scenario=$3
  for fmt in qgc-plan mavlink-wpl kml geojson svg csv; do
    "$bin" render "$plan" --format $fmt -o "$work/$name.$fmt" 2>"$work/err" || {
      echo "FAIL $name: render $fmt"; cat "$work/err"; ok=0; }
  done
  "$bin" check "$scenario" "$plan" >"$work/$name.check.json" 2>/dev/null
  python3 - "$plan" "$work/$name.check.json" <<'PY' || ok=0
import json, sys
plan = json.load(open(sys.argv[1]))
check = json.load(open(sys.argv[2]))
e, c = plan["energy_J"], check["energy_J"]
assert abs(e - c) <= 1e-6 * abs(e), "check says %s J, the plan %s J" % (c, e)
assert check.get("laps", 1) == plan.get("laps", 1) and check["duration_s"] == plan["duration_s"]
PY
  python3 - "$plan" "$work/$name.geojson" <<'PY' || ok=0
import json, sys
plan, g = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
legs = [f["properties"] for f in g["features"] if f["geometry"]["type"] == "LineString"]
total = sum(l["energy_J"] for l in legs)
assert abs(total - plan["energy_J"]) <= 1e-6 * plan["energy_J"], (total, plan["energy_J"])
if len(legs) > 1:
    assert len({l["energy_J"] for l in legs}) > 1, "every leg carries the same energy"
PY
  python3 - "$plan" "$work/$name.qgc-plan" "$work/$name.mavlink-wpl" "$work/$name.kml" <<'PY' ||
import json, sys, xml.dom.minidom
plan, f = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for key in ("fileType", "version", "groundStation", "mission", "geoFence", "rallyPoints"):
    assert key in f, key
assert f["fileType"] == "Plan" and f["version"] == 1 and f["groundStation"] == "QGroundControl"
m = f["mission"]
for key in ("version", "firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed",
            "plannedHomePosition", "items"):
    assert key in m, key
assert m["version"] == 2 and m["vehicleType"] == 1 and len(m["plannedHomePosition"]) == 3
items = m["items"]
assert items and [i["doJumpId"] for i in items] == list(range(1, len(items) + 1))
ids = {i["doJumpId"] for i in items}
common = {16: "NAV_WAYPOINT", 177: "DO_JUMP", 178: "DO_CHANGE_SPEED"}
for i in items:
    assert i["type"] == "SimpleItem" and i["autoContinue"] is True and len(i["params"]) == 7
    assert i["command"] in common, i["command"]
    if i["command"] == 16:
        assert i["frame"] == 3 and i["Altitude"] == plan["params"]["altitude_m"]
        assert -90 <= i["params"][4] <= 90 and -180 <= i["params"][5] <= 180
    if i["command"] == 177:
        assert i["params"][0] in ids and i["params"][0] < i["doJumpId"]
legs = plan.get("legs") or [plan]
laps = [l.get("laps", 1) - 1 for l in legs if l.get("laps", 1) > 1]
assert [int(i["params"][1]) for i in items if i["command"] == 177] == laps
rows = open(sys.argv[3]).read().splitlines()
assert rows[0] == "QGC WPL 110" and len(rows) == len(items) + 2
for row, item in zip(rows[2:], items):
    fields = row.split("\t")
    assert len(fields) == 12 and int(fields[3]) == item["command"], row
xml.dom.minidom.parse(sys.argv[4])
svg = xml.dom.minidom.parse(sys.argv[4][: -len("kml")] + "svg").documentElement
assert svg.tagName == "svg" and svg.namespaceURI == "http://www.w3.org/2000/svg", svg.tagName
report = f["buoyplan"]
assert report["max_deviation_m"] <= report["tolerance_m"], report["max_deviation_m"]
print("ok   %s: %d items, %d waypoints, largest deviation %.2f m" % (
    sys.argv[1].split("/")[-1], len(items), f["buoyplan"]["waypoints"],
    f["buoyplan"]["max_deviation_m"]))
PY
    ok=0
}

# A fleet plan ($2) as NAME ($1): each aircraft's flight checked as a plan of its own (its
# tour plan document, checked against the scenario it echoes), and the whole fleet as GeoJSON
# (a feature per aircraft, its energy its part's, summing to the fleet's), SVG and KML (one
# Folder per aircraft). Sets ok=0 on any failure.
check_fleet() {
  local name=$1 plan=$2 uav
  for uav in $(python3 -c "import json, sys
print(' '.join(a['uav'] for a in json.load(open(sys.argv[1]))['fleet'] if a['plan']))" "$plan"); do
    "$bin" render "$plan" --uav "$uav" --format json -o "$work/$name.$uav.plan.json" || {
      echo "FAIL $name: render json --uav $uav"; ok=0; continue; }
    python3 -c "import json, sys
p = json.load(open(sys.argv[1]))
json.dump({k: p[k] for k in ('buoys', 'wind', 'params', 'mission', 'origin')}, open(sys.argv[2], 'w'))" \
      "$work/$name.$uav.plan.json" "$work/$name.$uav.json"
    check_flight "$name.$uav" "$work/$name.$uav.plan.json" "$work/$name.$uav.json"
  done
  for fmt in geojson svg kml; do
    "$bin" render "$plan" --format $fmt -o "$work/$name.$fmt" 2>"$work/err" || {
      echo "FAIL $name: render $fmt of the fleet"; cat "$work/err"; ok=0; }
  done
  python3 - "$plan" "$work/$name.geojson" "$work/$name.svg" "$work/$name.kml" <<'PY' || ok=0
import json, sys, xml.dom.minidom
plan, g = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
parts = {a["uav"]: a for a in plan["fleet"]}
aircraft = [f["properties"] for f in g["features"] if f["properties"]["kind"] != "buoy"]
assert sorted(a["uav"] for a in aircraft) == sorted(parts), aircraft  # idle ones where they stay
for a in aircraft:
    assert a["energy_J"] == parts[a["uav"]]["energy_J"], a
total = sum(a["energy_J"] for a in aircraft)
assert abs(total - plan["energy_J"]) <= 1e-6 * plan["energy_J"], (total, plan["energy_J"])
for f in g["features"]:
    if f["properties"]["kind"] == "buoy":
        uav = f["properties"]["uav"]
        assert f["properties"]["id"] in parts[uav]["buoys"], f["properties"]
svg = xml.dom.minidom.parse(sys.argv[3]).documentElement
assert svg.tagName == "svg", svg.tagName
kml = xml.dom.minidom.parse(sys.argv[4])
names = [f.getElementsByTagName("name")[0].firstChild.data
         for f in kml.getElementsByTagName("Folder")]
assert all(names.count(uav) == 1 for uav in parts), names
print("ok   %s: a fleet of %d, %.1f kJ" % (sys.argv[1].split("/")[-1], len(parts),
                                          plan["energy_J"] / 1e3))
PY
}

failed=0
while read -r name code; do
  if [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; then  # 3: a result that is not a plan to fly
    echo "FAIL $name: solve exited $code"; failed=$((failed + 1)); continue
  fi
  plan="$work/$name.plan.json"
  ok=1
  if python3 -c "import json, sys; sys.exit(0 if 'fleet' in json.load(open(sys.argv[1])) else 1)" \
    "$plan"; then
    check_fleet "$name" "$plan"
    [ $ok -eq 1 ] || { echo "FAIL $name"; failed=$((failed + 1)); }
    continue
  fi
  if ! python3 -c "import json, sys; sys.exit(0 if json.load(open(sys.argv[1]))['trajectory'] else 1)" \
    "$plan"; then
    echo "skip $name: its plan has no trajectory (exit $code, status $(python3 -c \
      "import json, sys; print(json.load(open(sys.argv[1]))['status'])" "$plan")): nothing to fly"
    continue
  fi
  check_flight "$name" "$plan" "$work/$name.json"
  [ $ok -eq 1 ] || { echo "FAIL $name"; failed=$((failed + 1)); }
done < <(sort "$work/solved")
# RFC 7946, by a checker of its own (it rejects, e.g., properties on a FeatureCollection).
NODE_PATH="$src/node_modules" node -e '
const { getIssues } = require("@placemarkio/check-geojson");
const fs = require("fs");
let bad = 0;
for (const file of process.argv.slice(1)) {
  const issues = getIssues(fs.readFileSync(file, "utf8"));
  if (issues.length) { bad++; console.log("FAIL " + file + ": " + JSON.stringify(issues)); }
}
console.log("ok   " + (process.argv.length - 1 - bad) + " GeoJSON files valid RFC 7946");
process.exit(bad ? 1 : 0);' "$work"/*.geojson || failed=$((failed + 1))
echo "$(wc -l <"$work/solved") examples, $failed failed"
[ "$failed" -eq 0 ]

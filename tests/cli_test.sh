#!/usr/bin/env bash
# End-to-end checks of the buoyplan command line: exit codes, error messages naming JSON
# pointers, and a solve whose plan the check command accepts.
#   BUOYPLAN=path/to/buoyplan bash tests/cli_test.sh SOURCE_DIR
set -u

src=${1:?usage: BUOYPLAN=path/to/buoyplan bash tests/cli_test.sh SOURCE_DIR}
bin=${BUOYPLAN:?set BUOYPLAN to the buoyplan binary}
example="$src/examples/chain_calm_200M.json"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

passed=0
failed=0
pass() { passed=$((passed + 1)); echo "ok   $1"; }
fail() { failed=$((failed + 1)); echo "FAIL $1"; sed 's/^/     stderr: /' "$work/err" | head -5; }

# run CMD...: runs it with stdout in $work/out and stderr in $work/err; sets $code.
run() { "$@" >"$work/out" 2>"$work/err"; code=$?; }

# expect NAME CODE [STDERR_TEXT]: the last run exited with CODE (and said STDERR_TEXT).
expect() {
  local name=$1 want=$2 text=${3:-}
  if [ "$code" -ne "$want" ]; then
    fail "$name (exit $code, expected $want)"
  elif [ -n "$text" ] && ! grep -qF -- "$text" "$work/err"; then
    fail "$name (stderr lacks: $text)"
  else
    pass "$name"
  fi
}

# py NAME SCRIPT FILE...: a python3 assertion script over JSON files (sys.argv[1:]).
py() {
  local name=$1 script=$2
  shift 2
  if python3 -c "import json, sys
docs = [json.load(open(f)) for f in sys.argv[1:]]
$script" "$@" 2>"$work/err"; then pass "$name"; else fail "$name"; fi
}

# --- command line ------------------------------------------------------------------------
run "$bin" --help
expect "--help exits 0" 0
grep -q "buoyplan solve" "$work/out" && pass "--help shows usage" || fail "--help shows usage"
run "$bin" --version
expect "--version exits 0" 0
run "$bin"
expect "no command exits 2" 2 "no command"
run "$bin" fly
expect "unknown command exits 2" 2 "unknown command"
run "$bin" solve
expect "solve without a file exits 2" 2
run "$bin" serve --help
expect "serve --help exits 0" 0
grep -q "BUOYPLAN_PORT" "$work/out" && pass "serve --help lists the variables" || fail "serve --help lists the variables"
head -1 "$work/out" | grep -q "^usage: buoyplan serve " && pass "serve --help has serve's usage line" \
  || fail "serve --help has serve's usage line"
run "$bin" worker --help
expect "worker --help exits 0" 0
head -1 "$work/out" | grep -q "^usage: buoyplan worker --store " && pass "worker --help has the worker's usage line" \
  || fail "worker --help has the worker's usage line"
run "$bin" serve --no-such-option
expect "serve with an unknown option exits 2" 2 "unknown option --no-such-option"
run "$bin" serve --port 99999
expect "serve with a bad port exits 2" 2 "port must be in [0, 65535]"

# A second server on a port that is already served must refuse to start (no SO_REUSEPORT).
port=$(python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
"$bin" serve --host 127.0.0.1 --port "$port" >"$work/first.log" 2>&1 &
first=$!
for _ in $(seq 50); do grep -q listening "$work/first.log" && break; sleep 0.1; done
run timeout 10 "$bin" serve --host 127.0.0.1 --port "$port"
expect "serve on a port already served exits 1" 1 "cannot listen on 127.0.0.1:$port"
kill "$first" 2>/dev/null; wait "$first" 2>/dev/null

# --- bad input ---------------------------------------------------------------------------
cat >"$work/bad_position.json" <<'EOF'
{"buoys": [{"position": [0, 0, 5], "data_bits": 2e8}],
 "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0]}}
EOF
run "$bin" solve "$work/bad_position.json"
expect "3-element position names its pointer" 2 \
  "error: /buoys/0/position: must be an array of 2 numbers"

cat >"$work/many_bad.json" <<'EOF'
{"buoys": [{"position": [0, 0], "data_bits": -1}],
 "mission": {"type": "transit", "start": [-600, 0], "end": [600, 0], "duration_s": 0},
 "params": {"vmax": 90}}
EOF
run "$bin" solve "$work/many_bad.json"
expect "negative data_bits reported" 2 "/buoys/0/data_bits"
grep -qF "/mission/duration_s" "$work/err" && grep -qF "/params/vmax" "$work/err" &&
  pass "every bad field reported" || fail "every bad field reported"

printf '{"buoys": [' >"$work/malformed.json"
run "$bin" solve "$work/malformed.json"
expect "malformed JSON exits 2" 2 "malformed JSON"
printf '{"buoys": [], "buoys": [{"id": "a", "position": [0, 0], "data_bits": 1e8}],
  "mission": {"type": "cyclical"}}' >"$work/twice.json"
run "$bin" solve "$work/twice.json"
expect "a key given twice exits 2, naming it" 2 "/buoys: this key is given twice in one object"
run "$bin" solve - <"$work/bad_position.json"
expect "stdin scenario is read" 2 "/buoys/0/position"
run "$bin" solve "$work/no_such_file.json"
expect "missing file exits 2" 2 "cannot read"

# --- solve, then check -------------------------------------------------------------------
run "$bin" solve "$example" -o "$work/plan.json" --progress
expect "solve of the example exits 0" 0
cp "$work/err" "$work/progress.txt"
py "the plan has a status, an energy and the mission's end points" '
p = docs[0]
assert p["status"] in ("optimal", "feasible", "time_limit"), p["status"]
assert p["energy_J"] >= 0 and p["violations"]["feasible"] is True
t = p["trajectory"]
assert len(t) == len(p["schedule"]) + 1 >= 2
near = lambda point, x, y: abs(point["x"] - x) < 1e-3 and abs(point["y"] - y) < 1e-3
assert near(t[0], -600, 0) and near(t[-1], 600, 0), (t[0], t[-1])
' "$work/plan.json"
if python3 -c "import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
assert lines and all(set(l) == {'phase', 'iteration', 'best_energy_J', 'elapsed_s'} for l in lines)
" "$work/progress.txt" 2>"$work/err"; then
  pass "--progress writes JSON lines"
else
  fail "--progress writes JSON lines"
fi
if python3 -c "import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
plan = json.load(open(sys.argv[2]))
bests = [l['best_energy_J'] for l in lines if l['best_energy_J'] is not None]
assert lines[-2]['best_energy_J'] is not None, 'no best energy before the last line'
assert all(b <= a for a, b in zip(bests, bests[1:])), bests
assert lines[-1]['phase'] == 'done' and lines[-1]['best_energy_J'] == plan['energy_J'], lines[-1]
for key in ('iteration', 'elapsed_s'):
    assert all(b[key] >= a[key] for a, b in zip(lines, lines[1:])), [l[key] for l in lines]
" "$work/progress.txt" "$work/plan.json" 2>"$work/err"; then
  pass "--progress gives a best energy before the end, never rising, ending at the plan's"
else
  fail "--progress gives a best energy before the end, never rising, ending at the plan's"
fi

run "$bin" check "$example" "$work/plan.json"
expect "check of the solved plan exits 0" 0
cp "$work/out" "$work/evaluation.json"
py "check agrees with the plan's energy" '
p, e = docs
assert e["feasible"] is True
assert abs(e["energy_J"] - p["energy_J"]) <= 1e-9 * max(1.0, abs(p["energy_J"]))
' "$work/plan.json" "$work/evaluation.json"

python3 -c "import json, sys
p = json.load(open(sys.argv[1])); p['trajectory'][1]['x'] += 50.0
json.dump(p, open(sys.argv[2], 'w'))" "$work/plan.json" "$work/moved.json" 2>"$work/err"
run "$bin" check "$example" "$work/moved.json"
expect "check of a tampered plan exits 3" 3

python3 -c "import json, sys
p = json.load(open(sys.argv[1])); p['trajectory'][3]['vx'] = 'fast'
json.dump(p, open(sys.argv[2], 'w'))" "$work/plan.json" "$work/typed.json" 2>"$work/err"
run "$bin" check "$example" "$work/typed.json"
expect "check of a broken plan names its pointer" 2 "/trajectory/3/vx"

# --- a cyclical plan's entry leg: flown, counted and checked (issue 21) ----------------
python3 -c "import json, sys
s = json.load(open(sys.argv[1])); s['mission']['start'] = [-800, -300]
json.dump(s, open(sys.argv[2], 'w'))" "$src/examples/cyclical_6G_wind10_M15_eight.json" \
  "$work/entered.json" 2>"$work/err"
run "$bin" solve "$work/entered.json" -o "$work/entered_plan.json"
expect "solve of a cyclical mission with a start exits 0" 0
run "$bin" check "$work/entered.json" "$work/entered_plan.json"
expect "check of its plan exits 0" 0
cp "$work/out" "$work/entered_check.json"
py "its totals are the entry plus the laps, and check finds the same" '
p, c = docs
e, lap, M = p["entry"], p["lap"], p["laps"]
assert e["violations"]["feasible"] and e["energy_J"] < 8000, e["energy_J"]
near = lambda a, b: abs(a - b) <= 1e-9 * abs(b)
assert near(p["energy_J"], e["energy_J"] + M * lap["energy_J"]), p["energy_J"]
assert near(p["duration_s"], e["duration_s"] + M * lap["duration_s"])
assert near(p["lower_bound_J"], e["lower_bound_J"] + M * lap["lower_bound_J"])
assert near(p["collected_bits"][0], e["collected_bits"][0] + M * lap["collected_bits"][0])
assert near(c["energy_J"], p["energy_J"]) and c["entry"]["feasible"], c
' "$work/entered_plan.json" "$work/entered_check.json"
python3 -c "import json, sys
p = json.load(open(sys.argv[1])); point = p['entry']['trajectory'][5]
point['vx'] *= 0.2; point['vy'] *= 0.2
json.dump(p, open(sys.argv[2], 'w'))" "$work/entered_plan.json" "$work/slow_entry.json" 2>"$work/err"
run "$bin" check "$work/entered.json" "$work/slow_entry.json"
expect "check of a plan whose entry flies below V* exits 3" 3
python3 -c "import json, sys
p = json.load(open(sys.argv[1])); del p['entry']
json.dump(p, open(sys.argv[2], 'w'))" "$work/entered_plan.json" "$work/no_entry.json" 2>"$work/err"
run "$bin" check "$work/entered.json" "$work/no_entry.json"
expect "check of a plan that does not fly from the start exits 3" 3

# --- render: the formats of the registry ------------------------------------------------
run "$bin" render "$work/plan.json" --format csv -o "$work/plan.csv"
expect "render --format csv exits 0" 0
head -1 "$work/plan.csv" | grep -q '^t,x,y,' && pass "render writes the csv header" ||
  fail "render writes the csv header"
run "$bin" render "$work/plan.json" --format pdf
expect "render of an unknown format lists the registry's" 2 \
  "--format must be json, geojson, csv, svg, qgc-plan, mavlink-wpl or kml"
run "$bin" render "$work/plan.json" --format geojson
expect "geojson of a plan without origin names /origin" 2 "/origin"
run "$bin" render --format csv
expect "render without a plan says it needs one" 2 "render needs a PLAN file"
run "$bin" --help
grep -qF -- "--format json|geojson|csv|svg|qgc-plan|mavlink-wpl|kml" "$work/out" &&
  pass "--help lists every format" || fail "--help lists every format"
for fmt in qgc-plan mavlink-wpl kml; do
  run "$bin" render "$work/plan.json" --format $fmt
  expect "$fmt of a plan without origin names /origin" 2 "/origin"
done
python3 -c "import json, sys
p = json.load(open(sys.argv[1])); p['origin'] = {'lat': 54.32, 'lon': 10.14}
json.dump(p, open(sys.argv[2], 'w'))" "$work/plan.json" "$work/geo_plan.json" 2>"$work/err"
run "$bin" render "$work/geo_plan.json" --format qgc-plan -o "$work/plan.plan" --tolerance-m 2
expect "qgc-plan of a plan with an origin exits 0" 0 "tolerance 2 m, largest deviation"
py "the .plan has QGC's keys and the report in its comments" '
f = docs[0]
assert f["fileType"] == "Plan" and f["mission"]["vehicleType"] == 1, f.keys()
items = f["mission"]["items"]
assert [i["doJumpId"] for i in items] == list(range(1, len(items) + 1))
assert f["buoyplan"]["tolerance_m"] == 2 and f["buoyplan"]["max_deviation_m"] <= 2
assert f["buoyplan"]["waypoints"] == sum(i["command"] == 16 for i in items) >= 2
' "$work/plan.plan"
run "$bin" render "$work/geo_plan.json" --format mavlink-wpl
expect "mavlink-wpl exits 0" 0 "waypoints: "
head -1 "$work/out" | grep -qx "QGC WPL 110" && pass "mavlink-wpl starts QGC WPL 110" ||
  fail "mavlink-wpl starts QGC WPL 110"
run "$bin" render "$work/geo_plan.json" --format kml
expect "kml exits 0" 0
grep -q "relativeToGround" "$work/out" && pass "kml flies relative to the ground" ||
  fail "kml flies relative to the ground"
run "$bin" render "$work/geo_plan.json" --format qgc-plan --tolerance-m 0
expect "a tolerance of 0 is refused, named" 2 "tolerance_m must be"
run "$bin" render "$work/geo_plan.json" --format csv
head -1 "$work/out" | grep -q ",lat,lon" && pass "csv of a plan with an origin has lat, lon" ||
  fail "csv of a plan with an origin has lat, lon"

# Issue 21: the small fixed wing in 10 m/s wind finds no lap; its plan has no trajectory, and
# geojson and kml of it exited 0 (a LineString of no positions; "nan Mbit", "flown 15 times").
python3 -c "import json, sys
s = json.load(open(sys.argv[1])); s['wind']['speed'] = 10
json.dump(s, open(sys.argv[2], 'w'))" "$src/examples/small_fixed_wing_6G_wind5_M15.json" \
  "$work/stormy.json" 2>"$work/err"
run "$bin" solve "$work/stormy.json" -o "$work/nothing.json"
expect "a solve with nothing to fly exits 3" 3
py "a plan with nothing to fly has no energy, duration or lower bound" '
p = docs[0]
assert p["status"] == "failed" and p["trajectory"] == [], p["status"]
for figures in (p, p["lap"]):
    assert [figures[k] for k in ("energy_J", "duration_s", "lower_bound_J")] == [None] * 3
' "$work/nothing.json"
for fmt in geojson csv svg qgc-plan mavlink-wpl kml; do
  run "$bin" render "$work/nothing.json" --format $fmt -o "$work/nothing.$fmt"
  expect "$fmt of a plan with nothing to fly exits 3, saying why" 3 \
    "/trajectory: has no points: the failed plan has nothing to fly: failed (not proven"
  [ -s "$work/nothing.$fmt" ] && fail "$fmt of a plan with nothing to fly writes nothing"
done
run "$bin" render "$work/nothing.json" --format json
expect "json of a plan with nothing to fly is the plan itself" 0

# --- simulate: one flight of a plan's track (issue 24) ------------------------------------
run "$bin" simulate "$example" "$work/plan.json"
expect "simulate in the planned wind exits 0" 0
cp "$work/out" "$work/flown.json"
py "the planned wind flies the plan: its energy and bits, no breach" '
p, f = docs
assert f["wind"] == {"mean": p["wind"]["velocity"], "source": "planned"}, f["wind"]
assert f["completed"] is True and f["breaches"] == [], f["breaches"]
assert abs(f["energy_J"] - p["energy_J"]) <= 1e-6 * p["energy_J"], (f["energy_J"], p["energy_J"])
for b, planned in zip(f["buoys"], p["collected_bits"]):
    assert abs(b["collected_bits"] - planned) <= 1e-6 * planned, (b, planned)
assert f["trajectory"][0]["t"] == 0 and len(f["trajectory"]) >= len(p["trajectory"])
' "$work/plan.json" "$work/flown.json"
run "$bin" simulate "$example" "$work/plan.json" --wind 6,0
expect "a tailwind the plan did not expect leaves data short: exit 3" 3
py "the faster flight is shorter and short of data" '
p, f = docs
assert f["wind"] == {"mean": [6, 0], "source": "given"}, f["wind"]
assert f["duration_s"] < p["duration_s"] and f["outcome"]["data_shortfall"] is True
assert f["buoys"][0]["fraction"] < 1 - 1e-4
' "$work/plan.json" "$work/out"
run "$bin" simulate "$example" "$work/plan.json" --wind 6,0 --format svg
grep -q "Flown track over the planned one" "$work/out" && grep -q "</svg>" "$work/out" &&
  pass "simulate --format svg draws the flown track over the planned" ||
  fail "simulate --format svg draws the flown track over the planned"
run "$bin" simulate "$example" "$work/plan.json" --wind 6
expect "simulate --wind needs E,N" 2 "--wind must be E,N"
run "$bin" simulate "$example" "$work/plan.json" --seed 4
expect "simulate --seed needs the scenario's uncertainty" 2 "wind.uncertainty"
run "$bin" simulate "$example" "$work/plan.json" --seed 4 --wind 1,1
expect "simulate takes one wind" 2 "--wind and --seed"
run "$bin" simulate "$example" "$work/plan.json" --format kml
expect "simulate --format is json or svg" 2 "--format must be json or svg"
run "$bin" simulate "$example"
expect "simulate needs both files" 2 "simulate needs SCENARIO and PLAN"
run "$bin" simulate "$example" "$work/typed.json"
expect "simulate of a broken plan names its pointer" 2 "/trajectory/3/vx"

# --- risk: a scenario with wind uncertainty (issue 24) ------------------------------------
python3 -c "import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault('wind', {'velocity': [0, 0]})['uncertainty'] = {'std_mps': 2, 'gust_std_mps': 1, 'gust_time_s': 5}
s['solver'] = dict(s.get('solver', {}), risk={'samples': 50, 'seed': 3})
json.dump(s, open(sys.argv[2], 'w'))" "$example" "$work/uncertain.json" 2>"$work/err"
run "$bin" solve "$work/uncertain.json" -o "$work/uncertain_plan.json"
expect "solve of a scenario with wind uncertainty exits 0" 0
run "$bin" check "$work/uncertain.json" "$work/uncertain_plan.json"
cp "$work/out" "$work/uncertain_check.json"
py "check gives the plan's risk, the same draws" '
p, c = docs
assert p["risk"]["samples"] == 50 and p["risk"]["seed"] == 3, p["risk"]
assert c["risk"] == p["risk"], (c["risk"], p["risk"])
' "$work/uncertain_plan.json" "$work/uncertain_check.json"
run "$bin" simulate "$work/uncertain.json" "$work/uncertain_plan.json" --seed 9
cp "$work/out" "$work/drawn.json"
run "$bin" simulate "$work/uncertain.json" "$work/uncertain_plan.json" --seed 9
py "simulate --seed flies one draw of the uncertainty, the same each time" '
a, b = docs
assert a["wind"]["source"] == "drawn" and a == b
' "$work/drawn.json" "$work/out"

# --- replan: the rest of a cyclical mission from a state on its track (issue 25) ---------
eight="$src/examples/cyclical_6G_wind10_M15_eight.json"
run "$bin" solve "$eight" -o "$work/eight.json"
expect "solve of the 8-shape exits 0" 0
python3 -c "import json, sys
p = json.load(open(sys.argv[1]))
points, wind = p['trajectory'], p['wind']['velocity']
point = points[len(points) // 2]
state = {'position': [point['x'], point['y']], 'lap': 8,
         'velocity': [point['vx'] + wind[0], point['vy'] + wind[1]],
         'time_s': 7 * points[-1]['t'] + point['t'],
         'collected_bits': [b['data_bits'] / 2 for b in p['buoys']]}
json.dump({'state': state, 'wind': {'mavlink': 'WIND', 'direction_deg': 180, 'speed': 10.5}},
          open(sys.argv[2], 'w'))" "$work/eight.json" "$work/state.json" 2>"$work/err"
run "$bin" replan "$eight" "$work/eight.json" "$work/state.json"
expect "replan of a mid-lap state exits 0" 0
py "replan answers the rest from the state, in the measured wind" '
s, r = docs
assert r["replan"]["from_time_s"] == s["state"]["time_s"] and r["replan"]["lap"] == 8
assert abs(r["replan"]["wind"][1] - 10.5) < 1e-12, r["replan"]
assert r["entry"]["trajectory"][0]["x"] == s["state"]["position"][0]
assert s["state"]["collected_bits"][0] + r["collected_bits"][0] >= (1 - 1e-4) * 6e9
' "$work/state.json" "$work/out"
run "$bin" replan "$eight" "$work/eight.json" "$work/state.json" --format qgc-plan
py "replan --format qgc-plan is a QGroundControl plan" '
assert docs[0]["fileType"] == "Plan" and docs[0]["mission"]["items"]
' "$work/out"
python3 -c "import json, sys
r = json.load(open(sys.argv[1])); r['state']['collected_bits'] = [1, 2]
json.dump(r, open(sys.argv[2], 'w'))" "$work/state.json" "$work/bad_state.json" 2>"$work/err"
run "$bin" replan "$eight" "$work/eight.json" "$work/bad_state.json"
expect "replan names a bad field of the state" 2 "bad_state.json: /state/collected_bits:"
run "$bin" replan "$eight" "$work/eight.json" "$work/state.json" --format nope
expect "replan --format is one of render's" 2 "--format must be"
run "$bin" replan "$eight" "$work/eight.json"
expect "replan needs three files" 2 "replan needs SCENARIO, PLAN and STATE"

# --- simulate --episodes: the closed loop, open and online (issue 25) ---------------------
python3 -c "import json, sys
s = json.load(open(sys.argv[1]))
s['wind']['uncertainty'] = {'std_mps': 2, 'gust_std_mps': 1, 'gust_time_s': 5}
json.dump(s, open(sys.argv[2], 'w'))" "$eight" "$work/eight_uncertain.json" 2>"$work/err"
run "$bin" simulate "$work/eight_uncertain.json" "$work/eight.json" --episodes 6 --seed 5
expect "simulate --episodes flies the episodes open loop by default" 0
cp "$work/out" "$work/open_episodes.json"
run "$bin" simulate "$work/eight_uncertain.json" "$work/eight.json" --episodes 6 --seed 5 \
  --policy online
expect "simulate --policy online flies the episodes re-planned" 0
cp "$work/out" "$work/online_episodes.json"
py "the online episodes meet the open ones' winds, re-plan, and bring the data in" '
o, n = docs
assert o["policy"] == "open" and n["policy"] == "online" and o["seed"] == n["seed"] == 5
assert [e["mean_wind"] for e in o["episodes"]] == [e["mean_wind"] for e in n["episodes"]]
assert all(e["replans"] == 0 for e in o["episodes"])
assert all(e["replans"] >= 1 and e["data_in"] for e in n["episodes"]), n["episodes"]
assert n["summary"]["samples"] == 6 and n["summary"]["data_in"]["value"] == 1
' "$work/open_episodes.json" "$work/online_episodes.json"
run "$bin" simulate "$work/eight_uncertain.json" "$work/eight.json" --episodes 3 --format svg
grep -q "Energy of each episode" "$work/out" && grep -q "</svg>" "$work/out" &&
  pass "simulate --episodes --format svg draws the distributions" ||
  fail "simulate --episodes --format svg draws the distributions"
run "$bin" simulate "$work/eight_uncertain.json" "$work/eight.json" --episodes 0
expect "simulate --episodes is at least 1" 2 "--episodes must be an integer in [1, 100000]"
run "$bin" simulate "$work/eight_uncertain.json" "$work/eight.json" --policy sometimes
expect "simulate --policy is open or online" 2 "--policy must be open or online"
run "$bin" simulate "$work/eight_uncertain.json" "$work/eight.json" --episodes 2 --wind 1,1
expect "episodes draw their own winds" 2 "--wind and --episodes"
run "$bin" simulate "$work/uncertain.json" "$work/uncertain_plan.json" --policy online
expect "the online policy needs a cyclical plan" 2 "not cyclical"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

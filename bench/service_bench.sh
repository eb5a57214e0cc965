#!/usr/bin/env bash
# Benchmark of the HTTP service with wrk, against 127.0.0.1 only, bounded in time (about
# three minutes). Not a test: it prints numbers (docs/service.md holds a run).
#   bench/service_bench.sh            (builds nothing: run `make build` first)
#   BUOYPLAN=path/to/buoyplan DURATION=10 STORES="memory redis" bench/service_bench.sh
# For each store (memory, then a redis-server of its own on a free port, AOF on):
# 1. GET /healthz and GET /v1/jobs/{id}: throughput and latency percentiles.
# 2. POST /v1/jobs of a small scenario at about 500 req/s until well past the queue limit:
#    every 202 must become a job that ends, every other answer must be 503 queue-full.
# Then bench/fleet_bench.py: dispatch latency (submit -> a worker starts it) of both
# stores, and the time from kill -9 of a worker to its job running again elsewhere.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUOYPLAN:-$root/build/buoyplan}"
duration="${DURATION:-10}"      # seconds of each GET run
post_seconds="${POST_SECONDS:-4}"
queue_depth="${QUEUE_DEPTH:-300}"
connections="${CONNECTIONS:-16}"
stores="${STORES:-memory redis}"
work="$(mktemp -d)"
server_pid=""
redis_pid=""
stop_server() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid"; wait "$server_pid" 2>/dev/null || true
  fi
  server_pid=""
}
cleanup() {
  stop_server
  if [ -n "$redis_pid" ]; then
    kill -TERM "$redis_pid" 2>/dev/null; wait "$redis_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

if ! command -v wrk >/dev/null 2>&1; then
  echo "wrk is missing: installing the Debian package"
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk
  else
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk
  fi
fi
[ -x "$bin" ] || { echo "error: $bin not found: run make build" >&2; exit 1; }

# A redis-server of the bench's own: free port, its folder in $work, AOF as in compose.
start_redis() {
  local rport
  rport=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])')
  mkdir -p "$work/redis"
  redis-server --bind 127.0.0.1 --port "$rport" --dir "$work/redis" --appendonly yes \
    --appendfsync everysec --save '' >"$work/redis/log" 2>&1 &
  redis_pid=$!
  for _ in $(seq 100); do redis-cli -p "$rport" ping >/dev/null 2>&1 && break; sleep 0.1; done
  redis_url="redis://127.0.0.1:$rport"
}

bench_store() {
store_url=$1
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
base="http://127.0.0.1:$port"
"$bin" serve --host 127.0.0.1 --port "$port" --queue-depth "$queue_depth" \
  --store-capacity 20000 --result-cache 0 --log-format json --store "$store_url" \
  2>"$work/server.log" &
server_pid=$!
for _ in $(seq 100); do curl -sf "$base/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
echo
echo "== store $store_url"
echo "buoyplan $("$bin" --version | cut -d' ' -f2) on $base: $(nproc) cores, workers $(nproc), queue depth $queue_depth"
echo "wrk $(wrk -v 2>&1 | head -1 | cut -d' ' -f2), $connections connections, 2 threads, ${duration} s per GET run"

scenario="$root/examples/chain_calm_200M.json"
job=$(curl -sf -X POST -H 'Content-Type: application/json' --data-binary @"$scenario" "$base/v1/jobs" |
      python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
curl -sf "$base/v1/jobs/$job?wait=30" >/dev/null

# Requests/s, p50 and p99 (ms) from `wrk --latency` output, and non-2xx answers.
summarise() {
  python3 - "$1" "$2" <<'EOF'
import re, sys
label, path = sys.argv[1], sys.argv[2]
text = open(path).read()
def ms(v, unit):
    return float(v) * {"us": 1e-3, "ms": 1.0, "s": 1e3}[unit]
pct = {p: ms(v, u) for p, v, u in re.findall(r"^\s+(50|75|90|99)%\s+([\d.]+)(us|ms|s)", text, re.M)}
rps = float(re.search(r"Requests/sec:\s+([\d.]+)", text).group(1))
total = int(re.search(r"(\d+) requests in", text).group(1))
bad = re.search(r"Non-2xx or 3xx responses: (\d+)", text)
errors = re.search(r"Socket errors: (.*)", text)
print("%-28s %8.0f req/s  p50 %6.3f ms  p99 %6.3f ms  requests %d  non-2xx %s%s" % (
    label, rps, pct.get("50", float("nan")), pct.get("99", float("nan")), total,
    bad.group(1) if bad else 0, ("  socket errors: " + errors.group(1)) if errors else ""))
EOF
}

# At the target rate and a little more (each connection waits 7 ms between requests: with 16
# connections about 2200 req/s), then flat out.
cat >"$work/paced.lua" <<EOF
function delay() return $((1000 * connections / 2200)) end
EOF
for path in /healthz "/v1/jobs/$job"; do
  label="GET ${path/$job/{id\}}"
  wrk -t2 -c"$connections" -d"${duration}s" --latency -s "$work/paced.lua" "$base$path" >"$work/paced.txt"
  summarise "$label paced" "$work/paced.txt"
  wrk -t2 -c"$connections" -d"${duration}s" --latency "$base$path" >"$work/flat.txt"
  summarise "$label flat out" "$work/flat.txt"
done

# POST at ~500 req/s: 10 connections, each waiting 18 ms between requests; every request a
# different scenario (data_bits), so that each accepted one is a real solve.
cat >"$work/post.lua" <<EOF
local body = [[$(python3 -c "import json; print(json.dumps(json.load(open('$scenario'))))")]]
local threads = {}
local counter = 0
function setup(thread)
  thread:set("tid", #threads)
  table.insert(threads, thread)
end
function init(args)
  accepted, full, other = 0, 0, 0
end
function delay() return 18 end
function request()
  counter = counter + 1
  local bits = 200000000 + 10 * (tid * 1000000 + counter)  -- +- 0.01 %: a small solve each
  local b = body:gsub("200000000%.0", string.format("%d", bits))
  return wrk.format("POST", "/v1/jobs", {["Content-Type"] = "application/json"}, b)
end
function response(status, headers, body)
  if status == 202 then accepted = accepted + 1
  elseif status == 503 then full = full + 1
  else other = other + 1 end
end
function done(summary, latency, requests)
  local a, f, o = 0, 0, 0
  for _, t in ipairs(threads) do
    a = a + t:get("accepted"); f = f + t:get("full"); o = o + t:get("other")
  end
  io.write(string.format("POST_COUNTS %d %d %d\n", a, f, o))
end
EOF
wrk -t2 -c10 -d"${post_seconds}s" --latency -s "$work/post.lua" "$base" >"$work/post.txt"
summarise "POST /v1/jobs" "$work/post.txt"
read -r _ accepted full other < <(grep POST_COUNTS "$work/post.txt")
echo "POST answers: $accepted accepted (202), $full queue-full (503), $other other"

# No lost job: every accepted job ends; the server's counters agree with wrk's.
echo -n "draining the queue"
for _ in $(seq 300); do
  m=$(curl -sf "$base/metrics")
  queued=$(awk '/^buoyplan_jobs\{state="queued"\}/ {print $2}' <<<"$m")
  running=$(awk '/^buoyplan_jobs\{state="running"\}/ {print $2}' <<<"$m")
  [ "$queued" = "0" ] && [ "$running" = "0" ] && break
  echo -n "."; sleep 1
done
echo
m=$(curl -sf "$base/metrics")
submitted=$(awk '/^buoyplan_jobs_submitted_total / {print $2}' <<<"$m")
finished=$(awk '/^buoyplan_jobs_finished_total/ {s += $2} END {print s}' <<<"$m")
succeeded=$(awk '/^buoyplan_jobs_finished_total\{state="succeeded"\}/ {print $2}' <<<"$m")
rejected=$(awk '/^buoyplan_jobs_rejected_total\{reason="queue_full"\}/ {print $2}' <<<"$m")
echo "server: submitted $submitted (1 warm-up + POSTs), finished $finished, succeeded $succeeded, rejected queue_full ${rejected:-0}"
# wrk stops with a request in flight on some of its 10 connections: the server answered
# it (and counted it), wrk did not read the answer. Those are the only allowed difference.
unread=$(( (submitted - 1 - accepted) + (${rejected:-0} - full) ))
if [ "$finished" -eq "$submitted" ] && [ "$other" -eq 0 ] && [ "$submitted" -gt "$accepted" ] &&
   [ "${rejected:-0}" -ge "$full" ] && [ "$unread" -le 10 ]; then
  echo "no lost job: every 202 became a job that ended; every other answer was 503" \
       "($unread answered as wrk stopped, unread by it)"
else
  echo "MISMATCH: jobs were lost or answers were unexpected"; exit 1
fi
stop_server
}

# GET /v1/jobs/{id} flat out, memory and Redis in turns (3 runs each): on a shared machine
# the load of other processes changes from minute to minute, so the ratio of the two
# stores is measured under the same load.
side_by_side() {
  local pids=() bases=() label i
  for url in memory "$redis_url"; do
    local p
    p=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])')
    "$bin" serve --host 127.0.0.1 --port "$p" --workers 1 --log-format json --store "$url" \
      2>>"$work/side.log" &
    pids+=($!)
    for _ in $(seq 100); do curl -sf "http://127.0.0.1:$p/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
    local id
    id=$(curl -sf -X POST -H 'Content-Type: application/json' \
           --data-binary @"$root/examples/chain_calm_200M.json" "http://127.0.0.1:$p/v1/jobs" |
         python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
    curl -sf "http://127.0.0.1:$p/v1/jobs/$id?wait=60" >/dev/null
    bases+=("http://127.0.0.1:$p/v1/jobs/$id")
  done
  echo
  echo "== GET /v1/jobs/{id} flat out, memory and redis in turns ($connections connections, 5 s)"
  for i in 1 2 3; do
    for n in 0 1; do
      label=$([ $n = 0 ] && echo memory || echo redis)
      wrk -t2 -c"$connections" -d5s --latency "${bases[$n]}" >"$work/side.txt"
      summarise "round $i $label" "$work/side.txt" | tee -a "$work/side.sum"
    done
  done
  python3 - "$work/side.sum" <<'EOF2'
import re, statistics, sys
rates = {"memory": [], "redis": []}
for line in open(sys.argv[1]):
    m = re.match(r"round \d+ (\w+)\s+(\d+) req/s", line)
    if m:
        rates[m.group(1)].append(float(m.group(2)))
ratio = statistics.median(r / m for r, m in zip(rates["redis"], rates["memory"]))
print("redis / memory GET throughput, median of the 3 rounds: %.2f" % ratio)
EOF2
  kill -TERM "${pids[@]}"; wait "${pids[@]}" 2>/dev/null || true
}

for store in $stores; do
  if [ "$store" = redis ]; then start_redis; bench_store "$redis_url"; else bench_store memory; fi
done
[ -n "$redis_pid" ] && side_by_side
echo
echo "== dispatch and re-run (bench/fleet_bench.py)"
BUOYPLAN="$bin" python3 "$root/bench/fleet_bench.py"

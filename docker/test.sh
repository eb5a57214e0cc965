#!/usr/bin/env bash
# make docker-test: builds docker/Dockerfile and smoke-tests the image on this machine, with
# a Docker engine of its own and no registry:
# 1. the base image debian:bookworm-slim is made by debootstrap from the Debian mirror apt
#    uses, and imported (cached in the engine's data root: later runs skip it);
# 2. dockerd runs with --bridge=none --iptables=false, its own data and exec roots, and its
#    socket and pidfile in a temporary folder;
# 3. the image is built with --network host, and run with --network host on a free port;
# 4. the smoke test talks to 127.0.0.1 only: never to a container address;
# 5. docker/compose.yaml (Debian's docker-compose) runs redis, two API replicas and two
#    workers on free loopback ports: jobs submitted through one replica are read through the
#    other, a worker container is killed mid-job, and every job still ends;
# 6. containers and dockerd are stopped and the temporary folder removed, pass or fail.
# Environment: BUOYPLAN_DOCKER_CACHE (default /var/cache/buoyplan-docker) keeps the engine's
# data root between runs. Needs root.
set -euo pipefail
cd "$(dirname "$0")/.."

CACHE=${BUOYPLAN_DOCKER_CACHE:-/var/cache/buoyplan-docker}
IMAGE=buoyplan:test
BASE=debian:bookworm-slim
RUN_DIR=$(mktemp -d /tmp/buoyplan-docker.XXXXXX)
SOCKET=$RUN_DIR/docker.sock
DOCKER=(/usr/bin/docker -H "unix://$SOCKET")  # Debian's client, whatever is first on PATH
CONTAINER=buoyplan-test-$$
COMPOSE=(env DOCKER_HOST="unix://$SOCKET" docker-compose -f docker/compose.yaml
         -p "buoyplan-test-$$")
STARTED=$SECONDS
FAILED=0

step() { printf '\n== %s (%ds)\n' "$*" $((SECONDS - STARTED)); }
pass() { printf 'PASS %s\n' "$*"; }
fail() { printf 'FAIL %s\n' "$*"; FAILED=1; }

cleanup() {
  set +e
  if [ -S "$SOCKET" ]; then
    "${COMPOSE[@]}" down -v -t 5 >/dev/null 2>&1
    "${DOCKER[@]}" rm -f "$CONTAINER" >/dev/null 2>&1
    "${DOCKER[@]}" image prune -f >/dev/null 2>&1  # layers of earlier builds
  fi
  if [ -f "$RUN_DIR/dockerd.pid" ]; then
    local pid
    pid=$(cat "$RUN_DIR/dockerd.pid")
    kill "$pid" 2>/dev/null
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$pid" 2>/dev/null
  fi
  # dockerd leaves its default network namespace mounted in the exec root.
  awk -v dir="$RUN_DIR/" 'index($2, dir) == 1 {print $2}' /proc/mounts | sort -r \
    | xargs -r umount -l
  rm -rf "$RUN_DIR"
  printf '\ndocker-test: %s in %ds\n' "$([ "$FAILED" = 0 ] && echo passed || echo FAILED)" \
    $((SECONDS - STARTED))
}
trap cleanup EXIT

install_missing() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q 'install ok installed' \
      || missing+=("$p")
  done
  [ ${#missing[@]} = 0 ] && return
  echo "installing: ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The first Debian archive URL apt is configured with (deb822 or one-line sources).
debian_mirror() {
  local url
  url=$(grep -h -E '^(URIs:|deb )' /etc/apt/sources.list.d/*.sources /etc/apt/sources.list \
          2>/dev/null | grep -v security | grep -o -E 'https?://[^ ]+' | head -n 1)
  echo "${url:-http://deb.debian.org/debian}"
}

start_dockerd() {
  mkdir -p "$CACHE/data"
  echo '{}' > "$RUN_DIR/daemon.json"  # not /etc/docker/daemon.json
  dockerd --config-file "$RUN_DIR/daemon.json" --data-root "$CACHE/data" \
    --exec-root "$RUN_DIR/exec" --pidfile "$RUN_DIR/dockerd.pid" -H "unix://$SOCKET" \
    --bridge=none --iptables=false --ip-masq=false --userland-proxy=false \
    >"$RUN_DIR/dockerd.log" 2>&1 &
  for _ in $(seq 1 60); do
    "${DOCKER[@]}" version >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  tail -n 20 "$RUN_DIR/dockerd.log"
  return 1
}

make_base_image() {
  if "${DOCKER[@]}" image inspect "$BASE" >/dev/null 2>&1; then
    pass "base image $BASE cached ($(base_size))"
    return
  fi
  local root=$RUN_DIR/rootfs mirror
  mirror=$(debian_mirror)
  echo "debootstrap --variant=minbase bookworm from $mirror"
  debootstrap --variant=minbase bookworm "$root" "$mirror" >"$RUN_DIR/debootstrap.log" 2>&1 \
    || { tail -n 20 "$RUN_DIR/debootstrap.log"; return 1; }
  rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
  tar -C "$root" -c . | "${DOCKER[@]}" import --change 'CMD ["bash"]' - "$BASE" >/dev/null
  rm -rf "$root"
  pass "base image $BASE made by debootstrap ($(base_size))"
}

base_size() {
  "${DOCKER[@]}" image inspect -f '{{.Size}}' "$BASE" | awk '{printf "%.0f MB", $1 / 1e6}'
}

# The build stage is tagged too: the next run starts from its layers (packages, compile)
# instead of the pruning at exit removing them as dangling.
build_image() {
  for target in build runtime redis; do
    DOCKER_BUILDKIT=0 "${DOCKER[@]}" build --network host -f docker/Dockerfile \
      --target "$target" -t "$(case $target in build) echo "$IMAGE-build" ;;
                                  redis) echo buoyplan-redis:latest ;; *) echo "$IMAGE" ;; esac)" . \
      >>"$RUN_DIR/build.log" 2>&1 || return 1
  done
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])'
}

# curl at the service, 127.0.0.1 only. Prints the body; fails unless the status is $1.
http() {
  local expected=$1 method=$2 path=$3
  shift 3
  local out status
  out=$(curl -sS -m 60 -o "$RUN_DIR/body" -w '%{http_code}' -X "$method" "$@" \
          "http://127.0.0.1:$PORT$path") || return 1
  status=$out
  if [ "$status" != "$expected" ]; then
    echo "$method $path: HTTP $status, expected $expected: $(head -c 300 "$RUN_DIR/body")"
    return 1
  fi
  cat "$RUN_DIR/body"
}

json_field() { python3 -c "import json, sys; print(json.load(sys.stdin)$1)"; }

wait_until_listening() {
  for _ in $(seq 1 40); do
    [ "$("${DOCKER[@]}" inspect -f '{{.State.Running}}' "$CONTAINER" 2>/dev/null)" = true ] \
      || return 1
    curl -s -m 2 -o /dev/null "http://127.0.0.1:$PORT/healthz" && return 0
    sleep 0.5
  done
  return 1
}

wait_until_healthy() {
  for _ in $(seq 1 30); do
    case $("${DOCKER[@]}" inspect -f '{{.State.Health.Status}}' "$CONTAINER" 2>/dev/null) in
      healthy) return 0 ;;
      unhealthy) return 1 ;;
    esac
    sleep 1
  done
  return 1
}

smoke_test() {
  http 200 GET /healthz >/dev/null && pass "GET /healthz" || { fail "GET /healthz"; return; }
  local job id state=queued
  job=$(http 202 POST /v1/jobs -H 'Content-Type: application/json' \
          --data-binary @examples/chain_calm_200M.json) || { fail "POST /v1/jobs"; return; }
  id=$(json_field "['id']" <<<"$job")
  pass "POST /v1/jobs: job $id"
  for _ in $(seq 1 12); do
    state=$(http 200 GET "/v1/jobs/$id?wait=10" | json_field "['state']") || break
    case $state in succeeded | failed | cancelled) break ;; esac
  done
  [ "$state" = succeeded ] && pass "job $id succeeded" || { fail "job $id: $state"; return; }
  http 200 GET "/v1/jobs/$id/result" | json_field "['energy_J']" >/dev/null \
    && pass "GET result (json)" || fail "GET result (json)"
  http 200 GET "/v1/jobs/$id/result.svg" | grep -q '<svg' \
    && pass "GET result (svg)" || fail "GET result (svg)"
}

step "packages"
install_missing docker.io docker-compose debootstrap curl python3

step "dockerd (bridge none, no iptables, data root $CACHE/data)"
start_dockerd && pass "dockerd $("${DOCKER[@]}" version -f '{{.Server.Version}}')" \
  || { fail "dockerd did not start"; exit 1; }

step "base image"
make_base_image || { fail "base image"; exit 1; }

step "build $IMAGE (network host)"
build_image || { tail -n 30 "$RUN_DIR/build.log"; fail "build"; exit 1; }
echo "$(grep -c 'Using cache' "$RUN_DIR/build.log") of $(grep -c '^Step ' "$RUN_DIR/build.log") \
steps from the cache"
pass "build; image size $("${DOCKER[@]}" image inspect -f '{{.Size}}' "$IMAGE" \
  | awk '{printf "%.0f MB", $1 / 1e6}')"

step "image contents"
user=$("${DOCKER[@]}" run --rm --network none "$IMAGE" id -u) || true
[ "$user" != 0 ] && pass "runs as uid $user" || fail "runs as root"
"${DOCKER[@]}" run --rm -i --network none "$IMAGE" buoyplan solve - \
    <examples/chain_calm_200M.json | json_field "['status']" >"$RUN_DIR/status" \
  && pass "buoyplan solve in the image: $(cat "$RUN_DIR/status")" \
  || fail "buoyplan solve in the image"

step "service (network host, 127.0.0.1:PORT)"
PORT=$(free_port)
# The image's own CMD; on the host network it listens on loopback only.
"${DOCKER[@]}" run -d --name "$CONTAINER" --network host \
  -e BUOYPLAN_HOST=127.0.0.1 -e BUOYPLAN_PORT="$PORT" \
  --health-interval=1s --health-start-period=5s --health-retries=3 "$IMAGE" >/dev/null
if wait_until_listening; then
  pass "buoyplan serve listens on 127.0.0.1:$PORT"
  wait_until_healthy && pass "HEALTHCHECK healthy" || fail "HEALTHCHECK not healthy"
  smoke_test
else
  fail "buoyplan serve is not answering on 127.0.0.1:$PORT; its output:"
  "${DOCKER[@]}" logs "$CONTAINER" 2>&1 | tail -n 20 | sed 's/^/    /'
fi
"${DOCKER[@]}" stop -t 20 "$CONTAINER" >/dev/null 2>&1 || true

# The compose stack: submit through api-1, read through api-2, kill a worker mid-job.
compose_test() {
  "${DOCKER[@]}" tag "$IMAGE" buoyplan:latest
  export BUOYPLAN_REDIS_PORT BUOYPLAN_API1_PORT BUOYPLAN_API2_PORT
  BUOYPLAN_REDIS_PORT=$(free_port) BUOYPLAN_API1_PORT=$(free_port) BUOYPLAN_API2_PORT=$(free_port)
  "${COMPOSE[@]}" up -d --no-build >>"$RUN_DIR/compose.log" 2>&1 \
    || { tail -n 20 "$RUN_DIR/compose.log"; fail "compose up"; return; }
  local api2=$BUOYPLAN_API2_PORT ids=() id state busy
  for port in $BUOYPLAN_API1_PORT $api2; do
    PORT=$port
    for _ in $(seq 1 60); do http 200 GET /readyz >/dev/null 2>&1 && break; sleep 0.5; done
    http 200 GET /readyz >/dev/null && pass "replica on $port ready (redis store)" \
      || { fail "replica on $port not ready"; return; }
  done
  PORT=$BUOYPLAN_API1_PORT
  for i in 1 2 3 4; do
    id=$(python3 -c "import json; s = json.load(open('examples/chain_calm_600M.json'))
s['buoys'][0]['data_bits'] += $i; s.setdefault('params', {})['slot_s'] = 0.2
print(json.dumps(s))" | http 202 POST /v1/jobs -H 'Content-Type: application/json' \
      --data-binary @- | json_field "['id']") || { fail "POST through api-1"; return; }
    ids+=("$id")
  done
  pass "4 jobs submitted through api-1"
  PORT=$api2
  for _ in $(seq 1 120); do
    busy=$(http 200 GET '/v1/jobs?state=running' | json_field "['jobs'].__len__()")
    [ "${busy:-0}" -ge 2 ] && break
    sleep 0.25
  done
  [ "${busy:-0}" -ge 2 ] && pass "both workers run a job (seen through api-2)" \
    || fail "the workers did not both start"
  "${COMPOSE[@]}" kill -s SIGKILL worker-1 >>"$RUN_DIR/compose.log" 2>&1 \
    && pass "worker-1 killed mid-job" || fail "docker kill worker-1"
  for id in "${ids[@]}"; do
    state=queued
    for _ in $(seq 1 30); do
      state=$(http 200 GET "/v1/jobs/$id?wait=10" | json_field "['state']") || break
      case $state in succeeded | failed | cancelled) break ;; esac
    done
    [ "$state" = succeeded ] && pass "job $id succeeded (read through api-2)" \
      || fail "job $id: $state"
  done
  replan_test "$BUOYPLAN_API1_PORT" "$api2"
}

# An 8-shape planned through one replica is re-planned in flight through the other: the
# replan needs no worker, only the store (issue 25).
replan_test() {
  local id state=queued
  PORT=$1
  id=$(http 202 POST /v1/jobs -H 'Content-Type: application/json' \
         --data-binary @examples/cyclical_6G_wind10_M15_eight.json | json_field "['id']") \
    || { fail "POST the 8-shape"; return; }
  for _ in $(seq 1 30); do
    state=$(http 200 GET "/v1/jobs/$id?wait=10" | json_field "['state']") || break
    case $state in succeeded | failed | cancelled) break ;; esac
  done
  [ "$state" = succeeded ] || { fail "8-shape job $id: $state"; return; }
  PORT=$2
  http 200 GET "/v1/jobs/$id/result" | python3 -c "import json, sys
p = json.load(sys.stdin)
point, wind = p['trajectory'][len(p['trajectory']) // 2], p['wind']['velocity']
state = {'position': [point['x'], point['y']], 'lap': 3, 'time_s': 100,
         'velocity': [point['vx'] + wind[0], point['vy'] + wind[1]],
         'collected_bits': [b['data_bits'] / 4 for b in p['buoys']]}
print(json.dumps({'state': state, 'wind': {'mavlink': 'WIND', 'direction_deg': 185, 'speed': 11}}))" \
    >"$RUN_DIR/replan.json" || { fail "GET the 8-shape's plan"; return; }
  http 200 POST "/v1/jobs/$id/replan" -H 'Content-Type: application/json' \
      --data-binary @"$RUN_DIR/replan.json" | json_field "['replan']['laps_left']" >/dev/null \
    && pass "job $id re-planned in flight through the other replica" \
    || fail "POST /v1/jobs/$id/replan through the other replica"
}

step "compose: redis, two API replicas, two workers (network host, loopback)"
compose_test
[ "$FAILED" = 0 ]

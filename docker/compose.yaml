# A stateless pair of API replicas and two workers on one Redis, from the repository root:
#   docker compose -f docker/compose.yaml up --build        (or docker-compose, Debian's)
# Host networking, loopback only: redis on 127.0.0.1:6379 (AOF on), the API on
# http://127.0.0.1:8080 and http://127.0.0.1:8081 (either answers for every job). Ports
# can be moved with BUOYPLAN_REDIS_PORT, BUOYPLAN_API1_PORT, BUOYPLAN_API2_PORT.
x-buoyplan: &buoyplan
  build:
    context: ..
    dockerfile: docker/Dockerfile
    target: runtime
  image: buoyplan:latest
  network_mode: host
  depends_on:
    - redis
  restart: unless-stopped
  # SIGTERM lets running jobs finish within the service's grace period.
  stop_grace_period: 40s
  read_only: true
  tmpfs:
    - /tmp
  cap_drop:
    - ALL
  security_opt:
    - no-new-privileges:true

services:
  redis:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: redis
    image: buoyplan-redis:latest
    network_mode: host
    # appendfsync everysec: a crash of Redis loses at most the last second of writes
    # (docs/service.md says what that means for jobs).
    command: ["redis-server", "--bind", "127.0.0.1", "--port", "${BUOYPLAN_REDIS_PORT:-6379}",
              "--appendonly", "yes", "--appendfsync", "everysec", "--save", "",
              "--dir", "/data"]
    volumes:
      - redis-data:/data
    restart: unless-stopped

  api-1:
    <<: *buoyplan
    # Every option of `buoyplan serve --help` has a BUOYPLAN_* variable.
    environment:
      BUOYPLAN_HOST: 127.0.0.1
      BUOYPLAN_PORT: "${BUOYPLAN_API1_PORT:-8080}"
      BUOYPLAN_STORE: "redis://127.0.0.1:${BUOYPLAN_REDIS_PORT:-6379}"
      BUOYPLAN_WORKERS: "0"  # API only: the workers below solve
      BUOYPLAN_LOG_FORMAT: json

  api-2:
    <<: *buoyplan
    environment:
      BUOYPLAN_HOST: 127.0.0.1
      BUOYPLAN_PORT: "${BUOYPLAN_API2_PORT:-8081}"
      BUOYPLAN_STORE: "redis://127.0.0.1:${BUOYPLAN_REDIS_PORT:-6379}"
      BUOYPLAN_WORKERS: "0"
      BUOYPLAN_LOG_FORMAT: json

  worker-1:
    <<: *buoyplan
    command: ["buoyplan", "worker"]
    healthcheck:
      disable: true  # no HTTP
    environment:
      BUOYPLAN_STORE: "redis://127.0.0.1:${BUOYPLAN_REDIS_PORT:-6379}"
      BUOYPLAN_WORKERS: "1"  # solver processes of this worker
      BUOYPLAN_LOG_FORMAT: json

  worker-2:
    <<: *buoyplan
    command: ["buoyplan", "worker"]
    healthcheck:
      disable: true
    environment:
      BUOYPLAN_STORE: "redis://127.0.0.1:${BUOYPLAN_REDIS_PORT:-6379}"
      BUOYPLAN_WORKERS: "1"
      BUOYPLAN_LOG_FORMAT: json

volumes:
  redis-data:

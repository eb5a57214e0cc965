# Local use, from the repository root:
#   docker compose -f docker/compose.yaml up --build
# then the service answers on http://127.0.0.1:8080 (published on loopback only).
services:
  buoyplan:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: buoyplan:latest
    ports:
      - "127.0.0.1:8080:8080"
    # Every option of `buoyplan serve --help` has a BUOYPLAN_* variable.
    environment:
      BUOYPLAN_WORKERS: "0"  # solver processes; 0 = one per core
      BUOYPLAN_LOG_FORMAT: json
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

# buoyplan's service image. Build from the repository root:
#   docker build -f docker/Dockerfile -t buoyplan .
# The stage `redis` is Debian's redis-server 7.0 alone, for docker/compose.yaml (no
# registry image: it comes from the same Debian base).
# Both stages start from debian:bookworm-slim (docker/test.sh makes one locally when no
# registry is reachable). The runtime stage holds the binary and its shared libraries only.

FROM debian:bookworm-slim AS build
ARG DEBIAN_FRONTEND=noninteractive
# deps.txt alone first: this layer is rebuilt only when the package list changes. The
# `unless-command` lines (Node.js for the spec tools of the tests) are not needed to build.
COPY deps.txt /src/deps.txt
RUN apt-get update \
 && grep -v '^\s*#' /src/deps.txt | grep -v '^\s*$' | grep -v unless-command \
    | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release \
 && cmake --build /build -j "$(nproc)" --target buoyplan \
 && strip /build/buoyplan

FROM debian:bookworm-slim AS redis
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends redis-server \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/* \
 && mkdir -p /data && chown redis:redis /data
USER redis
WORKDIR /data
CMD ["redis-server", "--bind", "127.0.0.1", "--appendonly", "yes", "--dir", "/data"]

FROM debian:bookworm-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
# The libraries `ldd buoyplan` names, by the Debian packages that hold them (their own
# dependencies, MUMPS, BLAS, OpenSSL, brotli, come along).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      coinor-libipopt1v5 libgeographiclib23 libspdlog1.10 libfmt9 libcpp-httplib0.11 \
      libhiredis0.14 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*
RUN useradd --system --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin buoyplan
COPY docker/healthcheck.sh /usr/local/lib/buoyplan/healthcheck.sh
COPY --from=build /build/buoyplan /usr/local/bin/buoyplan
# Fails the build when a library is missing, rather than the first run.
RUN ! ldd /usr/local/bin/buoyplan | grep 'not found'
USER buoyplan:buoyplan
WORKDIR /tmp
# `buoyplan serve` reads every option from BUOYPLAN_* variables too (serve --help), so
# `docker run -e BUOYPLAN_WORKERS=4 ...` configures it; the health check reads the port.
ENV BUOYPLAN_HOST=0.0.0.0 BUOYPLAN_PORT=8080
EXPOSE 8080
HEALTHCHECK --interval=15s --timeout=3s --start-period=10s --retries=3 \
  CMD ["bash", "/usr/local/lib/buoyplan/healthcheck.sh"]
CMD ["buoyplan", "serve"]

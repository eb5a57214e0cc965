#!/usr/bin/env bash
# The image's HEALTHCHECK: GET /healthz through bash's /dev/tcp, as the image has no curl.
# BUOYPLAN_PORT is the port `buoyplan serve` listens on (the image sets 8080).
exec 3<>"/dev/tcp/127.0.0.1/${BUOYPLAN_PORT:-8080}" || exit 1
printf 'GET /healthz HTTP/1.0\r\nHost: localhost\r\n\r\n' >&3
read -r -t 2 _ status _ <&3 && [ "$status" = 200 ]

#!/usr/bin/env bash
# Lints openapi.yaml with Redocly CLI (offline), under the repository's redocly.yaml: the same
# verdict as `npx @redocly/cli lint openapi.yaml` from the root.
# Fails on any error and on any warning.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
spec="${1:-$here/../../openapi.yaml}"
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_NOTIFICATIONS=true
out=$("$here/../../node_modules/.bin/redocly" lint --config "$here/../../redocly.yaml" "$spec" 2>&1)
code=$?
echo "$out"
if [ $code -ne 0 ]; then echo "FAIL redocly lint exited $code"; exit 1; fi
if grep -qiE "[0-9]+ warnings?\b" <<<"$out"; then echo "FAIL redocly lint warned"; exit 1; fi
grep -q "Your API description is valid" <<<"$out" || { echo "FAIL no verdict from redocly"; exit 1; }
echo "ok   openapi.yaml lints clean"

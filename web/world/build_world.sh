#!/usr/bin/env bash
# Generates web/world.json (the map's coastlines) with build_world.js from the pinned npm
# world-atlas (top-level package-lock.json), ahead of time: the binary embeds the committed file.
#   web/world/build_world.sh           regenerate it (`make world-asset`)
#   web/world/build_world.sh --check   exit 1 when the committed file differs from what
#                                      world-atlas gives (the ctest web_world_current)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
[ -f "$root/node_modules/world-atlas/package.json" ] || bash "$root/setup_node.sh"
if [ "${1:-}" != --check ]; then
  node "$root/web/world/build_world.js" "$root/web/world.json"
  exit 0
fi
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
node "$root/web/world/build_world.js" "$out" >/dev/null
if ! cmp -s "$out" "$root/web/world.json"; then
  echo "FAIL web/world.json is not what web/world/build_world.js gives: run make world-asset" >&2
  exit 1
fi
echo "ok web/world.json is current"

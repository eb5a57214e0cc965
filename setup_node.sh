#!/usr/bin/env bash
# Installs the Node tools of the tests and of the generated /docs (Redocly CLI, Prism,
# openapi-typescript, openapi-fetch, TypeScript, check-geojson, playwright-core; world-atlas, the
# map's coastlines for make world-asset) into
# node_modules/ at the top of the tree, from the committed package-lock.json, when they are
# missing. Every script below the top finds them there by Node's upward module lookup.
# Needs node and npm on PATH: `make deps` installs Debian's nodejs and npm (deps.txt) unless the
# machine has a Node.js of its own. The pinned versions run on Debian 12's Node.js 18.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v node >/dev/null 2>&1; then
  echo "error: node is not on PATH: run 'make deps' (it installs Debian's nodejs and npm)" >&2
  exit 1
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "error: npm is not on PATH: run 'make deps' (it installs Debian's npm)" >&2
  exit 1
fi
# Every devDependency at its pinned version, else npm ci.
missing=$(node -e '
const deps = require("./package.json").devDependencies;
for (const [name, want] of Object.entries(deps)) {
  let have = "";
  try { have = require("./node_modules/" + name + "/package.json").version; } catch (e) {}
  if (have !== want) console.log(name + "@" + want);
}')
if [ -z "$missing" ] && [ -x node_modules/.bin/prism ] && [ -x node_modules/.bin/redocly ] &&
   [ -x node_modules/.bin/tsc ] && [ -x node_modules/.bin/openapi-typescript ]; then
  echo "node modules present: $(node -p "Object.keys(require('./package.json').devDependencies).join(' ')")"
  exit 0
fi
echo "installing node modules (npm ci) into $(pwd)/node_modules"
npm ci --no-audit --no-fund --loglevel=error
echo "installed: $missing"

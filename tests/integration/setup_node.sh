#!/usr/bin/env bash
# Installs the spec tools of the integration tests (Redocly CLI, Prism, playwright-core) into
# tests/integration/node_modules from the committed package-lock.json, when they are missing.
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
want_redocly=$(node -p "require('./package.json').devDependencies['@redocly/cli']")
want_prism=$(node -p "require('./package.json').devDependencies['@stoplight/prism-cli']")
want_playwright=$(node -p "require('./package.json').devDependencies['playwright-core']")
have() { node -p "require('./node_modules/$1/package.json').version" 2>/dev/null || true; }
if [ "$(have @redocly/cli)" = "$want_redocly" ] && [ "$(have @stoplight/prism-cli)" = "$want_prism" ] &&
   [ "$(have playwright-core)" = "$want_playwright" ] && [ -x node_modules/.bin/prism ] && [ -x node_modules/.bin/redocly ]; then
  echo "node modules present: @redocly/cli@$want_redocly @stoplight/prism-cli@$want_prism"
  exit 0
fi
echo "installing node modules (npm ci) into $(pwd)/node_modules"
npm ci --no-audit --no-fund --loglevel=error
echo "installed: @redocly/cli@$(have @redocly/cli) @stoplight/prism-cli@$(have @stoplight/prism-cli)"

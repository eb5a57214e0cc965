#!/usr/bin/env bash
# Generates the API reference served at /docs from openapi.yaml, ahead of time (the binary
# serves the committed files; nothing is fetched at run time): web/docs.html by Redocly's
# build-docs, and web/redoc.standalone.js, the Redoc bundle that page loads, copied from
# node_modules (pinned by the top-level package-lock.json). The page would load that bundle
# from Redocly's CDN and its fonts from Google: the fonts are off, the bundle is served at
# /ui/redoc.standalone.js, less its one CDN image.
#   web/build_docs.sh           regenerate both files (`make docs-html`)
#   web/build_docs.sh --check   exit 1 when the committed files differ from what openapi.yaml
#                               gives (the ctest web_docs_current)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
modules="$root/node_modules"
[ -x "$modules/.bin/redocly" ] || bash "$root/setup_node.sh"
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_NOTIFICATIONS=true
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$modules/.bin/redocly" build-docs "$root/openapi.yaml" --config "$root/redocly.yaml" \
  --disableGoogleFont --title "buoyplan API reference" -o "$out/raw.html" >/dev/null
# The bundle, from the binary. Hydrating the prerendered page makes React 18 report a
# mismatch (error #418) and render it again anyway: render it from the spec at once instead.
cdn='https://cdn\.redocly\.com/redoc/v[0-9.]+/bundles/redoc\.standalone\.js'
hydrate='Redoc\.hydrate\(__redoc_state, container\);'
init='Redoc.init(__redoc_state.spec.data, __redoc_state.options, container);'
sed -E -e "s#$cdn#/ui/redoc.standalone.js#" -e "s#$hydrate#$init#" "$out/raw.html" >"$out/docs.html"
if ! grep -q 'Redoc.init(__redoc_state' "$out/docs.html"; then
  echo "FAIL no Redoc.hydrate call to replace" >&2
  exit 1
fi
# The bundle shows Redocly's logo from its CDN once the page runs: an empty image instead (its
# onError handler then hides it).
sed 's#https://cdn\.redoc\.ly/redoc/logo-mini\.svg#data:,#g' \
  "$modules/redoc/bundles/redoc.standalone.js" >"$out/redoc.standalone.js"
# Anything the page would still load from elsewhere (a link to a site is not a load).
if grep -oE '(src|href)="https?://[^"]*"|url\(https?://' "$out/docs.html" | grep -v '^href=' ; then
  echo "FAIL the generated reference loads an external URL (above)" >&2
  exit 1
fi
if [ "${1:-}" = --check ]; then
  status=0
  for f in docs.html redoc.standalone.js; do
    if ! cmp -s "$out/$f" "$root/web/$f"; then
      echo "FAIL web/$f is not what openapi.yaml gives: run 'make docs-html' and commit it" >&2
      status=1
    fi
  done
  [ $status = 0 ] && echo "ok   web/docs.html and web/redoc.standalone.js are current"
  exit $status
fi
cp "$out/docs.html" "$out/redoc.standalone.js" "$root/web/"
echo "wrote web/docs.html and web/redoc.standalone.js"

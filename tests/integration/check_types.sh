#!/usr/bin/env bash
# The typed-dashboard contract (issue 13): types generated from openapi.yaml by
# openapi-typescript 7 (positions as 2-tuples) must let dashboard/flow.ts, a whole dashboard
# flow over openapi-fetch, compile under a strict tsconfig with no cast (`as`), no non-null
# assertion (`x!`), no `any` and no @ts- directive. And the types must be exact, not merely
# loose enough: snippets that misread the contract must fail to compile.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here"
bin=../../node_modules/.bin
gen=dashboard/generated
mkdir -p "$gen"
"$bin/openapi-typescript" ../../openapi.yaml --array-length -o "$gen/api.d.ts" >/dev/null

# Code lines only (comments may say "as"): a cast, a non-null assertion, any, @ts-.
bad=$(grep -nP '^(?!\s*//).*(\bas\s|[\w)\]]!(?!=)|\bany\b|@ts-)' dashboard/flow.ts || true)
if [ -n "$bad" ]; then echo "FAIL flow.ts escapes the types:"; echo "$bad"; exit 1; fi
echo "ok   flow.ts has no cast, no non-null assertion, no any"

"$bin/tsc" --noEmit -p dashboard/tsconfig.json
echo "ok   flow.ts compiles strict against the generated types"

# Each snippet misreads the contract in one way and must be refused with its error code.
strict=(--noEmit --strict --noUncheckedIndexedAccess --target ES2022 --module ES2022
        --moduleResolution bundler --lib ES2022,DOM --skipLibCheck)
refuse() {  # NAME CODE TYPESCRIPT
  printf '%s\n' "import createClient from \"openapi-fetch\";" \
    "import type { components, paths } from \"./api\";" "$3" > "$gen/refuse.ts"
  out=$("$bin/tsc" "${strict[@]}" "$gen/refuse.ts" 2>&1 || true)
  if ! grep -q "error $2" <<<"$out"; then
    echo "FAIL the types accept $1 (expected $2):"; echo "$out"; exit 1
  fi
  echo "ok   the types refuse $1 ($2)"
}
refuse "an unfound plan's energy as a number" TS2322 \
  'declare const p: components["schemas"]["UnfoundPlan"]; export const e: number = p.energy_J;'
refuse "/result's data as anything but a Plan" TS2322 \
  'const api = createClient<paths>();
   export async function f() {
     const { data } = await api.GET("/v1/jobs/{id}/result", { params: { path: { id: "j" } } });
     if (data !== undefined) { const s: string = data; return s; } return ""; }'
refuse "a third coordinate of a position" TS2493 \
  'declare const b: components["schemas"]["PlanBuoy"]; export const z = b.position[2];'
# A phase is a string of a pattern (a tour's leg names itself first: "leg 2/3 nlp"), which
# the generated types hold as a string; Prism checks the pattern on every live response.
refuse "a phase that is not a string" TS2367 \
  'declare const p: components["schemas"]["Progress"]; export const q = p.phase === 3;'
refuse "a plan's slot_s as always there (a tour has none)" TS2322 \
  'declare const p: components["schemas"]["FoundPlan"]; export const s: number = p.slot_s;'
refuse "a tour leg's own trajectory (the plan's holds it)" TS2339 \
  'declare const l: components["schemas"]["TourLeg"]; export const t = l.trajectory;'
rm -f "$gen/refuse.ts"

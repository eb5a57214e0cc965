# Lint rules for openapi.yaml, read by `redocly lint` run from the repository root and by
# tests/integration/lint_openapi.sh: Redocly's recommended set,
# every warning treated as a failure by the test, with one exception: the operations
# endpoints (/healthz, /readyz, /metrics, /openapi.yaml) take no input, so they have no 4XX
# answer to document.
extends:
  - recommended
rules:
  operation-4xx-response: off

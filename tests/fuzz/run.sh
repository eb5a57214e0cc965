#!/usr/bin/env bash
# Runs each libFuzzer target of BUILD_DIR for SECONDS, on a corpus of its own in
# BUILD_DIR/corpus/TARGET (kept between runs, so that it grows) started from the committed
# seeds; prints each target's executions and crashes, and fails when any target crashed.
# A crash's input is left in BUILD_DIR/crashes/ (replay: BUILD_DIR/fuzz_TARGET FILE).
# Usage: run.sh BUILD_DIR SECONDS
set -uo pipefail
build=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)

# The seeds of each target: the scenarios of examples/ for the scenario parser; plans
# solved once from small examples (seeds/plan), and whole evaluate bodies (seeds/evaluate).
seeds_of() {
  case $1 in
    scenario) echo "$source_dir/examples" ;;
    plan) echo "$here/seeds/plan" ;;
    evaluate) echo "$here/seeds/evaluate $here/seeds/plan" ;;
  esac
}

failed=0
total=0
mkdir -p "$build/crashes"
for target in scenario plan evaluate; do
  corpus="$build/corpus/$target"
  log="$build/fuzz_$target.log"
  mkdir -p "$corpus"
  # shellcheck disable=SC2046  # seeds_of lists folders
  "$build/fuzz_$target" -max_total_time="$seconds" -max_len=8192 -timeout=10 \
    -rss_limit_mb=2048 -dict="$here/buoyplan.dict" -print_final_stats=1 \
    -artifact_prefix="$build/crashes/$target-" "$corpus" $(seeds_of "$target") >"$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(grep -c 'Test unit written to' "$log")
  echo "fuzz_$target: ${runs:-0} executions in ${seconds} s, $crashes crashes," \
    "corpus $(find "$corpus" -type f | wc -l) inputs (log: $log)"
  total=$((total + ${runs:-0}))
  if [ "$rc" -ne 0 ]; then
    failed=1
    grep -m1 -A30 'ERROR: \|==ERROR\|runtime error' "$log"
  fi
done
echo "fuzz: $total executions in all"
exit $failed

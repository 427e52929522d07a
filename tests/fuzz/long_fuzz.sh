#!/usr/bin/env bash
# The long (exploratory) fuzz mode: every harness in turn, one job, each for a time box of
# SECONDS, through the same run_fuzz.cmake as the ctest "fuzz: <name>" (same flags, same working
# corpus in BUILD/tests/fuzz/corpus/, which grows from run to run). Each harness is copied to
# BUILD/tests/fuzz/long/ first, so that rebuilding the tree meanwhile does not disturb a run.
# Prints one markdown table row per harness (executions, exec/s, libFuzzer cov/ft at the end,
# corpus units in memory / files in the working corpus, finding) and keeps each log in BUILD/tests/fuzz/long/<harness>.log.
# Usage: tests/fuzz/long_fuzz.sh BUILD SECONDS [fuzz_<name> ...]   (default: every harness)
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:?usage: long_fuzz.sh BUILD SECONDS [harness ...]}
seconds=${2:?usage: long_fuzz.sh BUILD SECONDS [harness ...]}
shift 2
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  for f in tests/fuzz/fuzz_*.cpp; do harnesses+=("$(basename "$f" .cpp)"); done
fi
long="$build/tests/fuzz/long"
mkdir -p "$long"
echo "| harness | seconds | executions | exec/s | cov | ft | corpus (units / files) | finding |"
echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |"
for h in "${harnesses[@]}"; do
  cp "$build/$h" "$long/$h"
  LEEWAY_FUZZ_SECONDS=$seconds cmake -DHARNESS="$long/$h" -DSEEDS="tests/fuzz/corpus/$h" \
    -DWORK="$build/tests/fuzz/corpus/$h" -DARTIFACTS="$build/tests/fuzz/artifacts/$h" \
    -P tests/fuzz/run_fuzz.cmake > "$long/$h.log" 2>&1
  rc=$?
  done_line=$(grep -m1 -E '^#[0-9]+[[:space:]]+DONE' "$long/$h.log" || true)
  stat() { sed -n "s/^stat::$1:[[:space:]]*//p" "$long/$h.log" | head -1; }
  field() { echo "$done_line" | sed -n "s|.* $1: *\([0-9]*\).*|\1|p"; }
  files=$(find "$build/tests/fuzz/corpus/$h" -type f | wc -l)
  finding=none
  if [ $rc -ne 0 ]; then finding="FAILED (exit $rc): $build/tests/fuzz/artifacts/$h"; fi
  echo "| $h | $seconds | $(stat number_of_executed_units) | $(stat average_exec_per_sec) | $(field cov) | $(field ft) | $(field corp) / $files | $finding |"
done

#!/usr/bin/env bash
# Instructions per call of one Google Benchmark kernel, counted by valgrind's callgrind.
#
#   bench/callgrind.sh BENCH_EXECUTABLE BENCHMARK_NAME [N1 N2]
#
# Runs the benchmark whose name matches BENCHMARK_NAME exactly, once with N1 and once with N2
# iterations (default 2000 and 12000), and prints (Ir(N2) - Ir(N1)) / (N2 - N1): start-up,
# set-up and the benchmark framework's fixed costs cancel. On a shared, noisy machine this
# figure is repeatable where nanoseconds are not.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 BENCH_EXECUTABLE BENCHMARK_NAME [N1 N2]" >&2
  exit 2
fi
exe=$1 name=$2 n1=${3:-2000} n2=${4:-12000}
command -v valgrind >/dev/null || { echo "callgrind.sh: valgrind is not installed" >&2; exit 2; }
[ -x "$exe" ] || { echo "callgrind.sh: $exe is not an executable" >&2; exit 2; }
# Regex-escape the name so that template arguments like <float, 10> match literally.
escaped=$(printf '%s' "$name" | sed 's/[][\.*^$()+?{}|/]/\\&/g')
# With a fixed iteration count Google Benchmark appends "/iterations:N" to the name.
pattern="^${escaped}(/iterations:[0-9]+)?\$"
"$exe" --benchmark_list_tests=true --benchmark_filter="$pattern" | grep -q . ||
  { echo "callgrind.sh: no benchmark named '$name' in $exe" >&2; exit 2; }

count() {
  LEEWAY_BENCH_ITERATIONS=$1 valgrind --tool=callgrind --callgrind-out-file=/dev/null \
    "$exe" --benchmark_filter="$pattern" 2>&1 >/dev/null |
    awk '/Collected :/ { print $NF }'
}
i1=$(count "$n1")
i2=$(count "$n2")
[ -n "$i1" ] && [ -n "$i2" ] || { echo "callgrind.sh: callgrind gave no total" >&2; exit 1; }
awk -v a="$i1" -v b="$i2" -v n1="$n1" -v n2="$n2" -v name="$name" \
  'BEGIN { printf "%s: %.1f instructions per call\n", name, (b - a) / (n2 - n1) }'

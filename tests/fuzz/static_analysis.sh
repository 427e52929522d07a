#!/usr/bin/env bash
# Static analysis run by .ci/run: clang-tidy (the checked-in .clang-tidy) on every public header,
# each through a one-line translation unit that includes it, and on the examples through their
# compile database; then cppcheck on the headers (suppressions: tests/fuzz/cppcheck.supp, each
# justified there; none needed so far, so the file is empty). Fails on any finding. Build dir: build/tidy. Usage: static_analysis.sh [jobs]
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=${1:-2}
tidy=$(command -v clang-tidy-14 || command -v clang-tidy)
out=build/tidy
mkdir -p "$out/tu"

# One translation unit per header.
: > "$out/tu/list"
while IFS= read -r h; do
  rel=${h#include/}
  tu="$out/tu/$(echo "$rel" | tr '/.' '__').cpp"
  printf '#include "%s"\n' "$rel" > "$tu"
  echo "$tu" >> "$out/tu/list"
done < <(find include/leeway -name '*.hpp' | sort)

# The examples' compile database (host build, examples only; Eigen and CLI11 as system headers).
cmake -S . -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DCMAKE_CXX_COMPILER=clang++-14 -DLEEWAY_BUILD_TESTS=OFF -DLEEWAY_BUILD_BENCH=OFF \
  -DLEEWAY_BUILD_EXAMPLES=ON > "$out/configure.log"

eigen=$(pkg-config --cflags-only-I eigen3 | sed 's/-I/-isystem /g')
echo "clang-tidy: $(wc -l < "$out/tu/list") headers"
# (clang-tidy counts the warnings it suppressed in system headers on stderr: dropped.)
xargs -P "$jobs" -I{} "$tidy" --quiet {} -- -x c++ -std=c++17 -Iinclude $eigen < "$out/tu/list" \
  2> >(grep -v 'warnings generated' >&2)
examples=$(find examples -maxdepth 2 -name '*.cpp' -not -path 'examples/mcu/*' | sort)
echo "clang-tidy: $(echo "$examples" | wc -l) example sources"
echo "$examples" | xargs -P "$jobs" -n 1 "$tidy" --quiet -p "$out" 2> >(grep -v 'warnings generated' >&2)

echo "cppcheck: include/leeway"
cppcheck --quiet --error-exitcode=1 --language=c++ --std=c++17 --enable=warning,performance,portability \
  --inline-suppr --suppressions-list=tests/fuzz/cppcheck.supp -j "$jobs" -Iinclude \
  $(find include/leeway -name '*.hpp' | sort)  # headers by name: a directory scan skips .hpp
echo "static analysis: clean"

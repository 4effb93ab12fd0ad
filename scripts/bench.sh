#!/usr/bin/env bash
# Builds (Release, build/ unless ALLANITE_BUILD is set) and runs every benchmark in build/bench/.
# Benchmarks print figures; they are not tests. Extra arguments go to each benchmark.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
if [ ! -f "$ALLANITE_BUILD/CMakeCache.txt" ]; then
  cmake -S "$ALLANITE_ROOT" -B "$ALLANITE_BUILD" -DCMAKE_BUILD_TYPE=Release
fi
targets=()
for src in "$ALLANITE_ROOT"/tests/bench/bench_*.cpp; do
  [ -f "$src" ] && targets+=("$(basename "${src%.cpp}")")
done
[ ${#targets[@]} -gt 0 ] || { echo "no benchmarks"; exit 0; }
cmake --build "$ALLANITE_BUILD" --parallel "$(nproc)" --target "${targets[@]}"
status=0
for t in "${targets[@]}"; do
  echo "== $t"
  "$ALLANITE_BUILD/bench/$t" "$@" || status=1
done
exit $status

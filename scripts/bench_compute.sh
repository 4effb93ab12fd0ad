#!/usr/bin/env bash
# Whole-process benchmark of `allanite-cli compute`: a 1e7-sample single-column CSV (100 Hz) and
# OADEV at 93 log-spaced taus, the workload the statistics issue compares with allantools +
# numpy.loadtxt (~6 s on the issue author's machine; that figure is quoted, not measured here:
# there is no PyPI on this machine). Usage: scripts/bench_compute.sh [N]
# Environment: ALLANITE_CLI (binary to time; default: build allanite-cli in $ALLANITE_BUILD),
# BENCH_DIR (where the CSV is cached; default $ALLANITE_BUILD/bench-data).
set -euo pipefail
export LC_ALL=C

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ALLANITE_BUILD:-$ROOT/build}"
N="${1:-10000000}"
DIR="${BENCH_DIR:-$BUILD/bench-data}"
mkdir -p "$DIR"

CLI="${ALLANITE_CLI:-}"
if [ -z "$CLI" ]; then
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$BUILD" --target allanite-cli --parallel "$(nproc)" >/dev/null
  CLI="$BUILD/bin/allanite-cli"
fi

CSV="$DIR/bench_${N}.csv"
if [ ! -s "$CSV" ]; then
  echo "generating $CSV ($N samples)..."
  awk -v n="$N" 'BEGIN { srand(12345); print "acc";
    for (i = 0; i < n; i++) { s = rand() + rand() + rand() + rand() - 2.0; printf "%.9f\n", 9.80665 + 1e-3 * s } }' \
    >"$CSV.tmp"
  mv "$CSV.tmp" "$CSV"
fi

# 93 distinct log-spaced averaging factors from 1 to N/4 (as taus in s at 100 Hz).
TAUS="$(awk -v n="$N" 'BEGIN { want = 93; top = log(n / 4);
  for (k = want; ; k++) { c = 0; prev = 0; s = "";
    for (i = 0; i < k; i++) { m = int(exp(top * i / (k - 1)) + 0.5); if (m != prev) { c++; prev = m; s = s (s == "" ? "" : ",") sprintf("%.2f", m / 100.0) } }
    if (c >= want) { print s; exit } } }')"
COUNT="$(echo "$TAUS" | tr ',' '\n' | wc -l)"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "file: $CSV ($(du -h "$CSV" | cut -f1)), $COUNT taus"
start=$(date +%s.%N)
if [ -x /usr/bin/time ]; then
  /usr/bin/time -f "  (%e s wall, %U s user + %S s system CPU, peak RSS %M KiB)" "$CLI" compute --rate 100 --ci none --taus "$TAUS" -o "$DIR/bench_out.csv" "$CSV"
else
  "$CLI" compute --rate 100 --ci none --taus "$TAUS" -o "$DIR/bench_out.csv" "$CSV"
fi
end=$(date +%s.%N)
t=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }')
start=$(date +%s.%N)
"$CLI" compute --rate 100 --taus "$TAUS" -o "$DIR/bench_out_ci.csv" "$CSV"
end=$(date +%s.%N)
tci=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }')
rows=$(($(wc -l <"$DIR/bench_out.csv") - 1))
echo "allanite-cli compute (load + OADEV, $rows taus): $t s; with 68.3 % CIs: $tci s"
awk -v t="$t" 'BEGIN { printf "speed-up vs the issue'"'"'s 6 s allantools + numpy.loadtxt figure (not measured here): %.1fx (target >= 10x)\n", 6.0 / t }'

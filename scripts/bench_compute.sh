#!/usr/bin/env bash
# Whole-process benchmark of `allanite-cli compute` against allantools + numpy.loadtxt, side by
# side in one run: a 1e7-line single-column CSV of %.9g numbers (signs, exponents, varying digit
# counts, as loggers print them), OADEV at 93 log-spaced taus, --ci none. The two commands run in
# turn (A B A B ...), and the script prints both medians, their ratio, the ratio of each pair, and
# Allanite's time split (read / parse / phase / statistics / output) with the machine's load.
#
# The peer is allantools from ../shared/peer/ beside the repository, or beside the main checkout
# when this is a git worktree (ALLANITE_PEER overrides the folder), run by Debian's python3
# (/usr/bin/python3; ALLANITE_PYTHON overrides it) with python3-numpy and python3-scipy; without
# them the script says so and times Allanite alone.
# Usage: scripts/bench_compute.sh [RUNS] [LINES]   (defaults 5 and 10000000)
# Environment: ALLANITE_CLI (binary; default: build allanite-cli in $ALLANITE_BUILD),
# BENCH_DIR (where the CSV is cached; default $ALLANITE_BUILD/bench-data).
set -euo pipefail
export LC_ALL=C

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ALLANITE_BUILD:-$ROOT/build}"
RUNS="${1:-5}"
N="${2:-10000000}"
DIR="${BENCH_DIR:-$BUILD/bench-data}"
PEER="${ALLANITE_PEER:-}"
if [ -z "$PEER" ]; then
  PEER="$ROOT/../shared/peer"
  common="$(git -C "$ROOT" rev-parse --path-format=absolute --git-common-dir 2>/dev/null || true)"
  if [ ! -d "$PEER" ] && [ -n "$common" ] && [ -d "$(dirname "$common")/../shared/peer" ]; then
    PEER="$(cd "$(dirname "$common")/../shared/peer" && pwd)"
  fi
fi
PYTHON="${ALLANITE_PYTHON:-/usr/bin/python3}"
[ -x "$PYTHON" ] || PYTHON=python3
mkdir -p "$DIR"

CLI="${ALLANITE_CLI:-}"
if [ -z "$CLI" ]; then
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$BUILD" --target allanite-cli --parallel "$(nproc)" >/dev/null
  CLI="$BUILD/bin/allanite-cli"
fi

CSV="$DIR/bench_g9_${N}.csv"
if [ ! -s "$CSV" ]; then
  echo "generating $CSV ($N lines)..."
  # near-Gaussian noise of SD ~6e-3: "-0.0104320657", "0.00816129574", "-4.3958e-05", ...
  awk -v n="$N" 'BEGIN { srand(12345); print "gyro_x";
    for (i = 0; i < n; i++) { s = rand() + rand() + rand() + rand() - 2.0; printf "%.9g\n", 0.01 * s } }' \
    >"$CSV.tmp"
  mv "$CSV.tmp" "$CSV"
fi

# 93 distinct log-spaced averaging factors from 1 to N/4 (as taus in s at 100 Hz).
TAUS="$(awk -v n="$N" 'BEGIN { want = 93; top = log(n / 4);
  for (k = want; ; k++) { c = 0; prev = 0; s = "";
    for (i = 0; i < k; i++) { m = int(exp(top * i / (k - 1)) + 0.5); if (m != prev) { c++; prev = m; s = s (s == "" ? "" : ",") sprintf("%.2f", m / 100.0) } }
    if (c >= want) { print s; exit } } }')"
COUNT="$(echo "$TAUS" | tr ',' '\n' | wc -l)"
MB="$(awk -v b="$(stat -c %s "$CSV")" 'BEGIN { printf "%.1f", b / 1e6 }')"

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "file: $CSV ($MB MB, $N lines), $COUNT taus, $RUNS runs each"

have_peer=0
if [ -d "$PEER/allantools" ] && "$PYTHON" -c 'import numpy, scipy' 2>/dev/null; then
  have_peer=1
  echo "peer: allantools from $PEER with numpy.loadtxt ($PYTHON, numpy $("$PYTHON" -c 'import numpy; print(numpy.__version__)'))"
else
  echo "peer: not found ($PEER/allantools, or numpy/scipy missing in $PYTHON): timing Allanite alone"
fi

TIMEF="$(mktemp)"
trap 'rm -f "$TIMEF"' EXIT
# Runs a command, returns "wall cpu" (s) on stdout; the command's output is discarded.
timed() {
  /usr/bin/time -o "$TIMEF" -f "%e %U %S" "$@" >/dev/null 2>&1
  awk '{ printf "%s %.2f\n", $1, $2 + $3 }' "$TIMEF"
}
run_a() { timed "$CLI" compute --rate 100 --stat oadev --ci none --taus "$TAUS" -o "$DIR/bench_out.csv" "$CSV"; }
run_b() {
  TAUS="$TAUS" CSV="$CSV" PYTHONPATH="$PEER" timed "$PYTHON" -c '
import os, numpy as np, allantools as at
y = np.loadtxt(os.environ["CSV"], skiprows=1)
t = [float(v) for v in os.environ["TAUS"].split(",")]
at.oadev(y, rate=100.0, data_type="freq", taus=t)'
}

run_a >/dev/null  # warm-up: page cache, binary
a_wall=() a_cpu=() b_wall=() ratios=()
for ((i = 1; i <= RUNS; i++)); do
  read -r w c < <(run_a)
  a_wall+=("$w") a_cpu+=("$c")
  line="run $i: allanite $w s wall ($c s CPU)"
  if [ $have_peer = 1 ]; then
    read -r bw bc < <(run_b)
    b_wall+=("$bw")
    r="$(awk -v a="$w" -v b="$bw" 'BEGIN { printf "%.1f", b / a }')"
    ratios+=("$r")
    line="$line; peer $bw s wall ($bc s CPU); ratio ${r}x"
  fi
  echo "$line"
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else printf "%.3f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ma="$(median "${a_wall[@]}")"
mc="$(median "${a_cpu[@]}")"
echo "allanite-cli compute: median $ma s wall, $mc s CPU ($(awk -v w="$ma" -v c="$mc" 'BEGIN { print (w < c ? "wall < CPU: the work overlaps on the cores" : "wall >= CPU: no overlap, or a loaded machine") }'))"
if [ $have_peer = 1 ]; then
  mb="$(median "${b_wall[@]}")"
  echo "allantools + numpy.loadtxt: median $mb s wall"
  echo "speed-up: $(awk -v a="$ma" -v b="$mb" 'BEGIN { printf "%.1f", b / a }')x (ratio of medians), pairs: median $(median "${ratios[@]}")x (goal >= 15x, moonshot 25x)"
fi

# Allanite's time split: the full run, and a one-tau run whose statistics time is the phase build.
full="$("$CLI" compute --rate 100 --stat oadev --ci none --taus "$TAUS" --timings -o "$DIR/bench_out.csv" "$CSV" 2>&1 | grep timings)"
one="$("$CLI" compute --rate 100 --stat oadev --ci none --taus 0.01 --timings -o "$DIR/bench_out1.csv" "$CSV" 2>&1 | grep timings)"
field() { echo "$1" | sed -n "s/.*$2 \([0-9.e+-]*\) s.*/\1/p"; }
read_s="$(field "$full" "read")"; parse_s="$(field "$full" "parse")"; import_s="$(field "$full" "import")"
stats_s="$(field "$full" "statistics")"; out_s="$(field "$full" "output")"; phase_s="$(field "$one" "statistics")"
echo "split (one run): import $import_s s wall = read $read_s s + parse $parse_s s summed over the parse threads;" \
  "phase ~$phase_s s (the statistics time of a one-tau run); statistics ~$(awk -v a="$stats_s" -v b="$phase_s" 'BEGIN { printf "%.3f", a - b }') s;" \
  "output $out_s s"
echo "parse: $(awk -v mb="$MB" -v p="$parse_s" 'BEGIN { printf "%.0f", mb / p }') MB/s per core (file MB / parse CPU seconds)," \
  "$(awk -v mb="$MB" -v p="$import_s" 'BEGIN { printf "%.0f", mb / p }') MB/s for the whole import on $(nproc) cores"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

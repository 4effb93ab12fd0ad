#!/usr/bin/env bash
# The big-log case, not part of the test suite: a 10-hour 6-axis 1 kHz log (3.6e7 rows, ~4.9 GB
# of CSV with a time column, as `allanite-cli simulate` writes it). Times `compute` (OADEV, ADEV
# at octave taus) in memory and in streaming mode with /usr/bin/time (wall, CPU, peak RSS against
# the samples' 8 bytes per value), prints the tau range each mode reached, then opens the file in
# the workbench (offscreen, `allanite --screenshot`: from the start to the window drawn with the
# data loaded and its first analysis done) and prints the time and peak RSS, then times drawing,
# zooming and a live region refit on it (build/bench/bench_workbench, where built); deletes the file.
# Usage: scripts/bench_biglog.sh [HOURS] (default 10). Needs ~5 GB free per 10 hours in BENCH_DIR.
# Environment: ALLANITE_CLI (binary; default build/bin/allanite-cli), ALLANITE_GUI (default
# build/bin/allanite; NO_GUI=1 skips it), BENCH_DIR (default build/bench-data), BIGLOG_KEEP=1 keeps
# the CSV (and reuses one that is there).
set -euo pipefail
export LC_ALL=C
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ALLANITE_BUILD:-$ROOT/build}"
HOURS="${1:-10}"
DIR="${BENCH_DIR:-$BUILD/bench-data}"
CLI="${ALLANITE_CLI:-$BUILD/bin/allanite-cli}"
GUI="${ALLANITE_GUI:-$BUILD/bin/allanite}"
mkdir -p "$DIR"
DUR=$((HOURS * 3600))
ROWS=$((DUR * 1000))
need_kb=$((ROWS / 1000 * 140 / 1000 + 1))  # ~140 bytes per row
free_kb="$(df -Pk "$DIR" | awk 'NR == 2 { print $4 }')"
if [ "$free_kb" -lt $((need_kb * 1000 + 2000000)) ]; then
  echo "not enough disk in $DIR: $((free_kb / 1000000)) GB free, ~$((need_kb / 1000)) GB needed"
  exit 1
fi
CSV="$DIR/biglog_${HOURS}h.csv"
[ "${BIGLOG_KEEP:-0}" = 1 ] || trap 'rm -f "$CSV"' EXIT
echo "machine: $(nproc) cores, $(free -g | awk '/Mem:/ { print $2 }') GB, load average $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "${BIGLOG_KEEP:-0}" = 1 ] && [ -s "$CSV" ]; then
  echo "reusing $CSV"
else
  start=$(date +%s.%N)
  "$CLI" simulate --rate 1000 --duration "$DUR" --axes gx,gy,gz,ax,ay,az --N 1e-4 --B 1e-5 --K 1e-7 --time-column --seed 7 -o "$CSV.tmp"
  mv "$CSV.tmp" "$CSV"
  end=$(date +%s.%N)
  echo "simulated $ROWS rows x 6 axes: $(du -h "$CSV" | cut -f1) in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }') s"
fi
samples_mb=$((ROWS * 6 * 8 / 1000000))
echo "samples as doubles: $samples_mb MB"
for mode in memory streaming; do
  extra=()
  [ $mode = streaming ] && extra=(--streaming)
  out="$DIR/biglog_${mode}.csv"
  /usr/bin/time -f "%e %U %S %M" -o "$DIR/biglog_time" "$CLI" compute --stat adev,oadev --ci none --timings "${extra[@]}" \
    -o "$out" "$CSV" 2>"$DIR/biglog_err" || { cat "$DIR/biglog_err"; exit 1; }
  read -r wall user sys rss <"$DIR/biglog_time"
  grep -v '^$' "$DIR/biglog_err" | sed 's/^/  /'
  tmax="$(awk -F, 'NR > 1 && $3 == "oadev" { if ($4 > t) t = $4 } END { print t }' "$out")"
  amax="$(awk -F, 'NR > 1 && $3 == "adev" { if ($4 > t) t = $4 } END { print t }' "$out")"
  echo "compute ($mode): $wall s wall, $(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }') s CPU, peak RSS $((rss / 1000)) MB" \
    "($(awk -v r="$rss" -v m="$samples_mb" 'BEGIN { printf "%.2f", r / 1000 / m }')x the samples); oadev up to tau = $tmax s, adev up to $amax s"
  rm -f "$out"
done
if [ "${NO_GUI:-0}" != 1 ] && [ -x "$GUI" ]; then
  shot="$DIR/biglog_gui.png"
  QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-offscreen}" /usr/bin/time -f "%e %U %S %M" -o "$DIR/biglog_time" \
    "$GUI" --timings --screenshot "$shot" --size 1500x950 "$CSV" 2>"$DIR/biglog_err" || { cat "$DIR/biglog_err"; exit 1; }
  grep "timings" "$DIR/biglog_err" | sed "s/^/  /"
  read -r wall user sys rss <"$DIR/biglog_time"
  echo "workbench (offscreen, open to first analysis drawn): $wall s wall, $(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }') s CPU," \
    "peak RSS $((rss / 1000)) MB ($(awk -v r="$rss" -v m="$samples_mb" 'BEGIN { printf "%.2f", r / 1000 / m }')x the samples; goal < 30 s, <= 1.5x)"
  rm -f "$shot"
  # What a person does with the loaded log: draw, zoom, drag a region (tests/bench/ui/bench_workbench).
  BENCH_UI="${ALLANITE_BENCH_WORKBENCH:-$BUILD/bench/bench_workbench}"
  if [ -x "$BENCH_UI" ]; then
    QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-offscreen}" "$BENCH_UI" "$CSV" 7 2>"$DIR/biglog_err" | sed 's/^/  /' ||
      { cat "$DIR/biglog_err"; exit 1; }
  fi
fi
rm -f "$DIR/biglog_time" "$DIR/biglog_err"

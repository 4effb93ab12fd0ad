#!/usr/bin/env bash
# Streaming at scale, not part of the test suite: N samples (default 1e9) of one axis as raw
# little-endian float32 (white noise plus a random walk, written with Debian's python3-numpy),
# then `compute --streaming` of the requested statistics on octave taus with /usr/bin/time: wall,
# CPU, peak RSS, input MB/s and samples/s, the phase-file note, and the longest tau of each
# statistic against the record's limit. MEMORY_BYTES (default: the machine's) is what compute is
# told is available (ALLANITE_MEMORY_BYTES): a small value makes it take the long octaves from
# the phase file. Deletes the input unless KEEP=1.
# Usage: scripts/bench_stream.sh [SAMPLES] [STATS]   (defaults 1000000000 and adev,oadev,mdev,hdev,ohdev,totdev)
# Needs 4 bytes per sample in BENCH_DIR and 8 in TMPDIR (the phase file, when used).
# Environment: ALLANITE_CLI (default build/bin/allanite-cli), BENCH_DIR (default build/bench-data),
# MEMORY_BYTES, KEEP.
set -euo pipefail
export LC_ALL=C
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ALLANITE_BUILD:-$ROOT/build}"
N="${1:-1000000000}"
STATS="${2:-adev,oadev,mdev,hdev,ohdev,totdev}"
DIR="${BENCH_DIR:-$BUILD/bench-data}"
CLI="${ALLANITE_CLI:-$BUILD/bin/allanite-cli}"
PYTHON="${ALLANITE_PYTHON:-/usr/bin/python3}"
mkdir -p "$DIR"
RAW="$DIR/stream_${N}.f32"
[ "${KEEP:-0}" = 1 ] || trap 'rm -f "$RAW"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(free -g | awk '/Mem:/ { print $2 }') GB, load average $(cut -d' ' -f1-3 /proc/loadavg)"
if [ ! -s "$RAW" ]; then
  start=$(date +%s.%N)
  "$PYTHON" - "$RAW" "$N" <<'EOF'
import sys, numpy as np
path, n = sys.argv[1], int(sys.argv[2])
rng = np.random.default_rng(7)
walk = 0.0
with open(path + ".tmp", "wb") as f:
    left = n
    while left > 0:
        k = min(left, 1 << 24)
        w = walk + np.cumsum(rng.standard_normal(k) * 1e-6)
        walk = float(w[-1])
        (1e-3 * rng.standard_normal(k) + w).astype("<f4").tofile(f)
        left -= k
EOF
  mv "$RAW.tmp" "$RAW"
  end=$(date +%s.%N)
  echo "wrote $N float32 samples ($(du -h "$RAW" | cut -f1)) in $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }') s"
fi
env_mem=()
[ -n "${MEMORY_BYTES:-}" ] && env_mem=(env "ALLANITE_MEMORY_BYTES=$MEMORY_BYTES") && echo "compute is told $MEMORY_BYTES bytes are available"
OUT="$DIR/stream_out.csv"
/usr/bin/time -f "%e %U %S %M" -o "$DIR/stream_time" "${env_mem[@]}" "$CLI" compute --raw f32 --rate 100 --stat "$STATS" \
  --ci none --streaming --timings -o "$OUT" "$RAW" 2>"$DIR/stream_err" || { cat "$DIR/stream_err"; exit 1; }
read -r wall user sys rss <"$DIR/stream_time"
sed 's/^/  /' "$DIR/stream_err"
bytes="$(stat -c %s "$RAW")"
echo "compute --streaming ($STATS): $wall s wall, $(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }') s CPU, peak RSS $((rss / 1000)) MB;" \
  "$(awk -v b="$bytes" -v w="$wall" 'BEGIN { printf "%.0f", b / w / 1e6 }') MB/s of input, $(awk -v n="$N" -v w="$wall" 'BEGIN { printf "%.1f", n / w / 1e6 }') M samples/s"
awk -F, -v n="$N" 'NR > 1 { if ($4 + 0 > top[$3] + 0) { top[$3] = $4; m[$3] = $5 } }
  END { for (s in top) printf "  %-7s longest tau %s s (m = %s; N = %d samples)\n", s, top[s], m[s], n }' "$OUT" | sort
rm -f "$OUT" "$DIR/stream_time" "$DIR/stream_err"

#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan + UBSan) in build-fuzz/ and runs them: the text
# importer (fuzz_import) for SECONDS, then the bag parsers (fuzz_logs: ROS 1 bag, MCAP, message
# decoders) for SECONDS. usage: scripts/fuzz.sh [SECONDS]   (default 600). The corpora live in
# build-fuzz/corpus and build-fuzz/corpus-logs, seeded from tests/data and fuzz_log_seeds;
# crashes are written to build-fuzz/artifacts/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing clang libclang-rt-14-dev
ROOT="$ALLANITE_ROOT"
SECONDS_TO_RUN="${1:-600}"
BUILD="${ALLANITE_FUZZ_BUILD:-$ROOT/build-fuzz}"
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DALLANITE_BUILD_UI=OFF -DALLANITE_FUZZ=ON
fi
cmake --build "$BUILD" --target fuzz_import fuzz_logs fuzz_log_seeds --parallel 2
mkdir -p "$BUILD/corpus" "$BUILD/artifacts"
# seeds: every small fixture, prefixed with an option byte (0 = defaults)
for f in "$ROOT"/tests/data/*; do
  [ -f "$f" ] || continue
  [ "$(stat -c %s "$f")" -le 65536 ] || continue
  for sel in 00 08 10 30 50; do
    out="$BUILD/corpus/seed-$sel-$(basename "$f")"
    [ -f "$out" ] || { printf "\\x$sel" > "$out"; cat "$f" >> "$out"; }
  done
done
"$BUILD/fuzz/fuzz_import" -max_total_time="$SECONDS_TO_RUN" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$BUILD/artifacts/" -print_final_stats=1 "$BUILD/corpus"
mkdir -p "$BUILD/corpus-logs"
"$BUILD/fuzz/fuzz_log_seeds" "$BUILD/corpus-logs"
"$BUILD/fuzz/fuzz_logs" -max_total_time="$SECONDS_TO_RUN" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$BUILD/artifacts/" -print_final_stats=1 "$BUILD/corpus-logs"

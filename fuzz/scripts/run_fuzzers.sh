#!/usr/bin/env bash
# Builds the seed corpora and runs the fuzz targets one after another (never two at once).
#
#   fuzz/scripts/run_fuzzers.sh [SECONDS_PER_TARGET] [TARGET...]
#
# Needs a configured fuzz build (cmake --preset fuzz && cmake --build --preset fuzz -j1).
# Corpora, logs and crash artifacts go to $MORPHPACK_FUZZ_WORK (default /tmp/morphpack-fuzz),
# never into the repository; copy a crashing input into fuzz/regressions/<target>/ once the
# bug it shows is fixed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MORPHPACK_FUZZ_BUILD:-$here/build-fuzz}"
work="${MORPHPACK_FUZZ_WORK:-/tmp/morphpack-fuzz}"
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_container fuzz_sections fuzz_obj_off fuzz_roundtrip fuzz_connectivity)

mkdir -p "$work"
"$build/fuzz/make_fuzz_seeds" "$work/seeds"
# The decoder conformance vectors (conformance/vectors: valid containers of bitstream 1.0 ..
# 1.2 and the invalid ones, one broken rule each) are further seeds of fuzz_container.
rm -rf "$work/seeds/vectors"
mkdir -p "$work/seeds/vectors"
cp "$here"/conformance/vectors/*.mpk "$here"/conformance/vectors/invalid/*.mpk "$work/seeds/vectors/"
for t in "${targets[@]}"; do
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
  extra=()
  [ "$t" = fuzz_container ] && extra=("$work/seeds/vectors")
  echo "== $t: $seconds s, log $work/$t.log" >&2
  # -timeout: an input slower than 10 s is a finding; -rss_limit_mb also caps single mallocs.
  nice -n 10 "$build/fuzz/$t" "$work/corpus/$t" "$work/seeds/$t" "${extra[@]}" \
    -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$work/artifacts/$t/" -print_final_stats=1 >"$work/$t.log" 2>&1 || true
  grep -E "^stat::number_of_executed_units|^Done|ERROR|SUMMARY" "$work/$t.log" >&2 || true
  ls "$work/artifacts/$t" >&2
done

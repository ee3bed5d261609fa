#!/usr/bin/env bash
# Runs codec_bench over ../shared/data for docs/codec-results.md: every frame sequence at
# KG 0.1428 with the encoder's level choice and without simplification (levels 0), and the
# chickenCrossing rate-distortion curve. Prints codec_bench's table; unpacks into a temp dir.
#
#   bench/codec_tables.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build="${1:-build}"
data="$(cd .. && pwd)/shared/data"
if [ ! -d "$data" ]; then
  echo "codec_tables: shared data not found at $data" >&2
  exit 1
fi
bench="$build/bench/codec_bench"
[ -x "$bench" ] || { echo "codec_tables: build $bench first" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for a in "$data"/*.tar.xz; do tar -xJf "$a" -C "$tmp"; done

echo "## chickenCrossing, frames 0:350: rate-distortion curve (levels chosen by the encoder)"
"$bench" --frames 0:350 --kg 0.05 --kg 0.08 --kg 0.1 --kg 0.1428 --kg 0.2 --kg 0.3 --kg 0.5 --kg 0.75 --kg 1.0 \
  "$tmp/chickenCrossing"
echo "## chickenCrossing, frames 0:350: the same without simplification (levels 0)"
"$bench" --frames 0:350 --levels 0 --kg 0.05 --kg 0.1 --kg 0.1428 --kg 0.3 --kg 0.5 --kg 1.0 "$tmp/chickenCrossing"
for seq in pcow pdance horse-gallop samba vellum_drape; do
  echo "## $seq at KG 0.1428 and 1.0: encoder's level choice, then levels 0"
  "$bench" --kg 0.1428 --kg 1.0 "$tmp/$seq"
  "$bench" --kg 0.1428 --kg 1.0 --levels 0 "$tmp/$seq"
done
echo "## small-off sequences (11 frames)"
"$bench" --kg 0.1428 "$data/small-off/dance_mesh" "$data/small-off/dog_mesh" "$data/small-off/handstand_mesh"

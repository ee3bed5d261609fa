#!/usr/bin/env bash
# Packs every model of ../shared/data with the converter (fallback and --required forms) and
# validates the results with morphpack-validate: the converter's files must have no errors.
# Slow (minutes): not part of ctest. OBJ sequences use their first FRAMES frames.
#
#   conformance/check_shared_data.sh BUILD_DIR [FRAMES]
set -uo pipefail
build=${1:?usage: check_shared_data.sh BUILD_DIR [FRAMES]}
frames=${2:-30}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
data=$(cd "$here/../shared/data" 2>/dev/null && pwd) || { echo "no ../shared/data: nothing to check"; exit 0; }
mp=$build/gltf-tools/morphpack
val=$build/conformance/morphpack-validate
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # NAME INPUT [pack options]
  local name=$1 input=$2; shift 2
  for form in fallback required; do
    local opt=(--fallback); [ $form = required ] && opt=(--required)
    local out=$tmp/$name-$form.glb
    if ! "$mp" pack "$input" "$@" "${opt[@]}" --quiet -o "$out" >/dev/null 2>"$tmp/err"; then
      echo "$name $form: pack failed: $(tail -1 "$tmp/err")"; fail=1; continue
    fi
    [ -f "$out" ] || { echo "$name $form: nothing written"; continue; }
    if "$val" "$out" >"$tmp/report" 2>&1; then
      echo "$name $form: $(head -1 "$tmp/report" | sed 's/^[^:]*: //')"
    else
      echo "$name $form: ERRORS"; grep -E '^  (error|warning)' "$tmp/report" | head -5; fail=1
    fi
  done
}
for f in "$data"/gltf/*/glTF/*.gltf "$data"/gltf/MorphStressTest-blender-reexport/*.gltf; do
  [ -f "$f" ] && check "$(basename "$f" .gltf)" "$f"
done
for d in "$data"/small-off/*/; do check "$(basename "$d")" "$d"; done
for t in "$data"/*.tar.xz; do
  n=$(basename "$t" .tar.xz)
  tar -xJf "$t" -C "$tmp" && check "$n" "$tmp/$n" --frames "0:$frames"
  rm -rf "${tmp:?}/$n"
done
exit $fail

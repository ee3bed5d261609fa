# Shared by scripts/build-wasm.sh and scripts/build-wasm-encoder.sh (sourced, not run): the
# steps after linking, the same for both modules.

# wasm_find_cxx NAME: prints the clang++ to use ($MORPHPACK_WASM_CXX, else clang++-14 or
# clang++), or fails naming what installs it.
wasm_find_cxx() {
  local c
  if [ -n "${MORPHPACK_WASM_CXX:-}" ]; then echo "$MORPHPACK_WASM_CXX"; return 0; fi
  for c in clang++-14 clang++; do
    if command -v "$c" >/dev/null 2>&1; then echo "$c"; return 0; fi
  done
  echo "$1: no clang++ found (bash scripts/setup.sh installs clang)" >&2
  return 1
}

# wasm_optimise NAME RAW OUT: wasm-opt -O2 RAW into OUT, or a copy when binaryen is missing.
wasm_optimise() {
  if command -v wasm-opt >/dev/null 2>&1; then
    wasm-opt -O2 "$2" -o "$3"
  else
    echo "$1: wasm-opt (binaryen) not found; writing the module unoptimised" >&2
    cp "$2" "$3"
  fi
}

# wasm_publish NAME MODULE OUT_WASM OUT_JS HEADER_LINE...: writes the module to OUT_WASM and as
# a base64 ES module to OUT_JS (each HEADER_LINE a comment line on top), each through a
# temporary file, and prints the sizes.
wasm_publish() {
  local name="$1" module="$2" out_wasm="$3" out_js="$4"
  shift 4
  cp "$module" "$out_wasm.tmp" && mv "$out_wasm.tmp" "$out_wasm"
  {
    for line in "$@"; do echo "// $line"; done
    printf 'export default "'
    base64 -w0 "$module"
    echo '";'
  } > "$out_js.tmp"
  mv "$out_js.tmp" "$out_js"
  local raw gz
  raw=$(stat -c %s "$out_wasm")
  gz=$(gzip -9 -c "$out_wasm" | wc -c)
  echo "$name: $out_wasm $raw bytes ($gz gzip -9), $out_js" >&2
}

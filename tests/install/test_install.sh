#!/usr/bin/env bash
# Installs the build into a temporary prefix and uses it as an engine and a pipeline would:
# a C program built with find_package(morphpack) and with pkg-config decodes a stream; the
# installed commands print their version; the installed morphpack-validate runs the Khronos
# glTF-Validator from the prefix (when scripts/setup.sh installed it into tools/node).
#   test_install.sh BUILD_DIR SOURCE_DIR [CONSUMER_FLAGS]
# CONSUMER_FLAGS: compiler and linker flags the consumers need to link this build's libraries
# (the sanitizer build's -fsanitize=..., whose static libraries call the sanitizer runtime).
set -euo pipefail
build="$(cd "$1" && pwd)"; src="$(cd "$2" && pwd)"
flags="${3:-}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
# A package.json that makes .js files ES modules, above the prefix (as in a project folder): the
# installed Khronos runner must still run.
echo '{"type": "module"}' > "$work/package.json"
vec="$src/conformance/vectors/blob-3-levels"
fail() { echo "test_install: $*" >&2; exit 1; }
# Runs a build step quietly, and prints its output when it fails.
quiet() { "$@" >"$work/step.log" 2>&1 || { cat "$work/step.log" >&2; fail "failed: $*"; }; }
quiet cmake --install "$build" --prefix "$prefix"

for cmd in morphpack morphpack-validate; do
  out="$("$prefix/bin/$cmd" --version)" || fail "$cmd --version failed"
  [[ "$out" =~ ^$cmd\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "$cmd --version printed '$out'"
done
"$prefix/bin/morphpack" pack --version | grep -q '^morphpack ' || fail "morphpack pack --version"
[ -f "$prefix/include/morphpack/morphpack.h" ] || fail "header not installed"

# find_package
quiet cmake -S "$src/tests/install" -B "$work/cm" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"
quiet cmake --build "$work/cm"
[ "$("$work/cm/consumer" "$vec.mpk" "$vec.q.bin")" = "362 6 16" ] || fail "find_package consumer"

# pkg-config
pcdir="$(dirname "$(find "$prefix" -name morphpack.pc | head -1)")"
PKG_CONFIG_PATH="$pcdir" pkg-config --exists morphpack || fail "pkg-config does not find morphpack"
# shellcheck disable=SC2046
quiet cc $flags -o "$work/pc-consumer" "$src/tests/install/consumer.c" $(PKG_CONFIG_PATH="$pcdir" pkg-config --cflags --libs morphpack)
[ "$("$work/pc-consumer" "$vec.mpk" "$vec.q.bin")" = "362 6 16" ] || fail "pkg-config consumer"

# The installed validator, from the prefix only: move the source tree's runner out of its
# reach by running from another folder with a cleared environment hint.
if [ -f "$src/tools/node/node_modules/gltf-validator/package.json" ] && command -v node >/dev/null; then
  [ -f "$prefix/share/morphpack/node/node_modules/gltf-validator/package.json" ] || fail "gltf-validator not installed into the prefix"
  glb="$src/conformance/valid/blob-required-levels-1.glb"
  report="$(cd "$work" && env -u MORPHPACK_KHRONOS_SCRIPT "$prefix/bin/morphpack-validate" --json "$glb")" || fail "installed morphpack-validate rejects $glb"
  grep -q '"validatorVersion": *"morphpack-validate [0-9.]* (glTF-Validator' <<<"$report" || fail "installed morphpack-validate did not run the Khronos validator: $report"
else
  echo "test_install: tools/node/node_modules/gltf-validator absent (scripts/setup.sh): Khronos check skipped"
fi
echo "test_install: passed"

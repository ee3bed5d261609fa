#!/usr/bin/env bash
# Quick start, first command: installs what is missing, builds, and runs the main job on a
# sample the project generates itself: write a morph-animated glTF, pack it with
# EXT_morph_pca_compression, print the size breakdown, and check the error against the source.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target morphpack
bash scripts/build-wasm.sh   # the WebAssembly decoder of the npm package in js/
mkdir -p out
mp=build/gltf-tools/morphpack
"$mp" sample -o out/sample.glb
"$mp" pack out/sample.glb -o out/sample.packed.glb --target-kg 0.5
"$mp" info out/sample.packed.glb
"$mp" eval out/sample.glb out/sample.packed.glb

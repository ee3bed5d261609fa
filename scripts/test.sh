#!/usr/bin/env bash
# Quick start, second command: builds and passes the whole test suite, twice: the release
# build with warnings as errors, then the AddressSanitizer + UndefinedBehaviorSanitizer build
# (set MORPHPACK_SKIP_SANITIZERS=1 to run only the first). Between the two, once: the
# WebAssembly decoder and the JavaScript tests of js/ (Node, then headless Chromium).
# Installs what is missing first.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
jobs=2

echo "== release build (warnings as errors)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMORPHPACK_WERROR=ON >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

echo "== WebAssembly decoder and encoder, and the npm package (js/: Node tests, then Chromium)"
bash scripts/build-wasm.sh
bash scripts/build-wasm-encoder.sh
(cd js && npm test)

if [ "${MORPHPACK_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "== sanitizer build (ASan + UBSan, warnings as errors)"
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMORPHPACK_SANITIZE=ON \
    -DMORPHPACK_WERROR=ON >/dev/null
  cmake --build build-asan -j"$jobs"
  # The sanitizer pass leaves out the tests that only encode whole shared sequences and models
  # for their rate or their bounds (the release pass runs them): under ASan + UBSan they took
  # 2 290 of its 3 320 test-seconds (one hit the 600 s timeout), on encoder code the other tests
  # reach with small inputs.
  slow='^(GltfTools\.(PackEveryModelOfTheSharedData|ChickenCrossingWholeFileWithinPaperRate|MorphStressTestKeepsTwoPrimitivesAndThreeClips|DecodedFormBoundsAreHonestOnTheSharedData)|SharedData\.ChickenCrossingBeatsThePaperAtItsKG)$'
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -E "$slow"
fi
echo "all tests passed"

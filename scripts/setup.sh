#!/usr/bin/env bash
# Installs everything morphpack needs to build and test on a fresh Debian machine.
# Idempotent: skips what is already present. Run as root (or with sudo available).
set -euo pipefail

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi

DEB_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libdraco-dev draco libcgal-dev libgmp-dev libmpfr-dev libglm-dev libmeshoptimizer-dev
  libgtest-dev googletest zstd libzstd-dev xz-utils
  clang libclang-rt-14-dev
)

missing=()
for p in "${DEB_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "setup: installing nodejs and npm" >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >&2
fi

# Node tools used by the conformance suite and the benchmark, installed into the project's
# own tools/node folder so that no global state is needed.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -x "$here/tools/node/node_modules/.bin/gltf-validator" ] && [ ! -f "$here/tools/node/node_modules/gltf-validator/package.json" ]; then
  echo "setup: installing npm packages gltf-validator, gltfpack into tools/node" >&2
  mkdir -p "$here/tools/node"
  (cd "$here/tools/node" && [ -f package.json ] || echo '{"name":"morphpack-tools","private":true}' > package.json)
  (cd "$here/tools/node" && npm install --silent --no-audit --no-fund gltf-validator@2.0.0-dev.3.10 gltfpack@1.3.0 >&2) || \
    echo "setup: warning: npm install failed; conformance and bench steps that need node tools will say so" >&2
fi
# numpy and matplotlib are used only for the benchmark's plots.
if ! python3 -c "import numpy, matplotlib" 2>/dev/null; then
  echo "setup: installing numpy, matplotlib with pip" >&2
  python3 -m pip install --quiet numpy matplotlib >&2 || echo "setup: warning: pip install failed; plots will be skipped" >&2
fi
echo "setup: done" >&2

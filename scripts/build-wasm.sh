#!/usr/bin/env bash
# Builds the WebAssembly module into dist/wasm/ (zsweep_core.js + zsweep_core.wasm).
set -euo pipefail
cd "$(dirname "$0")/.."
# Emscripten's JS optimizer needs Debian's node modules (acorn).
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
build_dir="${ZSWEEP_WASM_BUILD_DIR:-build/wasm}"
mkdir -p "$(dirname "$build_dir")"
if [ ! -f "$build_dir/build.ninja" ]; then
  emcmake cmake -G Ninja -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
    -DZSWEEP_WASM_OUTPUT_DIR="$PWD/dist/wasm" >"${build_dir}.configure.log" 2>&1 ||
    { cat "${build_dir}.configure.log"; exit 1; }
fi
ninja -C "$build_dir" -j"${ZSWEEP_JOBS:-2}"
ls -l dist/wasm/zsweep_core.js dist/wasm/zsweep_core.wasm

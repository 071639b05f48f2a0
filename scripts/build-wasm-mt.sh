#!/usr/bin/env bash
# Builds the pthread WebAssembly module into dist/wasm-mt/ (zsweep_core.js,
# .wasm, .worker.js, and .worker.cjs: the same worker for Node, since
# package.json's "type": "module" would make Node load a .js worker as ESM).
set -euo pipefail
cd "$(dirname "$0")/.."
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
build_dir="${ZSWEEP_WASM_MT_BUILD_DIR:-build/wasm-mt}"
mkdir -p "$(dirname "$build_dir")"
if [ ! -f "$build_dir/build.ninja" ]; then
  emcmake cmake -G Ninja -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DZSWEEP_WASM_THREADS=ON \
    -DZSWEEP_WASM_OUTPUT_DIR="$PWD/dist/wasm-mt" >"${build_dir}.configure.log" 2>&1 ||
    { cat "${build_dir}.configure.log"; exit 1; }
fi
ninja -C "$build_dir" -j"${ZSWEEP_JOBS:-2}" zsweep_wasm
cp dist/wasm-mt/zsweep_core.worker.js dist/wasm-mt/zsweep_core.worker.cjs
ls -l dist/wasm-mt/zsweep_core.js dist/wasm-mt/zsweep_core.wasm dist/wasm-mt/zsweep_core.worker.js

#!/usr/bin/env bash
# Builds the GoogleTest suite (tests/cpp) as WebAssembly for Node:
# build/wasm-tests/cpp/bindings/zsweep_tests_wasm.cjs (run it with node).
set -euo pipefail
cd "$(dirname "$0")/.."
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"
build_dir="${ZSWEEP_WASM_TESTS_BUILD_DIR:-build/wasm-tests}"
mkdir -p "$(dirname "$build_dir")"
if [ ! -f "$build_dir/build.ninja" ]; then
  # The module this tree would also build goes to its own folder, not dist/wasm.
  emcmake cmake -G Ninja -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DZSWEEP_WASM_TESTS=ON \
    -DZSWEEP_WASM_OUTPUT_DIR="$PWD/$build_dir/module" >"${build_dir}.configure.log" 2>&1 ||
    { cat "${build_dir}.configure.log"; exit 1; }
fi
ninja -C "$build_dir" -j"${ZSWEEP_JOBS:-2}" zsweep_tests_wasm

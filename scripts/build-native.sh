#!/usr/bin/env bash
# Builds the core and the native test suite (gtest + tests/native-render) in build/native.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${ZSWEEP_NATIVE_BUILD_DIR:-build/native}"
mkdir -p "$(dirname "$build_dir")"
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -G Ninja -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >"${build_dir}.configure.log" 2>&1 ||
    { cat "${build_dir}.configure.log"; exit 1; }
fi
ninja -C "$build_dir" -j"${ZSWEEP_JOBS:-2}"

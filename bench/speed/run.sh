#!/usr/bin/env bash
# npm run bench:speed [-- options of bench/speed/run.mjs]: builds what the
# benchmark needs (both WASM modules, the library, the native runner and the
# reference renderer), then runs it. VTK rows need bench/speed/setup-vtk.sh once.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/build.sh wasm wasm-mt ts
if [ ! -f build/bench-speed/build.ninja ]; then
  cmake -G Ninja -S bench/speed/native -B build/bench-speed -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
ninja -C build/bench-speed -j"${ZSWEEP_JOBS:-2}" zsweep_bench_native
if [ -f bench/lib/native/CMakeLists.txt ]; then
  if [ ! -f build/bench-speed-lib/build.ninja ]; then
    cmake -G Ninja -S bench/lib/native -B build/bench-speed-lib -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  ninja -C build/bench-speed-lib -j"${ZSWEEP_JOBS:-2}" zsweep_reference_native || echo "bench:speed: no reference renderer; errors will be n/a"
fi
[ -x .cache/vtk-anchor/.venv/bin/python ] || echo "bench:speed: no VTK venv (bash bench/speed/setup-vtk.sh): VTK rows left out"
exec node bench/speed/run.mjs "$@"

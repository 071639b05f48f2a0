#!/usr/bin/env bash
# The tests that run the core on several threads (worker pool, parallel phases, tiles
# split across threads) built with clang's ThreadSanitizer in build/native-tsan. Any
# data race fails the run (halt_on_error).
set -uo pipefail
cd "$(dirname "$0")/.."
dir="${ZSWEEP_TSAN_BUILD_DIR:-build/native-tsan}"
cxx="${ZSWEEP_TSAN_CXX:-clang++-14}"
command -v "$cxx" >/dev/null || { echo "tsan: $cxx not found (apt-get install -y clang-14 libclang-rt-14-dev)"; exit 1; }
if [ ! -f "$dir/build.ninja" ]; then
  mkdir -p "$(dirname "$dir")"
  cmake -G Ninja -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DZSWEEP_TSAN=ON \
    >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
fi
ninja -C "$dir" -j"${ZSWEEP_JOBS:-2}" zsweep_tests || exit 1
# The cases that start threads: everything that sets RenderOptions::threads > 1 or uses WorkerPool.
TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}" \
  ctest --test-dir "$dir" --output-on-failure -j1 -R "${ZSWEEP_TSAN_TESTS:-ParallelPhases|WorkerPool|Skipping\.ThreadsGiveTheSameImage|ReferenceTiled}" \
  ${ZSWEEP_TSAN_JUNIT:+--output-junit "$ZSWEEP_TSAN_JUNIT"}

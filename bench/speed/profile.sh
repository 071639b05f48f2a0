#!/usr/bin/env bash
# Where a frame's time goes: perf record of the native core (1 thread, -O3 with
# frame pointers and symbols) on the benchmark's scenes, one report per scene
# into bench/results/profile-<date>.md. Needs the scene files of a bench run
# (.cache/bench-speed/<scene>.mesh.bin, <scene>-t1.params.txt) and linux-perf.
#   bash bench/speed/profile.sh [scene ...]     (default: lox tet1m)
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v perf >/dev/null || { echo "profile: perf not installed (apt-get install linux-perf)" >&2; exit 1; }
build=build/bench-speed-prof
if [ ! -f "$build/build.ninja" ]; then
  cmake -G Ninja -S bench/speed/native -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS="-g -fno-omit-frame-pointer" >/dev/null
fi
ninja -C "$build" -j"${ZSWEEP_JOBS:-2}" zsweep_bench_native >/dev/null
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(lox tet1m)
out="bench/results/profile-$(date -u +%F).md"
mkdir -p bench/results .cache/bench-speed/perf
{
  echo "# perf profile of the native core, $(date -u '+%F %H:%M') UTC"
  echo
  echo "perf record -F 499 -g of build/bench-speed-prof/zsweep_bench_native (1 thread, the benchmark's"
  echo "frames of each scene, setMesh included); self time per symbol (perf report --no-children)."
  echo "Inlined functions count in their caller. Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)."
} >"$out"
for s in "${scenes[@]}"; do
  mesh=.cache/bench-speed/$s.mesh.bin params=.cache/bench-speed/$s-t1.params.txt
  [ -f "$mesh" ] && [ -f "$params" ] || { echo "profile: run the benchmark first ($mesh, $params missing)" >&2; exit 1; }
  data=.cache/bench-speed/perf/$s.data
  perf record -q -F 499 -g -o "$data" "$build/zsweep_bench_native" "$mesh" "$params" .cache/bench-speed/perf/$s.json 2>/dev/null
  {
    echo
    echo "## $s"
    echo
    echo '```'
    # sed -n, not head: an early close would SIGPIPE perf and, with pipefail, end the script.
    perf report -i "$data" --no-children --sort symbol --stdio -g none 2>/dev/null | grep -E '^ +[0-9.]+%' | sed -n '1,20p' |
      sed -E 's/zsweep::Sweep::rasterize\(zsweep::Sweep::TileWorker&, zsweep::RasterVertex const\*, unsigned int, double, double\)::\{lambda\(int, int, double, double\)#1\}/rasterize lambda/; s/[[:space:]-]+$//'
    echo '```'
  } >>"$out"
done
echo "profile: wrote $out"

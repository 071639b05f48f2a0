# Benchmarks of linearSegmentWeights (the exact integrator's per-piece colour
# weights). A project of its own that pulls in the core from ZSWEEP_ROOT (the
# same sources and flags as every other build):
#
#   cmake -G Ninja -S bench/integrate -B build-bench-int -DCMAKE_BUILD_TYPE=Release
#   ninja -C build-bench-int -j2 && build-bench-int/zsweep_bench_weights
#
# ZSWEEP_ROOT (default: this repository) selects the source tree, so the same
# benchmark times an older commit: git archive <commit> | tar -x -C /tmp/old,
# then -DZSWEEP_ROOT=/tmp/old. Under Emscripten (emcmake cmake ...) it builds
# zsweep_bench_weights.cjs for Node (the core's -msimd128 comes with zsweep_core):
#   emcmake cmake -G Ninja -S bench/integrate -B build-bench-int-wasm -DCMAKE_BUILD_TYPE=Release
#   NODE_PATH=/usr/share/nodejs ninja -C build-bench-int-wasm zsweep_bench_weights
#   node build-bench-int-wasm/zsweep_bench_weights.cjs [--trace FILE ...]
#
# zsweep_trace_weights (native only): bench/speed's zsweep_bench_native with the
# renderer's calls of linearSegmentWeights recorded (ld --wrap), to replay a real
# frame's (a, b) sequence in zsweep_bench_weights --trace. It needs a tree whose
# renderer calls linearSegmentWeights out of line, i.e. from before its thin path
# became inline (ZSWEEP_ROOT of commit eee227e, say): the sequence does not depend
# on the implementation. See README.md.
cmake_minimum_required(VERSION 3.20)
project(zsweep_bench_weights CXX)
get_filename_component(ZSWEEP_ROOT_DEFAULT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(ZSWEEP_ROOT ${ZSWEEP_ROOT_DEFAULT} CACHE PATH "Source tree whose core is timed")
set(ZSWEEP_TESTS OFF CACHE BOOL "" FORCE)
add_subdirectory(${ZSWEEP_ROOT} zsweep)

add_executable(zsweep_bench_weights bench_weights.cpp)
target_link_libraries(zsweep_bench_weights PRIVATE zsweep_core)
if(EMSCRIPTEN)
  # .cjs: the repository's package.json makes .js files ES modules.
  set_target_properties(zsweep_bench_weights PROPERTIES SUFFIX ".cjs")
  # SINGLE_FILE: this Emscripten's loader would fetch() a .wasm path under Node 18+.
  # NODERAWFS: --trace files are read from the host file system.
  target_link_options(zsweep_bench_weights PRIVATE -O3 -fwasm-exceptions -sENVIRONMENT=node -sALLOW_MEMORY_GROWTH=1
    -sNODERAWFS=1 -sSINGLE_FILE=1)
else()
  add_executable(zsweep_trace_weights ${CMAKE_CURRENT_SOURCE_DIR}/../speed/native/bench_native.cpp trace_weights.cpp)
  target_link_libraries(zsweep_trace_weights PRIVATE zsweep_core)
  target_link_options(zsweep_trace_weights PRIVATE -Wl,--wrap=_ZN6zsweep20linearSegmentWeightsEddPdS0_S0_)
endif()

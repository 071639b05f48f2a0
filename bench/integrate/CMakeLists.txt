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
# zsweep_bench_weights.js for Node (the core's -msimd128 comes with zsweep_core).
#
# zsweep_trace_weights (native only): bench/speed's zsweep_bench_native with the
# renderer's calls of linearSegmentWeights recorded (ld --wrap), to replay a real
# frame's (a, b) sequence in zsweep_bench_weights --trace. It needs a tree whose
# linearSegmentWeights is called out of line by the renderer (any commit's will
# do: the sequence does not depend on the implementation).
cmake_minimum_required(VERSION 3.20)
project(zsweep_bench_weights CXX)
get_filename_component(ZSWEEP_ROOT_DEFAULT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(ZSWEEP_ROOT ${ZSWEEP_ROOT_DEFAULT} CACHE PATH "Source tree whose core is timed")
set(ZSWEEP_TESTS OFF CACHE BOOL "" FORCE)
add_subdirectory(${ZSWEEP_ROOT} zsweep)

add_executable(zsweep_bench_weights bench_weights.cpp)
target_link_libraries(zsweep_bench_weights PRIVATE zsweep_core)
if(EMSCRIPTEN)
  target_link_options(zsweep_bench_weights PRIVATE -O3 -fwasm-exceptions -sENVIRONMENT=node -sALLOW_MEMORY_GROWTH=1
    -sNODERAWFS=1)
else()
  add_executable(zsweep_trace_weights ${CMAKE_CURRENT_SOURCE_DIR}/../speed/native/bench_native.cpp trace_weights.cpp)
  target_link_libraries(zsweep_trace_weights PRIVATE zsweep_core)
  target_link_options(zsweep_trace_weights PRIVATE -Wl,--wrap=_ZN6zsweep20linearSegmentWeightsEddPdS0_S0_)
endif()

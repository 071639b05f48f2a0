# zsweep_bench_native: renders a benchmark scene with the native core and
# reports per-frame timings and memory (bench/speed/run.mjs drives it).
# Its own project: it pulls in the repository's CMakeLists for zsweep_core
# (same sources and flags as every other build), without the tests.
cmake_minimum_required(VERSION 3.20)
project(zsweep_bench_native CXX)
set(ZSWEEP_TESTS OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../.. zsweep)
add_executable(zsweep_bench_native bench_native.cpp)
target_link_libraries(zsweep_bench_native PRIVATE zsweep_core)

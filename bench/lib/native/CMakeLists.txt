# Native programs of the benchmarks: zsweep_bench_native (times the core on a
# job) and zsweep_reference_native (the tiled brute-force reference image).
# A project of its own that pulls in the core from the repository root:
#   cmake -G Ninja -S bench/lib/native -B build/bench-native && ninja -C build/bench-native
cmake_minimum_required(VERSION 3.20)
project(zsweep_bench CXX)

set(ZSWEEP_TESTS OFF CACHE BOOL "" FORCE)
get_filename_component(ZSWEEP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
add_subdirectory(${ZSWEEP_ROOT} zsweep)
find_package(Threads REQUIRED)

add_executable(zsweep_bench_native bench_native.cpp)
target_link_libraries(zsweep_bench_native PRIVATE zsweep_core)

# The reference needs only the public header's plain structs, not the core.
add_executable(zsweep_reference_native reference_native.cpp
  ${ZSWEEP_ROOT}/tests/cpp/reference/reference.cpp
  ${ZSWEEP_ROOT}/tests/cpp/reference/reference_tiled.cpp)
target_include_directories(zsweep_reference_native PRIVATE ${ZSWEEP_ROOT}/tests/cpp ${ZSWEEP_ROOT}/cpp/include)
target_link_libraries(zsweep_reference_native PRIVATE Threads::Threads)

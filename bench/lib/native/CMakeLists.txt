# Native programs of the benchmarks: zsweep_bench_native (times the core on a
# job), zsweep_reference_native (the tiled brute-force reference image) and
# zsweep_stiff_suite (the stiff and extreme test suite, for the report).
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

# The stiff and extreme suite alone (tests/cpp/test_stiff.cpp), for the report:
# bench/accuracy runs it and tabulates its "[ stiff ]" lines.
find_package(GTest REQUIRED)
file(GLOB ZSWEEP_TEST_SUPPORT CONFIGURE_DEPENDS ${ZSWEEP_ROOT}/tests/cpp/support/*.cpp)
add_executable(zsweep_stiff_suite ${ZSWEEP_ROOT}/tests/cpp/test_stiff.cpp
  ${ZSWEEP_ROOT}/tests/cpp/reference/reference.cpp ${ZSWEEP_TEST_SUPPORT})
target_include_directories(zsweep_stiff_suite PRIVATE ${ZSWEEP_ROOT}/tests/cpp)
target_link_libraries(zsweep_stiff_suite PRIVATE zsweep_core GTest::gtest GTest::gtest_main)

